"""Recording one goal, and following it to its result: the one place where a goal's feedback
and result become a recorded run. ``graspga plan``, ``graspga demo``, ``graspga monitor`` and
:meth:`graspga.Client.plan` all go through it."""

from __future__ import annotations

import time
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .errors import GoalRejected, ResultTimeout, ServerNotFound
from .recorder import Recorder


class GoalRecording:
    """One goal's run in a :class:`Recorder`: started with the goal, then every feedback, then
    the result (or the reason it ended without one)."""

    def __init__(self, recorder: Recorder, run_id: int):
        self.recorder, self.run_id = recorder, run_id

    @classmethod
    def start(
        cls,
        recorder: Recorder,
        *,
        goal_id: str,
        origin: str,
        object_name: str,
        object_source: str,
        positions: np.ndarray,
        normals: np.ndarray | None,
        parameters: Mapping[str, Any],
    ) -> "GoalRecording":
        """Records the goal as running; ``parameters`` are the request fields it carries, by name."""
        return cls(
            recorder,
            recorder.start_run(
                goal_id=goal_id,
                origin=origin,
                object_name=object_name,
                object_source=object_source,
                positions=positions,
                normals=normals,
                parameters=parameters,
            ),
        )

    def feedback(self, item: Mapping[str, Any]) -> None:
        """One feedback dict as the client gives it (``best_grasp`` with its indices)."""
        self.feedback_batch([item])

    def feedback_batch(self, items: Sequence[Mapping[str, Any]]) -> None:
        """Feedback dicts as the client gives them, recorded in one transaction."""
        self.recorder.add_generations(
            self.run_id, [{**item, "best_grasp": item["best_grasp"]["indices"]} for item in items]
        )

    def note(self, text: str) -> None:
        """A line in the run's notes (a failover, a resumed recording)."""
        self.recorder.add_note(self.run_id, text)

    def server(self, server_id: str) -> None:
        """The server that runs the goal."""
        self.recorder.set_server(self.run_id, server_id)

    def finish(
        self, status: str, message: str, record: Mapping[str, Any] | None, estimated_normals: np.ndarray | None = None
    ) -> None:
        """The goal's end: its status and, with the ``graspga.run/1`` record of its result, every
        generation feedback missed and the grasps."""
        self.recorder.finish_run(self.run_id, status, message, record, estimated_normals)


def wait_accepted(goal: Any, timeout: float | None, recording: GoalRecording | None = None) -> None:
    """Waits for the server's answer to the goal (``timeout`` None: as long as its result
    timeout allows); a rejection (GoalRejected), no answer (ServerNotFound) or the result
    timeout (ResultTimeout) is recorded as the run's end and raised."""
    try:
        goal.wait_accepted(timeout)
    except (GoalRejected, ServerNotFound, ResultTimeout) as error:
        if recording is not None:
            recording.finish("rejected" if isinstance(error, GoalRejected) else "aborted", str(error), None)
        raise


def failover_note(failover: Mapping[str, Any]) -> str:
    """How a run's notes and the CLI tell a failover."""
    return (
        f"failover: server {failover['from']} was lost {failover['lost_after_s']:.1f} s after submission; "
        f"the goal runs again from the start on server {failover['to']} (same seed, same grasps)"
    )


def follow_goal(
    goal: Any,
    *,
    recording: GoalRecording | None = None,
    on_feedback: Callable[[Mapping[str, Any]], Any] | None = None,
    on_interrupt: Callable[[], Any] | None = None,
    on_failover: Callable[[Mapping[str, Any]], Any] | None = None,
    poll_s: float = 0.1,
) -> Any:
    """Waits for a goal's result, recording each feedback (if ``recording``) and passing it to
    ``on_feedback``, then records the result and returns the :class:`graspga.Run` (its
    ``feedback`` holds every feedback dict, in order).

    Each move of the goal to another server (its server was lost) is noted in the recording and
    passed to ``on_failover``; the run restarts there, so generations are recorded again (the
    same values, as the seed is the same).

    With ``on_interrupt``, a first Ctrl-C cancels the goal, calls it, and goes on waiting for the
    canceled result; a second one raises KeyboardInterrupt. If the server is lost or the wait is
    interrupted, the run is recorded ``interrupted`` and the exception goes on.
    """
    feedback: list[dict[str, Any]] = []

    def drain(first_timeout: float, everything: bool = False) -> None:
        # The feedback that is there (the first waited for up to first_timeout), recorded in one
        # transaction. Unless ``everything``, for at most about poll_s: feedback can come faster
        # than it is recorded, and the result (or its timeout) is looked at between batches.
        batch: list[dict[str, Any]] = []
        item = goal.next_feedback(first_timeout)
        deadline = time.monotonic() + poll_s
        while item is not None:
            batch.append(item)
            if on_feedback is not None:
                on_feedback(item)
            if not everything and time.monotonic() >= deadline:
                break
            item = goal.next_feedback(0.0)
        feedback.extend(batch)
        if recording is not None and batch:
            recording.feedback_batch(batch)

    failovers_seen = 0

    def check_failovers() -> None:
        nonlocal failovers_seen
        failovers = goal.failovers if hasattr(goal, "failovers") else []
        for failover in failovers[failovers_seen:]:
            if recording is not None:
                recording.note(failover_note(failover))
                recording.server(failover["to"])
            if on_failover is not None:
                on_failover(failover)
        failovers_seen = len(failovers)

    if recording is not None and hasattr(goal, "server_id"):
        recording.server(goal.server_id)
    canceled = False
    run = None
    try:
        while run is None:
            try:
                drain(poll_s)
                check_failovers()
                run = goal.result(0.0)
            except KeyboardInterrupt:
                if on_interrupt is None or canceled:
                    raise
                canceled = True
                goal.cancel(5.0)
                on_interrupt()
        drain(0.0, everything=True)  # feedback that arrived with the result
        check_failovers()
    except BaseException as error:
        if recording is not None:
            reason = "stopped waiting for the canceled goal" if isinstance(error, KeyboardInterrupt) else str(error)
            # Past its result timeout the client gave the goal up (and asked its server to stop).
            recording.finish("aborted" if isinstance(error, ResultTimeout) else "interrupted", reason, None)
        raise
    run.feedback = feedback
    if recording is not None:
        recording.finish(run.status, run.message, run.record, run.estimated_normals)
    return run
