"""graspga: 4-finger frictional force-closure grasps from surface points.

The Python front of the graspga grasp-planning service (a ROS 2-style DDS action) and of its C++
core::

    import graspga
    duck = graspga.load_object("duck", points=1200, seed=7)
    with graspga.Client(domain=0) as client:
        run = client.plan(duck.positions, duck.normals, name="duck", seed=7,
                          on_feedback=lambda f: print(f["generation"], f["best_epsilon"]))
    print(run.status, run.best_epsilon, run.grasps[0]["indices"])

Offline (no server): :func:`plan_offline` and :func:`epsilon`. The request fields every front
end takes, with defaults and ranges: :func:`schema`.
"""

from ._native import builtin_objects, estimate_normals, write_ply
from .client import Client, Run, epsilon, load_object, plan_offline
from .errors import GoalRejected, GraspgaError, RecorderError, ResultTimeout, SecurityError, ServerLost, ServerNotFound
from .fields import schema
from .recorder import Recorder

__all__ = [
    "Client",
    "Run",
    "GraspgaError",
    "GoalRejected",
    "ServerNotFound",
    "ServerLost",
    "ResultTimeout",
    "SecurityError",
    "Recorder",
    "RecorderError",
    "load_object",
    "plan_offline",
    "epsilon",
    "estimate_normals",
    "write_ply",
    "builtin_objects",
    "schema",
]
__version__ = "0.1.0"
