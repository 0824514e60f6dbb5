"""A held-out check of the hands graspga-offline reports: forward kinematics from the URDF alone
(its XML read with ElementTree, transforms composed with numpy; no KDL, no graspga code) puts
every fingertip where the run record says, to 1e-6 m, and each fingertip sphere touches its
contact from outside. Also the accept rule as the record shows it."""

from __future__ import annotations

import json
import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("GRASPGA_BUILD_DIR", REPO / "build"))


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' formula."""
    k = axis / np.linalg.norm(axis)
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * cross + (1 - np.cos(angle)) * cross @ cross


def link_pose(urdf: ET.Element, link: str, joints: dict[str, float], palm: str) -> np.ndarray:
    """The link's 4 x 4 pose in the palm's frame, joint by joint up the tree."""
    parent_joint = {j.find("child").get("link"): j for j in urdf.findall("joint")}
    pose = np.eye(4)
    while link != palm:
        joint = parent_joint[link]
        origin = joint.find("origin")
        step = np.eye(4)
        step[:3, :3] = rpy_matrix(*[float(v) for v in origin.get("rpy", "0 0 0").split()])
        step[:3, 3] = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        if joint.get("type") == "revolute":
            turn = np.eye(4)
            axis = np.array([float(v) for v in joint.find("axis").get("xyz").split()])
            turn[:3, :3] = axis_rotation(axis, joints[joint.get("name")])
            step = step @ turn
        pose = step @ pose
        link = joint.find("parent").get("link")
    return pose


def quaternion_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@pytest.mark.parametrize("hand,fingers", [("allegro4", 4), ("barrett3", 3)])
def test_reported_fingertips_agree_with_kinematics_from_the_urdf_alone(tmp_path, hand, fingers):
    record_path = tmp_path / "run.json"
    subprocess.run(
        [str(BUILD / "bin" / "graspga-offline"), "--object", "duck", "--fit-size", "0.08", "--hand", hand,
         "--fingers", str(fingers), "--method", "climb", "--json", str(record_path), "--quiet"],
        check=True, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    record = json.loads(record_path.read_text())
    description = yaml.safe_load((REPO / "hand" / "data" / f"{hand}.yaml").read_text())
    urdf = ET.parse(REPO / "hand" / "data" / description["urdf"]).getroot()
    tips = {f["name"]: (f["tip"], f["radius"]) for f in description["fingers"]}
    limits = {
        j.get("name"): (float(j.find("limit").get("lower")), float(j.find("limit").get("upper")))
        for j in urdf.findall("joint")
        if j.get("type") == "revolute"
    }
    assert record["hand_fits"]["hand"] == hand and record["hand_fits"]["fitted"] == len(record["grasps"]) > 0
    worst = 0.0
    for grasp in record["grasps"]:
        configuration = grasp["hand"]
        assert sorted(configuration["joint_names"]) == sorted(limits)
        joints = dict(zip(configuration["joint_names"], configuration["joint_positions"]))
        for name, value in joints.items():
            assert limits[name][0] <= value <= limits[name][1], name
        rotation = quaternion_matrix(*configuration["palm"]["orientation"])
        position = np.array(configuration["palm"]["position"])
        for k, finger in enumerate(configuration["fingers"]):
            link, radius = tips[finger]
            tip = rotation @ link_pose(urdf, link, joints, description["palm"])[:3, 3] + position
            worst = max(worst, float(np.linalg.norm(tip - np.array(configuration["tip_centres"][k]))))
            # The sphere touches its contact from outside: its centre one radius along -normal.
            target = np.array(grasp["contacts"][k]) - radius * np.array(grasp["normals"][k])
            assert np.linalg.norm(tip - target) <= 1e-3
        assert max(configuration["tip_distances"]) <= 1e-3
        assert configuration["clearance"] >= -1e-3
    assert worst <= 1e-6, f"a fingertip is {worst} m from the URDF's kinematics"
