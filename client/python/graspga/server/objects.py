"""Objects uploaded to `graspga serve`: checked by the project's own readers, kept in a data
directory beside the run database, and planned on by their stored path.

A file is stored as ``<data dir>/<first 16 hex digits of its sha256>/<stem><extension>``, where
the stem is the uploaded name's, reduced to letters, digits, ``_``, ``-`` and ``.``. Nothing of
the uploaded name but that reaches the file system: no directory part, no ``..``, no NUL. The
extension is one the readers know; it decides how the file is read (``load_object``). The
database's ``objects`` table (migration 5) names each file relative to the data directory.
"""

from __future__ import annotations

import hashlib
import os
import re
import uuid
from pathlib import Path, PurePath
from typing import Any, Callable, TypeVar

from .. import _native
from ..errors import RecorderError
from ..recorder import Recorder
from .limits import MAX_STORED_STEM, UPLOAD_CHECK_POINTS

#: Mesh formats (read with assimp) and point formats (PLY without faces, text x y z [nx ny nz]).
MESH_EXTENSIONS = (".obj", ".stl", ".ply", ".off", ".dae", ".gltf", ".glb")
POINT_EXTENSIONS = (".xyz", ".txt", ".pts")
EXTENSIONS = MESH_EXTENSIONS + POINT_EXTENSIONS

#: The prefix of an uploaded object's name in POST /api/runs.
REFERENCE_PREFIX = "upload:"

T = TypeVar("T")
#: Runs a query on the run database: ``lambda query: query(recorder)``, or one that takes a lock.
Using = Callable[[Callable[[Recorder], T]], T]


class UploadError(Exception):
    """A file refused: ``kind`` is "type" (an extension the readers do not know) or "content"
    (the readers' message)."""

    def __init__(self, kind: str, message: str):
        super().__init__(message)
        self.kind = kind


def default_data_dir(db_path: str | os.PathLike[str]) -> Path:
    """``runs.sqlite`` -> ``runs.objects/`` beside it."""
    db = Path(db_path)
    return db.with_name(db.stem + ".objects")


def safe_stem(file_name: str) -> str:
    """The stem a stored file gets: the uploaded name's last component without its extension,
    reduced to [A-Za-z0-9_.-], at most 64 characters, "object" if nothing is left."""
    last = PurePath(file_name.replace("\\", "/")).name
    stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", os.path.splitext(last)[0]).strip("._")
    return stem[:MAX_STORED_STEM] or "object"


def extension_of(file_name: str) -> str:
    """The lower-case extension if the readers know it. :raises UploadError: ("type")"""
    extension = os.path.splitext(file_name)[1].lower()
    if extension not in EXTENSIONS:
        raise UploadError("type", f"{file_name}: unsupported file type; expected one of {', '.join(EXTENSIONS)}")
    return extension


class ObjectStore:
    """The data directory and the ``objects`` table of one run database."""

    def __init__(self, data_dir: str | os.PathLike[str]):
        self.data_dir = Path(data_dir).resolve()

    def save(self, using: Using, file_name: str, data: bytes) -> tuple[dict[str, Any], bool]:
        """Checks ``data`` (uploaded as ``file_name``) with the project's readers and stores it.
        Returns (its entry, whether it is new); the same bytes again give the stored entry. A new
        entry carries the readers' ``warnings`` (e.g. a skipped PLY header line), if any.
        ``using`` runs each (short) database query; the readers run outside it, since a big point
        file's normals take seconds.

        :raises UploadError: for an unknown extension or a file the readers refuse, with their
            message naming the file by ``file_name``.
        """
        extension = extension_of(file_name)
        sha256 = hashlib.sha256(data).hexdigest()
        existing = using(lambda recorder: recorder.find_object(sha256))
        if existing is not None and self._file(existing).is_file():
            return self.entry(existing), False
        folder = self._inside(self.data_dir / sha256[:16])
        folder.mkdir(parents=True, exist_ok=True)
        # A recorded object whose file was deleted gets it back where its row says.
        name = Path(existing["path"]).name if existing is not None else safe_stem(file_name) + extension
        target = self._inside(folder / name)
        # Written under a name no other upload uses, checked there, then renamed into place.
        incoming = self._inside(folder / f".incoming-{uuid.uuid4().hex}{extension}")
        try:
            incoming.write_bytes(data)
            found = self._check(incoming, file_name)
            os.replace(incoming, target)
            warnings = found.pop("warnings")
        finally:
            incoming.unlink(missing_ok=True)
        entry = dict(
            name=target.stem,
            file_name=file_name,
            path=str(target.relative_to(self.data_dir)),
            sha256=sha256,
            bytes=len(data),
            **found,
        )
        recorded, new = using(lambda recorder: self._record(recorder, entry))
        return ({**recorded, "warnings": warnings} if warnings else recorded), new

    def _record(self, recorder: Recorder, entry: dict[str, Any]) -> tuple[dict[str, Any], bool]:
        object_id, new = recorder.add_object(**entry)
        return self.entry(recorder.get_object(object_id)), new

    def resolve(self, recorder: Recorder, reference: str) -> str:
        """The stored file's absolute path of ``upload:<id>``.

        :raises LookupError: naming the problem if there is no such object or its file is gone.
        """
        text = reference[len(REFERENCE_PREFIX) :]
        if not text.isascii() or not text.isdigit():
            raise LookupError(f"expected upload:<id> (GET /api/objects), got '{reference}'")
        try:
            row = recorder.get_object(int(text))
        except RecorderError:
            raise LookupError(f"no uploaded object {int(text)}") from None
        try:
            path = self._file(row)
        except UploadError as error:  # a row edited to lead outside
            raise LookupError(str(error)) from None
        if not path.is_file():
            raise LookupError(f"uploaded object {row['id']} ({row['file_name']}): its file {path} is gone")
        return str(path)

    def list(self, recorder: Recorder) -> list[dict[str, Any]]:
        return [self.entry(row) for row in recorder.list_objects()]

    @staticmethod
    def entry(row: dict[str, Any]) -> dict[str, Any]:
        """An ``objects`` row as GET /api/objects lists it."""
        keys = ("id", "name", "file_name", "kind", "bytes", "vertices", "faces", "points", "normals_origin", "sha256")
        return {
            "object": f"{REFERENCE_PREFIX}{row['id']}",
            **{key: row[key] for key in keys},
            "created": row["created_at"],
        }

    # -- plumbing ------------------------------------------------------------------------
    def _file(self, row: dict[str, Any]) -> Path:
        return self._inside(self.data_dir / row["path"])

    def _inside(self, path: Path) -> Path:
        """``path`` resolved (symlinks followed); refused unless it is inside the data directory."""
        resolved = path.resolve()
        if self.data_dir not in resolved.parents:
            raise UploadError("content", f"refused: '{path}' is outside the data directory {self.data_dir}")
        return resolved

    @staticmethod
    def _check(path: Path, file_name: str) -> dict[str, Any]:
        """What the readers find in the file: kind, counts and where its normals come from.
        :raises UploadError: with their message, the stored path replaced by ``file_name``."""
        try:
            loaded = _native.load_object(str(path), points=UPLOAD_CHECK_POINTS, seed=1)
            kind = "mesh" if loaded["source"].startswith("mesh:") else "points"
            surface = _native.object_surface(loaded["source"]) if kind == "mesh" else None
        except (ValueError, RuntimeError) as error:
            message = str(error).replace(str(path), file_name)
            raise UploadError("content", message) from None
        return {
            "kind": kind,
            "vertices": None if surface is None else len(surface["vertices"]),
            "faces": None if surface is None else len(surface["faces"]),
            "points": len(loaded["positions"]) if kind == "points" else None,
            "normals_origin": loaded["normals_origin"],
            "warnings": [warning.replace(str(path), file_name) for warning in loaded["warnings"]],
        }
