"""Hands in Python's plan_offline: the same seed gives the same hand configurations as
graspga-offline, bit for bit, and a wrong hand is named before any search."""

from __future__ import annotations

import numpy as np
import pytest
from offline_runs import offline_run

import graspga


def test_plan_offline_fits_the_same_hands_as_graspga_offline():
    record, positions, normals = offline_run(
        "duck", fit_size=0.08, hand="allegro4", method="climb", points=1200, population=100, generations=30, top_k=5
    )
    assert record["object"]["scale"] > 0 and record["hand_fits"]["fitted"] == len(record["grasps"]) > 0
    run = graspga.plan_offline(
        np.array(positions), np.array(normals), hand="allegro4", method="climb", population=100, generations=30, top_k=5
    )
    assert run.record["hand_fits"] == record["hand_fits"]
    for ours, theirs in zip(run.record["grasps"], record["grasps"], strict=True):
        assert ours["indices"] == theirs["indices"]
        assert ours["hand"] == theirs["hand"]
        assert len(ours["hand"]["joint_names"]) == 16


def test_a_hand_with_other_fingers_than_the_request_is_named():
    torus = graspga.load_object("torus", 200)
    with pytest.raises(ValueError, match=r"hand: barrett3 has 3 fingers, the request 4 \(set fingers to 3\)"):
        graspga.plan_offline(torus.positions, torus.normals, hand="barrett3", generations=1)


def test_an_unknown_hand_is_named():
    torus = graspga.load_object("torus", 200)
    with pytest.raises(ValueError, match=r"no bundled hand 'shadow' \(allegro4 or barrett3\)"):
        graspga.plan_offline(torus.positions, torus.normals, hand="shadow", generations=1)
    with pytest.raises(ValueError, match=r"hand description '/nonexistent/h.yaml' does not exist"):
        graspga.plan_offline(torus.positions, torus.normals, hand="/nonexistent/h.yaml", generations=1)
