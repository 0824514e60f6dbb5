"""SQLite run recorder: every run, its object's points, its generations and its grasps.

Rows are written as feedback streams in, so a run interrupted by a crash keeps everything
received so far (it is marked ``interrupted`` when the recording process is found dead); the final
result then fills in any generation that feedback missed. WAL mode and short transactions let
several processes record into one file at once. The schema is versioned; ``MIGRATIONS``
(graspga.recorder_schema) upgrades older files in place.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import sqlite3
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from . import fields
from .errors import RecorderError
from .recorder_schema import (  # noqa: F401 (MIGRATIONS is re-exported)
    GRASP_COLUMNS,
    GRASP_MEASURES,
    MIGRATIONS,
    column_value,
    grasp_from_row,
    grasp_row,
    migrate,
    tuples_names,
)

#: Where runs are recorded unless ``--db`` says otherwise.
DEFAULT_DB = Path(os.environ.get("XDG_DATA_HOME", Path.home() / ".local" / "share")) / "graspga" / "runs.sqlite"

#: Statuses a run can have. ``running`` until the result arrives.
STATUSES = ("running", "succeeded", "canceled", "aborted", "rejected", "interrupted")


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="milliseconds")


def _pid_alive(pid: int | None) -> bool:
    if not pid:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class Recorder:
    """One connection to a run database. Use as a context manager or call :meth:`close`."""

    def __init__(self, path: str | os.PathLike[str] = DEFAULT_DB):
        self.path = Path(path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None, check_same_thread=False)
        except (OSError, sqlite3.Error) as error:
            raise RecorderError(f"cannot open run database '{self.path}': {error}") from error
        self._db.row_factory = sqlite3.Row
        try:
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA foreign_keys=ON")
            self._db.execute("PRAGMA busy_timeout=30000")
            migrate(self._db, self.path)
        except sqlite3.DatabaseError as error:
            self._db.close()
            raise RecorderError(f"'{self.path}' is not a graspga run database: {error}") from error

    # -- schema --------------------------------------------------------------------------
    @property
    def schema_version(self) -> int:
        return self._db.execute("SELECT version FROM schema_version").fetchone()[0]

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> "Recorder":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- writing -------------------------------------------------------------------------
    def start_run(
        self,
        *,
        goal_id: str | None,
        origin: str,
        object_name: str,
        object_source: str,
        positions: np.ndarray,
        normals: np.ndarray | None,
        parameters: Mapping[str, Any],
    ) -> int:
        """Records a run that is starting; returns its id. ``parameters`` holds the request fields
        by name (those a goal carries are stored; see :func:`graspga.fields.record_parameters`).
        Points are stored right away."""
        with self._transaction():
            return self._insert_run(
                goal_id=goal_id,
                origin=origin,
                object_name=object_name,
                object_source=object_source,
                positions=positions,
                normals=normals,
                parameters=parameters,
            )

    def _insert_run(
        self,
        *,
        goal_id: str | None,
        origin: str,
        object_name: str,
        object_source: str,
        positions: np.ndarray,
        normals: np.ndarray | None,
        parameters: Mapping[str, Any],
        batch: tuple[int, str] | None = None,
    ) -> int:
        positions = np.ascontiguousarray(positions, dtype="<f8").reshape(-1, 3)
        names = [entry["name"] for entry in fields.wire_fields()]
        columns = [
            "goal_id",
            "created_at",
            "origin",
            "recorder_pid",
            "recorder_host",
            "object_name",
            "object_source",
            "num_points",
            "status",
            *names,
            "batch_id",
            "batch_item",
        ]
        values = [
            goal_id,
            _now(),
            origin,
            os.getpid(),
            os.uname().nodename,
            object_name,
            object_source,
            len(positions),
            "running",
            *(column_value(name, parameters.get(name)) for name in names),
            *(batch if batch is not None else (None, None)),
        ]
        cursor = self._db.execute(
            f"INSERT INTO runs ({', '.join(f'[{column}]' for column in columns)}) "
            f"VALUES ({', '.join('?' for _ in columns)})",
            values,
        )
        run_id = int(cursor.lastrowid)
        self._db.execute(
            "INSERT INTO points (run_id, count, positions, normals) VALUES (?, ?, ?, ?)",
            (
                run_id,
                len(positions),
                positions.tobytes(),
                None
                if normals is None or len(normals) == 0
                else np.ascontiguousarray(normals, dtype="<f8").reshape(-1, 3).tobytes(),
            ),
        )
        return run_id

    def add_generation(self, run_id: int, generation: Mapping[str, Any]) -> None:
        """Records one generation's progress (idempotent: a generation is stored once)."""
        self.add_generations(run_id, [generation])

    def add_generations(self, run_id: int, generations: Sequence[Mapping[str, Any]]) -> None:
        """Records generations' progress in one transaction (idempotent, as add_generation): a
        client that records feedback in batches keeps up with a server that sends faster than
        one commit per generation allows."""
        if not generations:
            return
        with self._transaction():
            self._db.executemany(
                """INSERT OR REPLACE INTO generations VALUES (?, ?, ?, ?, ?, ?, ?)""",
                [
                    (
                        run_id,
                        int(generation["generation"]),
                        int(generation["evaluations"]),
                        float(generation["best_epsilon"]),
                        float(generation["mean_fitness"]),
                        int(generation["unique_force_closure"]),
                        json.dumps(list(map(int, generation["best_grasp"]))),
                    )
                    for generation in generations
                ],
            )
            last = generations[-1]
            self._db.execute(
                """UPDATE runs SET evaluations = ?, unique_force_closure = ?,
                       best_epsilon = MAX(COALESCE(best_epsilon, 0), ?) WHERE id = ?""",
                (
                    int(last["evaluations"]),
                    int(last["unique_force_closure"]),
                    max(float(generation["best_epsilon"]) for generation in generations),
                    run_id,
                ),
            )

    def finish_run(
        self,
        run_id: int,
        status: str,
        message: str,
        record: Mapping[str, Any] | None,
        estimated_normals: np.ndarray | None = None,
    ) -> None:
        """Records the end of a run: its status and, with the graspga.run/1 ``record``, every
        generation feedback missed and the result grasps."""
        if status not in STATUSES:
            raise ValueError(f"unknown run status '{status}'")
        with self._transaction():
            self._finish_rows(run_id, status, message, record, estimated_normals)

    def record_run(
        self,
        record: Mapping[str, Any],
        positions: np.ndarray,
        normals: np.ndarray | None,
        *,
        origin: str,
        status: str = "succeeded",
        message: str = "",
        goal_id: str | None = None,
        estimated_normals: np.ndarray | None = None,
        batch: tuple[int, str] | None = None,
    ) -> int:
        """Records a finished run from its graspga.run/1 ``record`` and points in one
        transaction; with ``batch`` (batch id, item) the run is that item's entry in the batch
        ledger, so the run and the item being done are one fact. Returns the run id.
        :raises sqlite3.IntegrityError: if the batch already has a run for the item."""
        if status not in STATUSES:
            raise ValueError(f"unknown run status '{status}'")
        with self._transaction():
            run_id = self._insert_run(
                goal_id=goal_id,
                origin=origin,
                object_name=record["object"]["name"],
                object_source=record["object"].get("source", ""),
                positions=np.asarray(positions, dtype=float),
                normals=None if normals is None else np.asarray(normals, dtype=float),
                parameters=fields.record_parameters(record),
                batch=batch,
            )
            self._finish_rows(run_id, status, message, record, estimated_normals)
        return run_id

    def _finish_rows(
        self,
        run_id: int,
        status: str,
        message: str,
        record: Mapping[str, Any] | None,
        estimated_normals: np.ndarray | None,
    ) -> None:
        if record is not None:
            for generation in record.get("generations", []):
                self._db.execute(
                    "INSERT OR IGNORE INTO generations VALUES (?, ?, ?, ?, ?, ?, ?)",
                    (
                        run_id,
                        generation["generation"],
                        generation["evaluations"],
                        generation["best_epsilon"],
                        generation["mean_fitness"],
                        generation["unique_force_closure"],
                        json.dumps(generation["best_grasp"]),
                    ),
                )
            self._db.execute("DELETE FROM grasps WHERE run_id = ?", (run_id,))
            insert = f"INSERT INTO grasps ({', '.join(GRASP_COLUMNS)}) VALUES ({', '.join('?' * len(GRASP_COLUMNS))})"
            for rank, grasp in enumerate(record.get("grasps", [])):
                self._db.execute(insert, grasp_row(run_id, rank, grasp))
            grasps = record.get("grasps", [])
            generations = record.get("generations", [])
            # The best epsilon, wherever sort_by put it.
            best = (
                max(g["epsilon"] for g in grasps)
                if grasps
                else (generations[-1]["best_epsilon"] if generations else 0.0)
            )
            obj = record.get("object", {})
            self._db.execute(
                """UPDATE runs SET evaluations = ?, unique_force_closure = ?,
                       final_population_force_closure = ?, best_epsilon = ?, elapsed_s = ?,
                       centroid = ?, torque_scale = ?, hand_fits = ?, object_scale = ? WHERE id = ?""",
                (
                    record.get("evaluations"),
                    record.get("unique_force_closure"),
                    record.get("final_population_force_closure"),
                    best,
                    record.get("elapsed_s"),
                    json.dumps(obj.get("centroid")) if obj.get("centroid") is not None else None,
                    obj.get("torque_scale"),
                    json.dumps(record["hand_fits"]) if record.get("hand_fits") else None,
                    obj.get("scale"),
                    run_id,
                ),
            )
        if estimated_normals is not None and len(estimated_normals):
            self._db.execute(
                "UPDATE points SET normals = ? WHERE run_id = ? AND normals IS NULL",
                (np.ascontiguousarray(estimated_normals, dtype="<f8").tobytes(), run_id),
            )
        self._db.execute(
            "UPDATE runs SET status = ?, message = ?, finished_at = ? WHERE id = ?",
            (status, message, _now(), run_id),
        )

    def set_object_scale(self, run_id: int, scale: float) -> None:
        """The factor the run's object was scaled by before it was sent (``object.scale``)."""
        with self._Transaction(self._db):
            self._db.execute("UPDATE runs SET object_scale = ? WHERE id = ?", (scale, run_id))

    # -- batches (graspga batch) ---------------------------------------------------------
    def start_batch(self, input_path: str, options: Mapping[str, Any], offline: bool) -> int:
        """A new batch of ``input_path`` (a directory or manifest) planned with the command
        line's request fields ``options``; returns its id."""
        with self._transaction():
            cursor = self._db.execute(
                "INSERT INTO batches (created_at, input, options, offline) VALUES (?, ?, ?, ?)",
                (_now(), input_path, json.dumps(dict(options), sort_keys=True), int(offline)),
            )
        return int(cursor.lastrowid)

    def latest_batch(self, input_path: str) -> dict[str, Any] | None:
        """The newest batch of ``input_path``: id, created_at, input, options (dict), offline."""
        row = self._db.execute(
            "SELECT * FROM batches WHERE input = ? ORDER BY id DESC LIMIT 1", (input_path,)
        ).fetchone()
        if row is None:
            return None
        return {**dict(row), "options": json.loads(row["options"]), "offline": bool(row["offline"])}

    def batch_runs(self, batch_id: int) -> dict[str, int]:
        """The ledger of a batch: the run id of every item done, by item."""
        rows = self._db.execute(
            "SELECT batch_item, id FROM runs WHERE batch_id = ? ORDER BY id", (batch_id,)
        ).fetchall()
        return {row["batch_item"]: int(row["id"]) for row in rows}

    # -- uploaded objects ---------------------------------------------------------------
    _OBJECT_COLUMNS = (
        "name",
        "file_name",
        "path",
        "sha256",
        "bytes",
        "kind",
        "vertices",
        "faces",
        "points",
        "normals_origin",
    )

    def add_object(self, **entry: Any) -> tuple[int, bool]:
        """Records an uploaded object (the columns of ``objects`` but id and created_at) unless
        one of the same sha256 is there. Returns (its id, whether it is new)."""
        with self._transaction():
            row = self._db.execute("SELECT id FROM objects WHERE sha256 = ?", (entry["sha256"],)).fetchone()
            if row is not None:
                return int(row["id"]), False
            columns = ", ".join(self._OBJECT_COLUMNS)
            cursor = self._db.execute(
                f"INSERT INTO objects (created_at, {columns}) VALUES (?{', ?' * len(self._OBJECT_COLUMNS)})",
                (_now(), *(entry[name] for name in self._OBJECT_COLUMNS)),
            )
        return int(cursor.lastrowid), True

    def find_object(self, sha256: str) -> dict[str, Any] | None:
        """The uploaded object of this content, or None."""
        row = self._db.execute("SELECT * FROM objects WHERE sha256 = ?", (sha256,)).fetchone()
        return None if row is None else dict(row)

    def get_object(self, object_id: int) -> dict[str, Any]:
        """An uploaded object's row. :raises RecorderError: if there is none."""
        row = self._db.execute("SELECT * FROM objects WHERE id = ?", (object_id,)).fetchone()
        if row is None:
            raise RecorderError(f"no uploaded object {object_id} in '{self.path}'")
        return dict(row)

    def list_objects(self) -> list[dict[str, Any]]:
        """Every uploaded object, newest first."""
        return [dict(row) for row in self._db.execute("SELECT * FROM objects ORDER BY id DESC")]

    def add_note(self, run_id: int, note: str) -> None:
        """Appends a line to the run's notes (a failover, a resumed recording...)."""
        with self._transaction():
            self._db.execute(
                "UPDATE runs SET notes = CASE WHEN notes IS NULL OR notes = '' THEN ? ELSE notes || char(10) || ? END "
                "WHERE id = ?",
                (note, note, run_id),
            )

    def set_server(self, run_id: int, server_id: str) -> None:
        """The server that runs (or ran) the goal."""
        with self._transaction():
            self._db.execute("UPDATE runs SET server_id = ? WHERE id = ?", (server_id, run_id))

    def interrupted_runs(self) -> list[dict[str, Any]]:
        """Runs recorded ``interrupted`` that name a goal: those ``graspga runs --resume`` asks
        the servers about, oldest first."""
        self._mark_interrupted()
        rows = self._db.execute(
            "SELECT * FROM runs WHERE status = 'interrupted' AND goal_id IS NOT NULL ORDER BY id"
        ).fetchall()
        return [self._run_row(row) for row in rows]

    def delete_run(self, run_id: int) -> None:
        with self._transaction():
            if self._db.execute("DELETE FROM runs WHERE id = ?", (run_id,)).rowcount == 0:
                raise RecorderError(f"no run {run_id} in '{self.path}'")

    # -- reading -------------------------------------------------------------------------
    def _mark_interrupted(self) -> None:
        """Runs still 'running' whose recording process on this host is gone were interrupted."""
        host = os.uname().nodename
        stale = [
            row["id"]
            for row in self._db.execute(
                "SELECT id, recorder_pid FROM runs WHERE status = 'running' AND recorder_host = ?", (host,)
            )
            if not _pid_alive(row["recorder_pid"])
        ]
        for run_id in stale:
            self._db.execute(
                "UPDATE runs SET status = 'interrupted', message = COALESCE(message, "
                "'the recording process ended before the result arrived') WHERE id = ? AND status = 'running'",
                (run_id,),
            )

    def list_runs(self, limit: int | None = None) -> list[dict[str, Any]]:
        """Every run, newest first, as plain dicts (the columns of ``runs``)."""
        self._mark_interrupted()
        query = "SELECT * FROM runs ORDER BY id DESC" + (" LIMIT ?" if limit else "")
        rows = self._db.execute(query, (limit,) if limit else ()).fetchall()
        return [self._run_row(row) for row in rows]

    def get_run(self, run_id: int) -> dict[str, Any]:
        """One run's row. :raises RecorderError: if there is none."""
        self._mark_interrupted()
        row = self._db.execute("SELECT * FROM runs WHERE id = ?", (run_id,)).fetchone()
        if row is None:
            raise RecorderError(f"no run {run_id} in '{self.path}'")
        return self._run_row(row)

    def find_run(self, reference: str) -> int:
        """A run id from its number or (a prefix of) its goal id."""
        if reference.isdigit():
            self.get_run(int(reference))
            return int(reference)
        rows = self._db.execute("SELECT id FROM runs WHERE goal_id LIKE ?", (reference + "%",)).fetchall()
        if len(rows) == 1:
            return int(rows[0][0])
        if not rows:
            raise RecorderError(f"no run '{reference}' in '{self.path}'")
        raise RecorderError(f"'{reference}' matches {len(rows)} runs; give more of the goal id")

    def find_goal_run(self, goal_id: str) -> dict[str, Any] | None:
        """The run row of exactly this goal id, or None (not recorded yet)."""
        row = self._db.execute("SELECT * FROM runs WHERE goal_id = ?", (goal_id,)).fetchone()
        return None if row is None else self._run_row(row)

    def last_generation(self, run_id: int) -> dict[str, Any] | None:
        """The newest recorded generation of a run (as generations() lists it), or None."""
        row = self._db.execute(
            "SELECT generation, evaluations, best_epsilon, mean_fitness, unique_force_closure FROM generations "
            "WHERE run_id = ? ORDER BY generation DESC LIMIT 1",
            (run_id,),
        ).fetchone()
        return None if row is None else dict(row)

    def generations(self, run_id: int) -> list[dict[str, Any]]:
        rows = self._db.execute("SELECT * FROM generations WHERE run_id = ? ORDER BY generation", (run_id,))
        return [
            {
                "generation": r["generation"],
                "evaluations": r["evaluations"],
                "best_epsilon": r["best_epsilon"],
                "mean_fitness": r["mean_fitness"],
                "unique_force_closure": r["unique_force_closure"],
                "best_grasp": json.loads(r["best_grasp"]),
            }
            for r in rows
        ]

    def grasps(self, run_id: int) -> list[dict[str, Any]]:
        rows = self._db.execute("SELECT * FROM grasps WHERE run_id = ? ORDER BY rank", (run_id,))
        return [grasp_from_row(r) for r in rows]

    def points(self, run_id: int) -> tuple[np.ndarray, np.ndarray | None]:
        """The run's positions and normals as N x 3 float64 arrays (normals None if unknown)."""
        row = self._db.execute("SELECT * FROM points WHERE run_id = ?", (run_id,)).fetchone()
        if row is None:
            raise RecorderError(f"no run {run_id} in '{self.path}'")
        positions = np.frombuffer(row["positions"], dtype="<f8").reshape(-1, 3)
        normals = None if row["normals"] is None else np.frombuffer(row["normals"], dtype="<f8").reshape(-1, 3)
        return positions, normals

    def run_record(self, run_id: int) -> dict[str, Any]:
        """The run as a ``graspga.run/1`` record (plus id, status and message), shaped as C++
        writes it: every wire field under the group of its wire path (``search``,
        ``contact_model``, ``hand``, ``frame``)."""
        run = self.get_run(run_id)
        groups: dict[str, dict[str, Any]] = {}
        for entry in fields.wire_fields():
            groups.setdefault(fields.record_group(entry), {})[entry["name"]] = run[entry["name"]]
        return {
            "schema": "graspga.run/1",
            "id": run["id"],
            "goal_id": run["goal_id"],
            "status": run["status"],
            "message": run["message"],
            "created_at": run["created_at"],
            "finished_at": run["finished_at"],
            "object": {
                "name": run["object_name"],
                "source": run["object_source"],
                "num_points": run["num_points"],
                "centroid": run["centroid"],
                "torque_scale": run["torque_scale"],
                **({"scale": run["object_scale"]} if run["object_scale"] is not None else {}),
            },
            **groups,
            **({"hand_fits": json.loads(run["hand_fits"])} if run["hand_fits"] else {}),
            "evaluations": run["evaluations"] or 0,
            "unique_force_closure": run["unique_force_closure"] or 0,
            "final_population_force_closure": run["final_population_force_closure"],
            "stopped": run["status"] in ("canceled", "interrupted", "aborted"),
            "elapsed_s": run["elapsed_s"],
            "generations": self.generations(run_id),
            "grasps": self.grasps(run_id),
        }

    @staticmethod
    def _run_row(row: sqlite3.Row) -> dict[str, Any]:
        run = dict(row)
        run["centroid"] = json.loads(run["centroid"]) if run["centroid"] else None
        for name in tuples_names():
            run[name] = json.loads(run[name]) if run[name] is not None else None
        return run

    # -- plumbing ------------------------------------------------------------------------
    class _Transaction:
        def __init__(self, db: sqlite3.Connection):
            self._db = db

        def __enter__(self) -> None:
            self._db.execute("BEGIN IMMEDIATE")

        def __exit__(self, exc_type: object, *rest: object) -> None:
            self._db.execute("COMMIT" if exc_type is None else "ROLLBACK")

    def _transaction(self) -> "Recorder._Transaction":
        return Recorder._Transaction(self._db)


def import_record(
    recorder: Recorder,
    record: Mapping[str, Any],
    positions: Iterable[Iterable[float]],
    normals: Iterable[Iterable[float]] | None,
    origin: str = "import",
    goal_id: str | None = None,
    status: str = "succeeded",
    message: str = "",
) -> int:
    """Records a finished run from its graspga.run/1 record and points in one go."""
    return recorder.record_run(
        record,
        np.asarray(positions, dtype=float),
        None if normals is None else np.asarray(normals, dtype=float),
        origin=origin,
        goal_id=goal_id,
        status=status,
        message=message,
    )
