"""scripts/check-architecture.py against a copy of the tree with one violation planted at a
time: each must be named, with its file, line and the rule it breaks."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "check-architecture.py"
COPIED = ("core", "hand", "io", "cli", "apps", "protocol", "viz", "server", "client", "idl", "web/src", "scripts")


@pytest.fixture(scope="module")
def pristine(tmp_path_factory) -> Path:
    """The tracked files the check reads, copied once."""
    tracked = subprocess.run(
        ["git", "-C", str(ROOT), "ls-files", *COPIED], check=True, capture_output=True, text=True
    ).stdout.split()
    copy = tmp_path_factory.mktemp("pristine")
    for path in tracked:
        source = ROOT / path
        if source.is_file():
            (copy / path).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, copy / path)
    return copy


@pytest.fixture
def tree(pristine, tmp_path) -> Path:
    copy = tmp_path / "tree"
    shutil.copytree(pristine, copy)
    return copy


def findings(root: Path) -> list[str]:
    result = subprocess.run([sys.executable, str(SCRIPT), "--root", str(root)], capture_output=True, text=True)
    lines = [line for line in result.stderr.splitlines() if not line.startswith("check-architecture.py:")]
    assert (result.returncode != 0) == bool(lines), result.stderr
    return lines


def plant_include(root: Path, path: str, include: str) -> int:
    """Adds the include after the file's first line; returns its line number."""
    file = root / path
    lines = file.read_text().splitlines()
    lines.insert(1, include)
    file.write_text("\n".join(lines) + "\n")
    return 2


def test_the_copy_itself_has_no_include_finding(tree):
    assert [f for f in findings(tree) if "includes" in f] == []


@pytest.mark.parametrize(
    "path, include, message",
    [
        (
            "core/geometry/point_set.h",
            '#include "core/search/search.h"',
            'includes "core/search/search.h": core/geometry may not depend on core/search',
        ),
        (
            "core/quality/contact_model.cc",
            '#include "core/request/plan_parameters.h"',
            'includes "core/request/plan_parameters.h": core/quality may not depend on core/request',
        ),
        (
            "protocol/goal_conversion.cc",
            '#include "server/grasp_server.h"',
            'includes "server/grasp_server.h": protocol may not depend on server',
        ),
        (
            "protocol/fleet_machine.cc",
            '#include "graspga.h"',
            'includes "graspga.h": protocol/fleet may not depend on idl',
        ),
        (
            "io/mesh_file.cc",
            '#include "protocol/status.h"',
            'includes "protocol/status.h": io may not depend on protocol',
        ),
        (
            "core/search/planner.cc",
            "#include <assimp/Importer.hpp>",
            "includes <assimp/Importer.hpp>: core/search may not use assimp",
        ),
        (
            "core/geometry/shapes.cc",
            "#include <libqhull_r/libqhull_r.h>",
            "includes <libqhull_r/libqhull_r.h>: core/geometry may not use libqhull_r",
        ),
        (
            "core/common/threads.cc",
            '#include "no/such/header.h"',
            'includes "no/such/header.h", which is no file of the tree',
        ),
    ],
)
def test_a_planted_upward_include_is_named(tree, path, include, message):
    line = plant_include(tree, path, include)
    assert f"{path}:{line}: {message}" in findings(tree)


def test_a_planted_python_import_cycle_is_named(tree):
    package = tree / "client/python/graspga"
    (package / "planted_a.py").write_text('"""a"""\n\nfrom . import planted_b  # noqa: F401\n')
    (package / "planted_b.py").write_text('"""b"""\n\n\ndef later():\n    from .planted_a import x  # noqa\n')
    found = [f for f in findings(tree) if "import cycle" in f]
    assert any(
        "graspga.planted_a -> graspga.planted_b -> graspga.planted_a" in f
        or "graspga.planted_b -> graspga.planted_a -> graspga.planted_b" in f
        for f in found
    ), found


def test_a_planted_oversized_module_is_named(tree):
    (tree / "web/src/planted.js").write_text("// filler\n" * 401)
    (tree / "core/common/planted.cc").write_text("// filler\n" * 601)
    found = findings(tree)
    assert "web/src/planted.js:401: 401 lines, over the limit of 400: split it by concern" in found
    assert "core/common/planted.cc:601: 601 lines, over the limit of 600: split it by concern" in found
