"""What the API reads: the run database, shared by every request thread, and the surfaces of
the runs' objects, the last few kept."""

from __future__ import annotations

import collections
import os
import threading
from http import HTTPStatus
from typing import Any, Callable

from .. import _native
from ..errors import RecorderError
from ..recorder import Recorder
from .common import RequestError
from .limits import MAX_SURFACE_FACES, SURFACE_CACHE


class Store:
    """The run database, shared by every request thread."""

    def __init__(self, db_path: str | os.PathLike[str]):
        self._recorder = Recorder(db_path)
        self._lock = threading.Lock()
        self._closed = False

    def read(self, query: Callable[[Recorder], Any]) -> Any:
        with self._lock:
            if self._closed:
                raise RecorderError("the server is shutting down")
            return query(self._recorder)

    def run(self, run_id: int) -> dict[str, Any]:
        """The run's row. :raises RequestError: 404 if there is none."""
        try:
            return self.read(lambda r: r.get_run(run_id))
        except RecorderError:
            raise RequestError(HTTPStatus.NOT_FOUND, f"no run {run_id}") from None

    def close(self) -> None:
        with self._lock:
            self._closed = True
            self._recorder.close()


class Surfaces:
    """Object surfaces by source (``builtin:duck``, ``mesh:PATH``), the last few kept: a mesh is
    read by assimp in a child process, which takes tens of milliseconds."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._cache: collections.OrderedDict[str, dict[str, Any]] = collections.OrderedDict()

    def get(self, source: str) -> dict[str, Any]:
        with self._lock:
            if source in self._cache:
                self._cache.move_to_end(source)
                return self._cache[source]
        answer = self._load(source)
        with self._lock:
            self._cache[source] = answer
            while len(self._cache) > SURFACE_CACHE:
                self._cache.popitem(last=False)
        return answer

    @staticmethod
    def _load(source: str) -> dict[str, Any]:
        empty = {"vertex_count": 0, "face_count": 0, "vertices": [], "faces": []}
        try:
            surface = _native.object_surface(source)
        except (ValueError, RuntimeError) as error:
            return {"kind": "unavailable", **empty, "message": f"the surface cannot be read: {error}"}
        if surface is None:
            return {"kind": "points", **empty, "message": "a point set: it has no surface"}
        faces = len(surface["faces"])
        if faces > MAX_SURFACE_FACES:
            return {
                "kind": "unavailable",
                **empty,
                "message": f"the surface has {faces} faces, more than the viewer draws ({MAX_SURFACE_FACES})",
            }
        return {
            "kind": "mesh",
            "vertex_count": len(surface["vertices"]),
            "face_count": faces,
            "vertices": surface["vertices"].ravel().tolist(),
            "faces": surface["faces"].ravel().tolist(),
        }
