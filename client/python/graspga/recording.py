"""Recording one goal, and following it to its result: the one place where a goal's feedback
and result become a recorded run. ``graspga plan``, ``graspga demo``, ``graspga monitor`` and
:meth:`graspga.Client.plan` all go through it."""

from __future__ import annotations

from typing import Any, Callable, Mapping

import numpy as np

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
        self.recorder.add_generation(self.run_id, {**item, "best_grasp": item["best_grasp"]["indices"]})

    def finish(
        self, status: str, message: str, record: Mapping[str, Any] | None, estimated_normals: np.ndarray | None = None
    ) -> None:
        """The goal's end: its status and, with the ``graspga.run/1`` record of its result, every
        generation feedback missed and the grasps."""
        self.recorder.finish_run(self.run_id, status, message, record, estimated_normals)


def wait_accepted(goal: Any, timeout: float, recording: GoalRecording | None = None) -> None:
    """Waits for the server's answer to the goal; a rejection (GoalRejected) or no answer
    (ServerNotFound) is recorded as the run's end and raised."""
    from .client import GoalRejected, ServerNotFound

    try:
        goal.wait_accepted(timeout)
    except (GoalRejected, ServerNotFound) as error:
        if recording is not None:
            recording.finish("rejected" if isinstance(error, GoalRejected) else "aborted", str(error), None)
        raise


def follow_goal(
    goal: Any,
    *,
    recording: GoalRecording | None = None,
    on_feedback: Callable[[Mapping[str, Any]], Any] | None = None,
    on_interrupt: Callable[[], Any] | None = None,
    poll_s: float = 0.1,
) -> Any:
    """Waits for a goal's result, recording each feedback (if ``recording``) and passing it to
    ``on_feedback``, then records the result and returns the :class:`graspga.Run` (its
    ``feedback`` holds every feedback dict, in order).

    With ``on_interrupt``, a first Ctrl-C cancels the goal, calls it, and goes on waiting for the
    canceled result; a second one raises KeyboardInterrupt. If the server is lost or the wait is
    interrupted, the run is recorded ``interrupted`` and the exception goes on.
    """
    feedback: list[dict[str, Any]] = []

    def drain(first_timeout: float) -> None:
        item = goal.next_feedback(first_timeout)
        while item is not None:
            feedback.append(item)
            if recording is not None:
                recording.feedback(item)
            if on_feedback is not None:
                on_feedback(item)
            item = goal.next_feedback(0.0)

    canceled = False
    run = None
    try:
        while run is None:
            try:
                drain(poll_s)
                run = goal.result(0.0)
            except KeyboardInterrupt:
                if on_interrupt is None or canceled:
                    raise
                canceled = True
                goal.cancel(5.0)
                on_interrupt()
        drain(0.0)  # feedback that arrived with the result
    except BaseException as error:
        if recording is not None:
            reason = "stopped waiting for the canceled goal" if isinstance(error, KeyboardInterrupt) else str(error)
            recording.finish("interrupted", reason, None)
        raise
    run.feedback = feedback
    if recording is not None:
        recording.finish(run.status, run.message, run.record, run.estimated_normals)
    return run
