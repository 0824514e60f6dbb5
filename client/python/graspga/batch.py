"""``graspga batch``: plan every object of a directory or a manifest, N at a time, recording each
run and writing one graspga.run/1 record per line of a JSONL file; resumable after a kill.

The run database is the ledger: a run that belongs to a batch is recorded with its batch and
item in one transaction (:meth:`Recorder.record_run`), and only then is its JSONL line
appended. Whatever moment the batch is killed at, an item is either recorded (done, never
planned again) or not (planned again by ``--resume``); ``--resume`` drops a torn last line and
writes the lines of recorded runs the file misses. When the batch ends, the file is rewritten in
item order (atomically), so it does not depend on ``--jobs`` or on how often it was resumed.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import signal
import sys
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path
from typing import Any, Mapping

from . import fields
from .errors import EXIT_FAILURE, EXIT_NO_SERVER, EXIT_OK, EXIT_USAGE, BatchUsageError, fail

#: Suffixes of the files a directory batch takes: point files (PLY, text) and the mesh formats
#: assimp reads that are common for parts and scans. Other files are left out (and counted).
POINT_SUFFIXES = {".ply", ".xyz", ".txt", ".pts"}
MESH_SUFFIXES = {
    ".obj", ".stl", ".off", ".dae", ".fbx", ".3ds", ".gltf", ".glb", ".x", ".ase", ".lwo", ".ms3d",
    ".nff", ".ac", ".3mf", ".amf", ".x3d", ".blend", ".ifc", ".smd", ".md2", ".md3", ".md5mesh",
}  # fmt: skip
READABLE_SUFFIXES = POINT_SUFFIXES | MESH_SUFFIXES


@dataclass
class Item:
    """One object of a batch: its key in the ledger (the name as the manifest or directory
    gives it), its file, and the request fields it overrides."""

    key: str
    path: Path
    overrides: dict[str, Any] = field(default_factory=dict)
    error: str | None = None  #: a manifest cell that does not parse: the item fails


# -- what to plan -------------------------------------------------------------------------------
def directory_items(directory: Path) -> tuple[list[Item], int]:
    """Every file of ``directory`` a reader takes, by name; and how many others were left out."""
    files = sorted(p for p in directory.iterdir() if p.is_file() and not p.name.startswith("."))
    items = [Item(p.name, p) for p in files if p.suffix.lower() in READABLE_SUFFIXES]
    return items, len(files) - len(items)


def manifest_items(manifest: Path, taken: set[str]) -> list[Item]:
    """The rows of a manifest: a ``path`` column (relative to the manifest's directory) and
    optional columns named after request fields (names or aliases in ``taken``); an empty cell
    takes the command line's value. A path given twice gets ``#2``, ``#3``... in its key."""
    try:
        with open(manifest, newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise BatchUsageError(f"cannot read manifest '{manifest}': {error}") from None
    if not rows or "path" not in [cell.strip() for cell in rows[0]]:
        raise BatchUsageError(f"manifest '{manifest}': the first row must name the columns, one of them 'path'")
    header = [cell.strip() for cell in rows[0]]
    columns: dict[int, str] = {}
    for index, name in enumerate(header):
        if name == "path":
            continue
        try:
            entry = fields.field(name)
        except KeyError:
            raise BatchUsageError(
                f"manifest '{manifest}': column '{name}' is not a request field (graspga schema)"
            ) from None
        if entry["name"] not in taken:
            raise BatchUsageError(
                f"manifest '{manifest}': column '{name}' is not taken in this mode (--offline or not)"
            )
        columns[index] = entry["name"]
    path_column = header.index("path")
    items, seen = [], {}
    for number, row in enumerate(rows[1:], 2):
        if not any(cell.strip() for cell in row):
            continue
        cells = row + [""] * (len(header) - len(row))
        if len(row) > len(header):
            raise BatchUsageError(
                f"manifest '{manifest}' line {number}: {len(row)} cells, the header has {len(header)}"
            )
        relative = cells[path_column].strip()
        if not relative:
            raise BatchUsageError(f"manifest '{manifest}' line {number}: empty path")
        seen[relative] = seen.get(relative, 0) + 1
        item = Item(relative if seen[relative] == 1 else f"{relative}#{seen[relative]}", manifest.parent / relative)
        for index, name in columns.items():
            text = cells[index].strip()
            if not text:
                continue
            try:
                item.overrides[name] = fields.parse_text(name, text)  # tuples: ';' between
            except ValueError as error:
                item.error = f"manifest line {number}: {error}"
        items.append(item)
    return items


# -- planning (in worker processes) -------------------------------------------------------------
_client = None


def _init_worker() -> None:
    """Workers die with the batch (a SIGKILL of it leaves no planner behind) and leave Ctrl-C to it."""
    try:
        import ctypes

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def plan_item(path: str, options: Mapping[str, Any], service: Mapping[str, Any] | None) -> dict[str, Any]:
    """Loads and plans one object: in this process (``service`` None) as graspga-offline does,
    or on a server (``service``: domain, action_name, profile, security, server_timeout).
    Returns the record (JSON text), points and status, or ``error`` with the reader's message."""
    import graspga

    options = dict(options)
    points, scale, fit_size = options.pop("points"), options.pop("scale", 1.0), options.pop("fit_size", 0.0)
    try:
        loaded = graspga.load_object(path, points, options["seed"], scale, fit_size)
    except (ValueError, RuntimeError) as error:
        return {"error": str(error)}
    result = {"positions": loaded.positions, "normals": loaded.normals, "estimated_normals": None, "goal_id": None}
    if service is None:
        try:
            run = graspga.plan_offline(
                loaded.positions, loaded.normals, name=loaded.name, source=loaded.source, **options
            )
        except (ValueError, TypeError, RuntimeError) as error:
            return {"error": str(error)}
        return {**result, "record": _sized(run.record, loaded.scale), "status": run.status, "message": run.message}
    global _client
    if _client is None:
        _client = graspga.Client(service["domain"], service["action_name"], service["profile"], service["security"])
    try:
        run = _client.plan(
            loaded.positions,
            loaded.normals,
            name=loaded.name,
            source=loaded.source,
            server_timeout=service["server_timeout"],
            **options,
        )
    except graspga.ServerNotFound as error:
        return {"error": str(error), "no_server": True}
    except (graspga.GraspgaError, graspga.ServerLost, ValueError) as error:
        return {"error": str(error)}
    return {
        **result,
        "record": _sized(run.record, loaded.scale),
        "status": run.status,
        "message": run.message,
        "goal_id": run.goal_id,
        "estimated_normals": run.estimated_normals,
    }


def _sized(record: dict[str, Any], scale: float) -> dict[str, Any]:
    """The record with the factor its object was scaled by here (``object.scale``), if not 1."""
    if scale != 1.0:
        record.setdefault("object", {})["scale"] = scale
    return record


# -- the JSONL file -----------------------------------------------------------------------------
def jsonl_line(recorder: Any, batch_id: int, key: str, run_id: int) -> str:
    """An item's line: the recorded run's graspga.run/1 record and ``batch`` {id, item, run_id}."""
    record = recorder.run_record(run_id)
    record["batch"] = {"id": batch_id, "item": key, "run_id": run_id}
    return json.dumps(record) + "\n"


def read_jsonl(path: Path, batch_id: int, ledger: Mapping[str, int]) -> dict[str, str]:
    """The lines of ``path`` that are this batch's recorded runs, by item: a torn last line (a
    kill while writing it), another batch's line or a line given twice is dropped."""
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except FileNotFoundError:
        return {}
    lines: dict[str, str] = {}
    for line in text.splitlines(keepends=True):
        if not line.endswith("\n"):
            break
        try:
            batch = json.loads(line).get("batch") or {}
        except (json.JSONDecodeError, AttributeError):
            continue
        key = batch.get("item")
        if batch.get("id") == batch_id and ledger.get(key) == batch.get("run_id") and key not in lines:
            lines[key] = line
    return lines


def write_atomically(path: Path, lines: list[str]) -> None:
    temporary = path.with_name(path.name + ".tmp")
    with open(temporary, "w", encoding="utf-8") as handle:
        handle.writelines(lines)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(temporary, path)


# -- the command --------------------------------------------------------------------------------
def planning_fields(offline: bool) -> list[dict[str, Any]]:
    return [entry for entry in fields.schema() if entry["offline" if offline else "service"]]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", help="a directory of mesh / point files, or a manifest .csv (a 'path' column)")
    parser.add_argument("--jobs", "-j", type=int, default=1, help="objects planned at once, in processes (default 1)")
    parser.add_argument("--resume", action="store_true", help="skip the objects this batch already recorded")
    parser.add_argument("--offline", action="store_true", help="plan in-process, as graspga-offline, not on a server")
    parser.add_argument("--out", help="JSONL file, one graspga.run/1 record per line (default: ./<input name>.jsonl)")
    parser.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    parser.add_argument("--server-timeout", type=float, default=10.0, help="seconds to wait for a server")
    fields.add_arguments(parser, [entry for entry in fields.schema() if entry["offline"] or entry["service"]])


def run_batch(args: argparse.Namespace) -> int:
    """``graspga batch``. Exit status: 0 every object planned (succeeded), 1 some failed (each
    reported), 2 bad command line, directory or manifest, 3 no server."""
    from tqdm import tqdm

    from .recorder import Recorder

    try:
        items, left_out, options, batch_input = _prepare(args)
    except BatchUsageError as error:
        return fail(str(error), EXIT_USAGE)
    out = Path(args.out or f"{Path(batch_input).stem or 'batch'}.jsonl")
    service = (
        None
        if args.offline
        else {
            "domain": args.domain,
            "action_name": args.action_name,
            "profile": args.profile,
            "security": args.security,
            "server_timeout": args.server_timeout,
        }
    )
    log = lambda text: print(f"graspga batch: {text}", file=sys.stderr)

    with Recorder(args.db) as recorder:
        batch = recorder.latest_batch(batch_input) if args.resume else None
        options = json.loads(json.dumps(options))  # as stored: tuples fields as lists
        if batch is not None and (batch["options"] != options or batch["offline"] != args.offline):
            differences = [
                f"{name} {batch['options'].get(name)} (now {options.get(name)})"
                for name in sorted(set(batch["options"]) | set(options))
                if batch["options"].get(name) != options.get(name)
            ]
            if batch["offline"] != args.offline:
                differences.append(f"{'with' if batch['offline'] else 'without'} --offline")
            return fail(
                f"batch {batch['id']} of '{batch_input}' was planned with other flags: {', '.join(differences)}; "
                f"resume it with the same ones (or start a new batch without --resume)",
                EXIT_USAGE,
            )
        if batch is None:
            if args.resume:
                log(f"no earlier batch of '{batch_input}' in {args.db}: starting one")
            batch_id = recorder.start_batch(batch_input, options, args.offline)
            ledger: dict[str, int] = {}
            lines: dict[str, str] = {}
        else:
            batch_id = batch["id"]
            ledger = recorder.batch_runs(batch_id)
            lines = read_jsonl(out, batch_id, ledger)
        for key, run_id in ledger.items():
            lines.setdefault(key, jsonl_line(recorder, batch_id, key, run_id))
        write_atomically(out, list(lines.values()))

        pending = [item for item in items if item.key not in ledger]
        failed: dict[str, str] = {}
        not_succeeded: dict[str, str] = {}
        for item in pending:
            if item.error:
                failed[item.key] = item.error
        pending = [item for item in pending if not item.error]
        for key, message in failed.items():
            log(f"{key}: {message}; skipped")
        jobs = max(1, args.jobs)
        if args.offline and "threads" not in options:
            options = {**options, "threads": max(1, (os.cpu_count() or 1) // jobs)}
        no_server = None
        recorded_now = 0
        bar = tqdm(total=len(pending), unit="obj", file=sys.stderr, disable=args.quiet, dynamic_ncols=True)
        with open(out, "a", encoding="utf-8") as jsonl, ProcessPoolExecutor(
            max_workers=jobs, mp_context=get_context("fork"), initializer=_init_worker
        ) as pool:
            running = {
                pool.submit(plan_item, str(item.path), {**options, **item.overrides}, service): item for item in pending
            }
            while running:
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in done:
                    item = running.pop(future)
                    result = future.result()
                    bar.update(1)
                    if "error" in result:
                        if result.get("no_server"):
                            no_server = result["error"]
                        else:
                            failed[item.key] = result["error"]
                            bar.write(f"graspga batch: {item.key}: {result['error']}; skipped", file=sys.stderr)
                        continue
                    run_id = recorder.record_run(
                        result["record"],
                        result["positions"],
                        result["normals"],
                        origin="batch",
                        status=result["status"],
                        message=result["message"],
                        goal_id=result["goal_id"],
                        estimated_normals=result["estimated_normals"],
                        batch=(batch_id, item.key),
                    )
                    ledger[item.key] = run_id
                    recorded_now += 1
                    line = jsonl_line(recorder, batch_id, item.key, run_id)
                    jsonl.write(line)
                    jsonl.flush()
                    lines[item.key] = line
                    if result["status"] != "succeeded":
                        not_succeeded[item.key] = f"{result['status']}: {result['message']}"
                    bar.set_postfix_str(f"failed {len(failed)}", refresh=False)
                if no_server is not None:
                    for future in running:
                        future.cancel()
                    running = {}
        bar.close()
        order = {item.key: index for index, item in enumerate(items)}
        write_atomically(out, sorted(lines.values(), key=lambda line: order.get(json.loads(line)["batch"]["item"], 0)))

    log(
        f"batch {batch_id} of '{batch_input}': {len(items)} objects, {len(ledger)} recorded "
        f"({recorded_now} now, {len(ledger) - recorded_now} before), {len(failed)} failed"
        + (f", {len(not_succeeded)} not succeeded" if not_succeeded else "")
        + (f", {left_out} files no reader takes left out" if left_out else "")
        + f"; {out}"
    )
    for key, message in {**failed, **not_succeeded}.items():
        log(f"  {key}: {message}")
    if no_server is not None:
        return fail(no_server, EXIT_NO_SERVER)
    return EXIT_FAILURE if failed or not_succeeded else EXIT_OK


def _prepare(args: argparse.Namespace) -> tuple[list[Item], int, dict[str, Any], str]:
    """The items, the files left out, the command line's request fields (defaults filled) and
    the batch's input (an absolute path). :raises BatchUsageError:"""
    source = Path(args.input)
    taken = planning_fields(args.offline)
    names = {entry["name"] for entry in taken}
    given = fields.options_from_args(args, [entry for entry in fields.schema() if entry["offline"] or entry["service"]])
    for name in given:
        if name not in names:
            where = "without --offline" if args.offline else "with --offline"
            raise BatchUsageError(f"{fields.field(name)['flag']} is taken only {where}")
    if args.jobs < 1:
        raise BatchUsageError(f"--jobs: {args.jobs} is not a positive number")
    # threads is left to the number of jobs unless given: the results do not depend on it.
    options = {name: value for name, value in fields.with_defaults(given, taken).items() if name != "threads"}
    if "threads" in given:
        options["threads"] = given["threads"]
    if source.is_dir():
        items, left_out = directory_items(source)
    elif source.is_file():
        items, left_out = manifest_items(source, names), 0
    else:
        raise BatchUsageError(f"'{args.input}' is neither a directory nor a manifest file")
    if not items:
        raise BatchUsageError(f"'{args.input}' has no file a reader takes ({', '.join(sorted(READABLE_SUFFIXES))})")
    return items, left_out, options, str(source.resolve())
