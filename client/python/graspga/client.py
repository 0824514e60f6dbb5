"""The Python API over graspga._native: objects, offline planning, and the DDS client."""

from __future__ import annotations

import json
import time
import warnings
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

from . import _native
from .errors import GoalRejected, GraspgaError, ServerNotFound  # noqa: F401 (GraspgaError is re-exported)

FeedbackCallback = Callable[[Mapping[str, Any]], Any]


@dataclass
class LoadedObject:
    """Surface points with unit inward normals."""

    name: str
    source: str
    positions: np.ndarray  #: (N, 3)
    normals: np.ndarray  #: (N, 3), unit, inward
    normals_origin: str
    warnings: tuple[str, ...] = ()  #: what the reader skipped, e.g. a PLY header line it does not know
    scale: float = 1.0  #: the factor its coordinates were scaled by


def load_object(
    name_or_path: str, points: int = 1200, seed: int = 1, scale: float = 1.0, fit_size: float = 0.0
) -> LoadedObject:
    """A built-in object (duck, ellipsoid42, torus), a mesh file sampled with ``points`` points,
    or a point file; sampled exactly as ``graspga-offline --seed`` samples it, and sized as its
    ``--scale`` or ``--fit-size`` (the bounding-box diagonal; docs/hands.md). What the reader
    skipped is in ``warnings`` and is also issued as a ``UserWarning``."""
    loaded = _native.load_object(str(name_or_path), points, seed, scale, fit_size)
    for message in loaded["warnings"]:
        warnings.warn(message, UserWarning, stacklevel=2)
    return LoadedObject(
        loaded["name"],
        loaded["source"],
        loaded["positions"],
        loaded["normals"],
        loaded["normals_origin"],
        tuple(loaded["warnings"]),
        loaded["scale"],
    )


def epsilon(
    positions: np.ndarray,
    normals: np.ndarray,
    grasps: np.ndarray,
    *,
    friction_half_angle_deg: float = 10.0,
    cone_edges: int = 8,
    metric: str = "L1",
    evaluator: str = "fast",
    half_angle: float | None = None,
) -> np.ndarray:
    """Ferrari-Canny epsilon of each grasp (K, D), D = 3 to 5 contact indices; 0 where not force
    closure. ``evaluator``: "fast" (exact) or "qhull" (the reference). ``half_angle`` is the
    older name of ``friction_half_angle_deg``."""
    angle = friction_half_angle_deg if half_angle is None else half_angle
    return _native.epsilon(positions, normals, np.atleast_2d(np.asarray(grasps)), angle, cone_edges, metric, evaluator)


@dataclass
class Run:
    """One planning run: the ``graspga.run/1`` record with numpy arrays where they help."""

    record: dict[str, Any]
    status: str = "succeeded"
    message: str = ""
    goal_id: str | None = None
    positions: np.ndarray | None = None
    normals: np.ndarray | None = None
    estimated_normals: np.ndarray | None = None
    feedback: list[dict[str, Any]] = field(default_factory=list)

    @property
    def grasps(self) -> list[dict[str, Any]]:
        """Distinct force-closure grasps, best first (indices, contacts, normals, epsilon, pose)."""
        return self.record.get("grasps", [])

    @property
    def generations(self) -> list[dict[str, Any]]:
        return self.record.get("generations", [])

    @property
    def best_epsilon(self) -> float:
        return self.grasps[0]["epsilon"] if self.grasps else 0.0

    @property
    def unique_force_closure(self) -> int:
        return int(self.record.get("unique_force_closure", 0))

    def contacts(self, rank: int = 0) -> np.ndarray:
        """The (D, 3) contact positions of the grasp of that rank (D: the run's fingers)."""
        return np.asarray(self.grasps[rank]["contacts"])

    def to_json(self) -> str:
        return json.dumps(self.record, indent=2)


def plan_offline(
    positions: np.ndarray,
    normals: np.ndarray,
    *,
    name: str = "object",
    source: str = "python",
    on_generation: FeedbackCallback | None = None,
    **options: Any,
) -> Run:
    """Plans in this process (no server). ``options``: the request fields graspga-offline takes
    (``graspga.schema()``, by name or alias: method, seed, population, ..., threads, evaluator);
    the others take their defaults. ``on_generation`` may return False to stop.
    :raises ValueError: naming a bad or unknown option."""
    text = _native.plan_offline(positions, normals, name, source, options, on_generation)
    record = json.loads(text)
    return Run(
        record,
        "canceled" if record.get("stopped") else "succeeded",
        "",
        None,
        np.asarray(positions, dtype=float),
        np.asarray(normals, dtype=float),
    )


class Goal:
    """A goal on a server: its acceptance, feedback, result and cancel."""

    def __init__(self, handle: Any, positions: np.ndarray | None, normals: np.ndarray | None):
        self._handle = handle
        self._positions = positions
        self._normals = normals

    @property
    def id(self) -> str:
        return self._handle.id

    @property
    def parameters(self) -> dict[str, Any] | None:
        """The request fields the goal carries, by name, as sent (None for an attached goal)."""
        return self._handle.parameters

    @property
    def status(self) -> int:
        """The last ROS 2 status code seen for the goal (0: none seen yet)."""
        return self._handle.status

    @property
    def server_id(self) -> str:
        """The id of the server that accepted the goal (zeros until then)."""
        return self._handle.server_id

    @property
    def failovers(self) -> list[dict[str, Any]]:
        """Each move of the goal to another server after its server was lost or left:
        ``{"from", "to", "lost_after_s"}``, oldest first."""
        return self._handle.failovers

    def wait_accepted(self, timeout: float | None = None) -> None:
        """Waits for the server's answer; the client sends the goal again while none comes.
        ``timeout`` None waits as long as the goal's result timeout allows.
        :raises GoalRejected: with the server's reason. :raises ServerNotFound: no answer within
        ``timeout``. :raises ResultTimeout: the goal's result timeout passed."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            left = 0.1 if deadline is None else max(0.0, min(0.1, deadline - time.monotonic()))
            answer = self._handle.wait_accepted(left)
            if answer == "accepted":
                return
            if answer == "rejected":
                raise GoalRejected(self._handle.rejection_reason)
            if deadline is not None and time.monotonic() >= deadline:
                raise ServerNotFound(f"the server did not answer goal {self.id} within {timeout:g} s")

    def next_feedback(self, timeout: float) -> dict[str, Any] | None:
        return self._handle.next_feedback(timeout)

    def result(self, timeout: float) -> Run | None:
        """The finished run, or None if it is not done within the timeout."""
        answer = self._handle.wait_result(timeout)
        if answer is None:
            return None
        record = json.loads(answer["record"]) if answer["record"] else {}
        return Run(
            record,
            answer["status_name"],
            answer["message"],
            self.id,
            self._positions,
            self._normals if self._normals is not None else answer["estimated_normals"],
            answer["estimated_normals"],
        )

    def cancel(self, timeout: float = 5.0) -> dict[str, Any]:
        return self._handle.cancel(timeout)


class Client:
    """A DDS client of graspga-server. ``with Client() as c:`` closes its DDS entities on exit.
    ``security``: a DDS-Security directory (docs/security.md).
    :raises SecurityError: naming a bad security directory or file, credentials Fast DDS refused,
        or a topic the identity's permissions do not allow a client (e.g. a ``monitor``'s)."""

    def __init__(
        self,
        domain: int | None = None,
        action_name: str = _native.DEFAULT_ACTION_NAME,
        profile: str = "",
        security: str = "",
    ):
        self.domain = _native.default_domain_id() if domain is None else int(domain)
        self.action_name = action_name
        self._native = _native.Client(self.domain, action_name, profile, security)

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self._native.close()

    def wait_for_server(self, timeout: float = 10.0) -> bool:
        return self._native.wait_for_server(timeout)

    def set_server_grace(self, seconds: float) -> None:
        """How long waits go on with every server lost (stopped, or gone) before they raise
        :class:`ServerLost`; a server that resumes, or another, takes the goals over within it.
        Default 10 s."""
        self._native.set_server_grace(seconds)

    @property
    def servers(self) -> list[dict[str, Any]]:
        """Every live server's advertised state: id, host, pid, workers, max_queued, accepting,
        running and queued goal ids."""
        return self._native.servers

    def require_server(self, timeout: float = 10.0) -> None:
        if not self.wait_for_server(timeout):
            raise ServerNotFound(
                f"no graspga server for action '{self.action_name}' on domain {self.domain} within "
                f"{timeout:g} s (is graspga-server running with the same --domain and --action-name?)"
            )

    def submit(
        self,
        positions: np.ndarray,
        normals: np.ndarray | None = None,
        *,
        name: str = "object",
        source: str = "python",
        goal_id: str | None = None,
        result_timeout: float | None = None,
        **options: Any,
    ) -> Goal:
        """Publishes a goal (options as :meth:`plan`) and returns it without waiting.
        ``result_timeout``: seconds the whole goal may take (None: its time limit + 60, or 3600
        without one; 0: no limit); past it the server is asked to cancel it and waits raise
        :class:`ResultTimeout`."""
        positions = np.ascontiguousarray(positions, dtype=float)
        normals = None if normals is None else np.ascontiguousarray(normals, dtype=float)
        handle = self._native.submit(positions, normals, name, source, goal_id, result_timeout, **options)
        return Goal(handle, positions, normals)

    def attach(self, goal_id: str) -> Goal:
        """A goal submitted elsewhere, e.g. by another process: its result and feedback from now."""
        return Goal(self._native.attach(goal_id), None, None)

    def plan(
        self,
        positions: np.ndarray,
        normals: np.ndarray | None = None,
        *,
        name: str = "object",
        source: str = "python",
        on_feedback: FeedbackCallback | None = None,
        server_timeout: float = 10.0,
        goal_id: str | None = None,
        recorder: Any = None,
        result_timeout: float | None = None,
        **options: Any,
    ) -> Run:
        """Plans on a server and waits for the result, calling ``on_feedback(dict)`` per
        generation. ``options``: the request fields a goal carries (``graspga.schema()``, by name
        or alias). With a :class:`graspga.Recorder`, the run is recorded as it goes.
        ``result_timeout`` bounds the whole wait (see :meth:`submit`).
        :raises ServerNotFound, GoalRejected, ServerLost, ResultTimeout:"""
        from .recording import GoalRecording, follow_goal, wait_accepted

        self.require_server(server_timeout)
        self.set_server_grace(server_timeout)
        goal = self.submit(
            positions, normals, name=name, source=source, goal_id=goal_id, result_timeout=result_timeout, **options
        )
        recording = None
        if recorder is not None:
            recording = GoalRecording.start(
                recorder,
                goal_id=goal.id,
                origin="client",
                object_name=name,
                object_source=source,
                positions=positions,
                normals=normals,
                parameters=goal.parameters,
            )
        wait_accepted(goal, None, recording)
        return follow_goal(goal, recording=recording, on_feedback=on_feedback)
