"""Following a goal to its result (graspga.recording.follow_goal) against a goal that sends
feedback faster than one commit per generation allows: the result, or its timeout, is still
seen within a poll, and every feedback taken is recorded in a real SQLite file."""

from __future__ import annotations

import itertools
import time

import numpy as np
import pytest

from graspga import fields
from graspga.errors import ResultTimeout
from graspga.recorder import Recorder
from graspga.recording import GoalRecording, follow_goal


class FloodingGoal:
    """A goal whose feedback never runs dry, and whose result times out (or arrives) at a set
    moment, as a fast server's goal does behind a slow disk."""

    def __init__(self, ends_after_s: float, timed_out: bool):
        self.ends_at = time.monotonic() + ends_after_s
        self.timed_out = timed_out
        self.generations = itertools.count()
        self.sent = 0

    def next_feedback(self, timeout: float):
        if time.monotonic() > self.ends_at + 3.0:
            raise AssertionError("follow_goal has not looked at the result for 3 s")
        self.sent += 1
        g = next(self.generations)
        return {
            "generation": g,
            "evaluations": 20 * (g + 1),
            "best_epsilon": 0.01,
            "mean_fitness": 0.001,
            "unique_force_closure": g,
            "best_grasp": {"indices": [0, 1, 2, 3], "epsilon": 0.01},
        }

    def result(self, timeout: float):
        if time.monotonic() < self.ends_at:
            return None
        if self.timed_out:
            raise ResultTimeout("no result for goal g within 1 s (its result timeout)")
        return Finished()


class Finished:
    status, message, record, estimated_normals = "succeeded", "", None, None


def start(recorder: Recorder) -> GoalRecording:
    run_id = recorder.start_run(
        goal_id=None,
        origin="test",
        object_name="torus",
        object_source="builtin:torus",
        positions=np.zeros((4, 3)),
        normals=None,
        parameters=fields.with_defaults({}, fields.wire_fields()),
    )
    return GoalRecording(recorder, run_id)


@pytest.mark.parametrize("timed_out", [True, False])
def test_endless_feedback_does_not_hide_the_end_and_what_was_taken_is_recorded(tmp_path, timed_out):
    with Recorder(tmp_path / "runs.sqlite") as recorder:
        recording = start(recorder)
        goal = FloodingGoal(ends_after_s=0.5, timed_out=timed_out)
        began = time.monotonic()
        if timed_out:
            with pytest.raises(ResultTimeout):
                follow_goal(goal, recording=recording, poll_s=0.1)
        else:
            # The feedback "that arrived with the result" is drained to the end: a goal that
            # never runs dry cannot be drained, so this one stops after its result.
            goal.next_feedback = _stops_after_result(goal)
            follow_goal(goal, recording=recording, poll_s=0.1)
        waited = time.monotonic() - began
        assert waited < 0.5 + 1.0, f"the end was seen {waited:.2f} s after the start"
        recorded = recorder.generations(recording.run_id)
        assert len(recorded) > 0
        if not timed_out:
            assert len(recorded) == goal.sent  # every feedback taken is recorded
        run = recorder.get_run(recording.run_id)
        assert run["status"] == ("aborted" if timed_out else "succeeded")


def _stops_after_result(goal: FloodingGoal):
    flood = goal.next_feedback

    def next_feedback(timeout: float):
        return None if time.monotonic() >= goal.ends_at + 0.05 else flood(timeout)

    return next_feedback


def test_a_batch_of_generations_is_one_transaction_with_the_same_rows_as_one_by_one(tmp_path):
    rows = [
        {
            "generation": g,
            "evaluations": 10 * (g + 1),
            "best_epsilon": [0.02, 0.05, 0.03][g],
            "mean_fitness": 0.01,
            "unique_force_closure": g + 1,
            "best_grasp": [0, 1, 2, g + 3],
        }
        for g in range(3)
    ]
    answers = []
    for batched in (False, True):
        with Recorder(tmp_path / f"runs-{batched}.sqlite") as recorder:
            run_id = start(recorder).run_id
            if batched:
                recorder.add_generations(run_id, rows)
            else:
                for row in rows:
                    recorder.add_generation(run_id, row)
            run = recorder.get_run(run_id)
            answers.append(
                (recorder.generations(run_id), run["evaluations"], run["unique_force_closure"], run["best_epsilon"])
            )
    assert answers[0] == answers[1]
    assert answers[1][1:] == (30, 3, 0.05)
