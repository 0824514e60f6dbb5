"""The run database's schema: the migrations that build it, version by version, and a column for
every request field a goal carries. :class:`graspga.recorder.Recorder` runs :func:`migrate` on
every file it opens, so older files are upgraded in place.
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path
from typing import Any, Mapping

from . import fields
from .errors import RecorderError

MIGRATIONS: list[str] = [
    # 1: the first schema.
    """
    CREATE TABLE runs (
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        goal_id TEXT UNIQUE,
        created_at TEXT NOT NULL,
        finished_at TEXT,
        origin TEXT NOT NULL,             -- plan | monitor | serve | offline | import
        recorder_pid INTEGER,
        recorder_host TEXT,
        object_name TEXT NOT NULL,
        object_source TEXT,
        num_points INTEGER NOT NULL,
        method TEXT NOT NULL,
        seed INTEGER,
        population INTEGER,
        generations INTEGER,
        crossover_probability REAL,
        mutation_probability REAL,
        selection TEXT,
        friction_half_angle_deg REAL,
        cone_edges INTEGER,
        metric TEXT,
        top_k INTEGER,
        status TEXT NOT NULL,
        message TEXT,
        evaluations INTEGER,
        unique_force_closure INTEGER,
        final_population_force_closure INTEGER,
        best_epsilon REAL,
        elapsed_s REAL,
        centroid TEXT,                    -- JSON [x, y, z]
        torque_scale REAL
    );
    CREATE TABLE points (
        run_id INTEGER PRIMARY KEY REFERENCES runs(id) ON DELETE CASCADE,
        count INTEGER NOT NULL,
        positions BLOB NOT NULL,          -- float64 little-endian, x y z per point
        normals BLOB                      -- same layout; NULL until known
    );
    CREATE TABLE generations (
        run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
        generation INTEGER NOT NULL,
        evaluations INTEGER NOT NULL,
        best_epsilon REAL NOT NULL,
        mean_fitness REAL NOT NULL,
        unique_force_closure INTEGER NOT NULL,
        best_grasp TEXT NOT NULL,         -- JSON [i, j, k, l]
        PRIMARY KEY (run_id, generation)
    );
    CREATE TABLE grasps (
        run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
        rank INTEGER NOT NULL,
        indices TEXT NOT NULL,            -- JSON [i, j, k, l]
        contacts TEXT NOT NULL,           -- JSON 4 x [x, y, z]
        normals TEXT NOT NULL,            -- JSON 4 x [x, y, z]
        epsilon REAL NOT NULL,
        PRIMARY KEY (run_id, rank)
    );
    CREATE INDEX runs_created ON runs(created_at);
    """,
    # 2: the mutation scheme, now on the wire. Runs recorded before came from the service or
    # plan_offline, which had GAlib's mutator only, or were imported (the scheme was not kept).
    """
    ALTER TABLE runs ADD COLUMN mutation_scheme TEXT;
    UPDATE runs SET mutation_scheme = 'galib' WHERE origin != 'import';
    """,
    # 3: several servers: which one ran the goal, and notes such as a failover to another.
    """
    ALTER TABLE runs ADD COLUMN server_id TEXT;
    ALTER TABLE runs ADD COLUMN notes TEXT;
    """,
    # 4: the hand, the frame, exports and batches. The request fields of issue #17 get their
    # columns here (not from add_field_columns) so that runs recorded before them can say what
    # they were: 4 fingers, no span or separation limit, no excluded region, no approach cone;
    # their frame and unit were not recorded (NULL: unknown). From here on a grasp's indices,
    # contacts and normals (and a generation's best_grasp) have D = fingers entries, not 4.
    # Each grasp's pose (graspga.run/1 grasps[].pose; NULL for grasps recorded before, whose
    # exports compute it).
    # The ledger of `graspga batch`: a run that belongs to a batch names it and its item in the
    # same transaction that records the run, so an item is done exactly when its run is recorded.
    """
    ALTER TABLE runs ADD COLUMN fingers INTEGER;
    ALTER TABLE runs ADD COLUMN max_span REAL;
    ALTER TABLE runs ADD COLUMN min_separation REAL;
    ALTER TABLE runs ADD COLUMN exclude_halfspace TEXT;  -- JSON [[nx, ny, nz, d], ...]
    ALTER TABLE runs ADD COLUMN exclude_box TEXT;        -- JSON [[x0, y0, z0, x1, y1, z1], ...]
    ALTER TABLE runs ADD COLUMN approach TEXT;           -- JSON [] or [[dx, dy, dz, deg]]
    UPDATE runs SET fingers = 4, max_span = 0, min_separation = 0,
        exclude_halfspace = '[]', exclude_box = '[]', approach = '[]';
    ALTER TABLE runs ADD COLUMN frame_id TEXT;
    ALTER TABLE runs ADD COLUMN unit TEXT;               -- m | mm
    ALTER TABLE grasps ADD COLUMN pose TEXT;             -- JSON {"position", "orientation"}
    CREATE TABLE batches (
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        created_at TEXT NOT NULL,
        input TEXT NOT NULL,                             -- absolute path: directory or manifest
        options TEXT NOT NULL,                           -- JSON: the command line's request fields
        offline INTEGER NOT NULL
    );
    ALTER TABLE runs ADD COLUMN batch_id INTEGER REFERENCES batches(id);
    ALTER TABLE runs ADD COLUMN batch_item TEXT;
    CREATE UNIQUE INDEX runs_batch_item ON runs(batch_id, batch_item) WHERE batch_id IS NOT NULL;
    """,
    # 5: objects uploaded to `graspga serve`. The file itself is in the data directory beside the
    # database (graspga.server.objects); the row says where, relative to it, and what the
    # project's readers found in it. One row per content (sha256).
    """
    CREATE TABLE objects (
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        created_at TEXT NOT NULL,
        name TEXT NOT NULL,               -- the object's name: the stored file's stem
        file_name TEXT NOT NULL,          -- the name it was uploaded under
        path TEXT NOT NULL,               -- relative to the data directory
        sha256 TEXT NOT NULL UNIQUE,
        bytes INTEGER NOT NULL,
        kind TEXT NOT NULL,               -- mesh | points
        vertices INTEGER,                 -- a mesh's; NULL for points
        faces INTEGER,
        points INTEGER,                   -- a point file's; NULL for a mesh (sampled per run)
        normals_origin TEXT NOT NULL
    );
    """,
    # 6: quality measures beyond epsilon (issue #18). The request fields get their columns here
    # so that runs recorded before say what they were: no volume, no robust samples, sorted by
    # epsilon. A grasp's measures are NULL where its run did not ask for them.
    """
    ALTER TABLE runs ADD COLUMN volume_quality TEXT;
    ALTER TABLE runs ADD COLUMN robust_samples INTEGER;
    ALTER TABLE runs ADD COLUMN robust_radius REAL;
    ALTER TABLE runs ADD COLUMN sort_by TEXT;
    UPDATE runs SET volume_quality = 'off', robust_samples = 0, robust_radius = 0,
        sort_by = 'epsilon';
    ALTER TABLE grasps ADD COLUMN volume REAL;
    ALTER TABLE grasps ADD COLUMN robust_mean REAL;
    ALTER TABLE grasps ADD COLUMN robust_p10 REAL;
    """,
    # 7: robot hands (issue #29, docs/hands.md). The request fields get their columns here so
    # that runs recorded before say they had none; a grasp's hand is JSON as the run record has
    # it, NULL without one; the run's hand_fits likewise, and the factor its object was scaled by.
    """
    ALTER TABLE runs ADD COLUMN hand TEXT;
    ALTER TABLE runs ADD COLUMN hand_candidates INTEGER;
    UPDATE runs SET hand = 'none', hand_candidates = 300;
    ALTER TABLE runs ADD COLUMN hand_fits TEXT;          -- JSON {"hand", "tried", "fitted"}
    ALTER TABLE runs ADD COLUMN object_scale REAL;
    ALTER TABLE grasps ADD COLUMN hand TEXT;             -- JSON, as grasps[].hand
    """,
]

#: The measures a grasp row holds beside epsilon (NULL where the run did not ask for them).
GRASP_MEASURES = ("volume", "robust_mean", "robust_p10")


def grasp_row(run_id: int, rank: int, grasp: Mapping[str, Any]) -> tuple:
    """The grasps table's row of a record's grasp, in the order of GRASP_COLUMNS."""
    optional_json = [json.dumps(grasp[key]) if grasp.get(key) is not None else None for key in ("pose", "hand")]
    return (
        run_id,
        rank,
        json.dumps(grasp["indices"]),
        json.dumps(grasp["contacts"]),
        json.dumps(grasp["normals"]),
        grasp["epsilon"],
        *optional_json,
        *(grasp.get(measure) for measure in GRASP_MEASURES),
    )


GRASP_COLUMNS = ("run_id", "rank", "indices", "contacts", "normals", "epsilon", "pose", "hand", *GRASP_MEASURES)


def grasp_from_row(row: sqlite3.Row) -> dict[str, Any]:
    """A record's grasp from its row: pose, hand and measures only where the row has them."""
    grasp = {key: json.loads(row[key]) for key in ("indices", "contacts", "normals")}
    grasp["epsilon"] = row["epsilon"]
    grasp.update({key: json.loads(row[key]) for key in ("pose", "hand") if row[key] is not None})
    grasp.update({m: row[m] for m in GRASP_MEASURES if row[m] is not None})
    return grasp


#: SQL column types of the request fields' types; a tuples field is stored as JSON text.
_COLUMN_TYPES = {"integer": "INTEGER", "real": "REAL", "choice": "TEXT", "text": "TEXT", "tuples": "TEXT"}


def tuples_names() -> list[str]:
    """The request fields of type tuples: stored as JSON text."""
    return [entry["name"] for entry in fields.wire_fields() if entry["type"] == "tuples"]


def column_value(name: str, value: Any) -> Any:
    """A request field's value as its column holds it (tuples: JSON lists of floats)."""
    if value is None or name not in tuples_names():
        return value
    return json.dumps([[float(x) for x in item] for item in value])


def _statements(script: str) -> list[str]:
    """The SQL statements of a script (executescript would commit the open transaction)."""
    statements, pending = [], ""
    for line in script.splitlines(keepends=True):
        pending += line
        if sqlite3.complete_statement(pending):
            statements.append(pending.strip())
            pending = ""
    if pending.strip():
        raise ValueError(f"incomplete SQL statement in a migration: {pending.strip()[:60]}")
    return statements


def migrate(db: sqlite3.Connection, path: Path) -> None:
    """Brings the database ``db`` (the file ``path``) to the newest schema, in one transaction:
    the migrations it has not had, then a column for every request field it misses.
    :raises RecorderError: if the file's schema is newer than this graspga's."""
    db.execute("BEGIN IMMEDIATE")
    try:
        db.execute("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)")
        row = db.execute("SELECT version FROM schema_version").fetchone()
        version = row[0] if row else 0
        if version > len(MIGRATIONS):
            raise RecorderError(
                f"'{path}' has schema version {version}, newer than this "
                f"graspga ({len(MIGRATIONS)}); upgrade graspga"
            )
        for script in MIGRATIONS[version:]:
            for statement in _statements(script):
                db.execute(statement)
        add_field_columns(db)
        if row is None:
            db.execute("INSERT INTO schema_version VALUES (?)", (len(MIGRATIONS),))
        else:
            db.execute("UPDATE schema_version SET version = ?", (len(MIGRATIONS),))
        db.execute("COMMIT")
    except BaseException:
        db.execute("ROLLBACK")
        raise


def add_field_columns(db: sqlite3.Connection) -> None:
    """A column for every request field a goal carries (fields.wire_fields()), named after it:
    a field added to the table is recorded without a migration of its own."""
    columns = {row["name"] for row in db.execute("PRAGMA table_info(runs)")}
    for entry in fields.wire_fields():
        if entry["name"] not in columns:
            db.execute(f'ALTER TABLE runs ADD COLUMN "{entry["name"]}" {_COLUMN_TYPES[entry["type"]]}')
