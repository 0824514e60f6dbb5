"""A recorded run in other formats: its graspga.run/1 JSON, a CSV table of grasps, an ASCII PLY
of every contact coloured by rank, a YAML list in moveit_msgs/Grasp's shape, and an MCAP file of
its viz topics for Foxglove (docs/run-schema.md, "Exports"). Every text function takes the run's
graspga.run/1 record and returns text; floats are written with repr(), so they read back
exactly. MCAP also takes the run's points and is bytes."""

from __future__ import annotations

import csv
import io
import json
from typing import Any, Mapping, Sequence

import numpy as np

from .errors import ExportError
from .recorder import GRASP_MEASURES

FORMATS = ("json", "csv", "ply", "yaml", "mcap")

#: The frame a record names when it has no ``frame.frame_id`` (records before it existed).
DEFAULT_FRAME_ID = "object"

#: The rank colour ramp of PLY exports: the best grasp's colour, then the worst's (RGB); ranks in
#: between are interpolated linearly and rounded.
BEST_COLOUR = (0, 255, 0)
WORST_COLOUR = (255, 0, 0)

#: Length units of ``frame.unit`` and their factor to metres (ROS, REP 103).
METRES_PER_UNIT = {"m": 1.0, "mm": 0.001}


def export(
    record: Mapping[str, Any], fmt: str, points: tuple[np.ndarray, np.ndarray | None] | None = None
) -> str | bytes:
    """The record as ``fmt`` (one of :data:`FORMATS`); ``mcap`` also needs the run's ``points``
    (positions, normals or None) and gives bytes. :raises ExportError:"""
    writers = {"json": to_json, "csv": to_csv, "ply": to_ply, "yaml": to_yaml}
    if fmt == "mcap":
        if points is None:
            raise ExportError("mcap export needs the run's points")
        from .mcap import to_mcap

        try:
            return to_mcap(record, *points)
        except ValueError as error:
            raise ExportError(f"mcap: {error}") from None
    if fmt not in writers:
        raise ExportError(f"unknown export format '{fmt}' (expected {', '.join(FORMATS)})")
    return writers[fmt](record)


def fingers(record: Mapping[str, Any]) -> int:
    """The run's number of fingers D: its grasps' index count, else ``hand.fingers``, else 4."""
    grasps = record.get("grasps") or []
    if grasps:
        return len(grasps[0]["indices"])
    return int((record.get("hand") or {}).get("fingers", 4))


def frame_id(record: Mapping[str, Any]) -> str:
    """``frame.frame_id``; :data:`DEFAULT_FRAME_ID` when the record does not say."""
    return (record.get("frame") or {}).get("frame_id") or DEFAULT_FRAME_ID


def unit(record: Mapping[str, Any]) -> str | None:
    """``frame.unit`` ("m" or "mm"), None when the record does not say."""
    return (record.get("frame") or {}).get("unit")


def grasp_pose(grasp: Mapping[str, Any]) -> dict[str, list[float]] | None:
    """The grasp's ``pose`` ({"position", "orientation" xyzw}): the record's, else computed by
    ``graspga._native.grasp_pose`` (runs recorded before poses existed), else None when this
    build's native module has no ``grasp_pose``."""
    if grasp.get("pose") is not None:
        return {"position": list(grasp["pose"]["position"]), "orientation": list(grasp["pose"]["orientation"])}
    from . import _native

    compute = getattr(_native, "grasp_pose", None)
    if compute is None:
        return None
    position, orientation = compute(
        np.asarray(grasp["contacts"], dtype=float), np.asarray(grasp["normals"], dtype=float)
    )
    return {"position": [float(v) for v in position], "orientation": [float(v) for v in orientation]}


def rank_colour(rank: int, count: int) -> tuple[int, int, int]:
    """The colour of rank ``rank`` (1 = best) among ``count`` grasps; a single grasp is best."""
    t = 0.0 if count <= 1 else (rank - 1) / (count - 1)
    return tuple(round(b + t * (w - b)) for b, w in zip(BEST_COLOUR, WORST_COLOUR))


# -- the formats --------------------------------------------------------------------------------
def to_json(record: Mapping[str, Any]) -> str:
    return json.dumps(record, indent=2) + "\n"


#: The quality measures a run may have asked for, in the order of their CSV columns.
MEASURES = GRASP_MEASURES


def measures(record: Mapping[str, Any]) -> list[str]:
    """The measures the run's grasps carry (those its request asked for)."""
    grasps = record.get("grasps", [])
    return [m for m in MEASURES if grasps and all(m in g for g in grasps)]


def hand_joints(record: Mapping[str, Any]) -> list[str]:
    """The joint names of the run's hand (docs/hands.md), or [] when its grasps carry none."""
    grasps = record.get("grasps", [])
    return list(grasps[0]["hand"]["joint_names"]) if grasps and all("hand" in g for g in grasps) else []


def csv_header(count: int, extra: Sequence[str] = (), joints: Sequence[str] = ()) -> list[str]:
    """The CSV columns of a run of ``count`` fingers, the measures ``extra``, then with a hand of
    ``joints`` its palm pose, joint angles, each contact's finger and tip distance, and clearance."""
    columns = ["rank", "epsilon"]
    for f in range(count):
        columns += [f"index_{f}"]
        columns += [f"contact_{f}_{axis}" for axis in "xyz"]
        columns += [f"normal_{f}_{axis}" for axis in "xyz"]
    columns += [f"position_{axis}" for axis in "xyz"] + [f"orientation_{axis}" for axis in "xyzw"]
    columns += ["frame_id", "unit", *extra]
    if joints:
        columns += ["hand"] + [f"palm_position_{a}" for a in "xyz"] + [f"palm_orientation_{a}" for a in "xyzw"]
        columns += [f"joint_{name}" for name in joints] + [f"pre_grasp_{name}" for name in joints]
        columns += [f"finger_{f}" for f in range(count)] + [f"tip_distance_{f}" for f in range(count)]
        columns += ["clearance"]
    return columns


def _hand_cells(hand: Mapping[str, Any]) -> list[Any]:
    """A grasp's hand as the CSV columns csv_header() names for it."""
    palm = hand["palm"]
    numbers = [*palm["position"], *palm["orientation"], *hand["joint_positions"], *hand["pre_grasp_positions"]]
    clearance = "" if hand.get("clearance") is None else repr(float(hand["clearance"]))
    return [hand["hand"], *(repr(float(v)) for v in numbers), *hand["fingers"]] + [
        *(repr(float(v)) for v in hand["tip_distances"]),
        clearance,
    ]


def to_csv(record: Mapping[str, Any]) -> str:
    """One row per grasp, in the run's order: rank, epsilon, each finger's index, contact and
    normal, the grasp's pose (empty when unknown), the object's frame and unit, then the
    measures the run asked for (volume, robust_mean, robust_p10), then the hand if it had one."""
    count = fingers(record)
    extra = measures(record)
    joints = hand_joints(record)
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(csv_header(count, extra, joints))
    for rank, grasp in enumerate(record.get("grasps", []), 1):
        row: list[Any] = [rank, repr(float(grasp["epsilon"]))]
        for index, contact, normal in zip(grasp["indices"], grasp["contacts"], grasp["normals"]):
            row += [int(index), *(repr(float(v)) for v in contact), *(repr(float(v)) for v in normal)]
        pose = grasp_pose(grasp)
        row += [""] * 7 if pose is None else [repr(float(v)) for v in (*pose["position"], *pose["orientation"])]
        row += [frame_id(record), unit(record) or ""] + [repr(float(grasp[m])) for m in extra]
        writer.writerow(row + (_hand_cells(grasp["hand"]) if joints else []))
    return out.getvalue()


def to_ply(record: Mapping[str, Any]) -> str:
    """ASCII PLY: one vertex per contact of every grasp (x y z nx ny nz double, red green blue
    uchar by rank, int rank from 1, uchar finger from 0; with a hand also the fingertip sphere's
    centre tip_x tip_y tip_z double), no faces."""
    grasps = record.get("grasps", [])
    with_hand = bool(hand_joints(record))
    vertices = []
    for rank, grasp in enumerate(grasps, 1):
        colour = " ".join(map(str, rank_colour(rank, len(grasps))))
        for finger, (contact, normal) in enumerate(zip(grasp["contacts"], grasp["normals"])):
            values = " ".join(repr(float(v)) for v in (*contact, *normal))
            tip = " " + " ".join(repr(float(v)) for v in grasp["hand"]["tip_centres"][finger]) if with_hand else ""
            vertices.append(f"{values} {colour} {rank} {finger}{tip}")
    header = [
        "ply",
        "format ascii 1.0",
        f"comment graspga run {record.get('id', '')}: {len(grasps)} grasps of {record['object']['name']}, "
        f"frame {frame_id(record)}, unit {unit(record) or 'unknown'}",
        f"comment colour by rank: {BEST_COLOUR} best to {WORST_COLOUR} worst",
        f"element vertex {len(vertices)}",
        *(f"property double {name}" for name in ("x", "y", "z", "nx", "ny", "nz")),
        *(f"property uchar {name}" for name in ("red", "green", "blue")),
        "property int rank",
        "property uchar finger",
        *(f"property double {name}" for name in (("tip_x", "tip_y", "tip_z") if with_hand else ())),
        "end_header",
    ]
    return "\n".join(header + vertices) + "\n"


def joint_trajectory(names: Sequence[str], positions: Sequence[float]) -> dict[str, Any]:
    """A trajectory_msgs/JointTrajectory of one point: the hand's posture (moveit_msgs/Grasp)."""
    point = {"positions": [float(v) for v in positions], "time_from_start": {"sec": 1, "nanosec": 0}}
    return {"joint_names": list(names), "points": [point]}


def moveit_grasps(record: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The grasps as moveit_msgs/Grasp dicts: id, grasp_pose (header.frame_id and pose, the
    position in metres) and grasp_quality (epsilon). With a hand (docs/hands.md) the grasp_pose
    is the palm's, and grasp_posture and pre_grasp_posture hold its joints.
    :raises ExportError: for a grasp without a pose that this build cannot compute, or a unit
    other than m and mm."""
    length_unit = unit(record)
    if length_unit is not None and length_unit not in METRES_PER_UNIT:
        raise ExportError(f"object unit '{length_unit}' is neither m nor mm: cannot give positions in metres")
    scale = METRES_PER_UNIT.get(length_unit or "m")
    grasps = []
    for rank, grasp in enumerate(record.get("grasps", []), 1):
        hand = grasp.get("hand")
        pose = hand["palm"] if hand else grasp_pose(grasp)
        if pose is None:
            raise ExportError(
                f"grasp {rank} of run {record.get('id', '?')} has no pose, and this graspga's native module "
                f"cannot compute one (no graspga._native.grasp_pose): export csv, json or ply, or rebuild"
            )
        x, y, z = (float(v) * scale if scale != 1.0 else float(v) for v in pose["position"])
        qx, qy, qz, qw = (float(v) for v in pose["orientation"])
        postures = {}
        if hand:
            postures = {
                "pre_grasp_posture": joint_trajectory(hand["joint_names"], hand["pre_grasp_positions"]),
                "grasp_posture": joint_trajectory(hand["joint_names"], hand["joint_positions"]),
            }
        grasps.append(
            {
                "id": f"grasp_{rank}",
                "grasp_pose": {
                    "header": {"frame_id": frame_id(record)},
                    "pose": {
                        "position": {"x": x, "y": y, "z": z},
                        "orientation": {"x": qx, "y": qy, "z": qz, "w": qw},
                    },
                },
                "grasp_quality": float(grasp["epsilon"]),
                **postures,
            }
        )
    return grasps


def to_yaml(record: Mapping[str, Any]) -> str:
    grasps = moveit_grasps(record)
    try:
        import yaml
    except ImportError:
        raise ExportError("YAML export needs PyYAML (Debian: python3-yaml)") from None
    return yaml.safe_dump(grasps, sort_keys=False, default_flow_style=False)
