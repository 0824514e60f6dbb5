#!/usr/bin/env python3
"""Checks that the tree keeps the architecture of docs/architecture.md:

1. C++: no library includes a header of a library it may not depend on (the layers below), and
   the method's libraries include no transport, file-format or third-party header but their own
   (Eigen everywhere; Qhull in the quality library's Qhull adapter only).
2. Python: no import cycle inside the graspga package (module-level and deferred imports alike).
3. Size: no C++ or Python source file over 600 lines and no web/src module over 400 (tests and
   generated code aside).

Usage: check-architecture.py [--root DIR]. Exit 0 with a one-line summary, or 1 listing every
finding as "path:line: what is wrong". tests/architecture/ plants violations in a copy of the
tree and expects each to be named.
"""

from __future__ import annotations

import argparse
import ast
import re
import subprocess
import sys
from pathlib import Path

# Each library (by the folder its files live in, longest prefix first) and what it may include.
# "idl" is the code generated from idl/graspga.idl at build time.
LIBRARIES: dict[str, set[str]] = {
    "core/common": set(),
    "core/geometry": {"core/common"},
    "core/quality": {"core/common", "core/geometry"},
    "core/search": {"core/common", "core/geometry", "core/quality"},
    "core/request": {"core/common", "core/geometry", "core/quality", "core/search"},
    "hand/model": set(),  # hands as data: URDF, KDL chains, the description's YAML
    "hand/fitting": {"core/*", "hand/model"},
    "io": {"core/*", "hand/model", "hand/fitting"},
    "cli": {"core/*"},
    "apps": {"core/*", "hand/model", "hand/fitting", "io", "cli"},
    "protocol/fleet": set(),  # the fleet's pure state machines: no DDS, no engine
    "protocol": {"core/*", "idl", "protocol/fleet"},
    "viz": {"core/*", "hand/model", "hand/fitting", "protocol", "idl"},  # ROS 2 messages of a run
    "server": {"core/*", "hand/model", "hand/fitting", "io", "cli", "protocol", "protocol/fleet", "idl", "viz"},
    "client/cpp": {"core/*", "hand/model", "hand/fitting", "io", "cli", "protocol", "protocol/fleet", "idl"},
    "client/python/src": {
        "core/*",
        "hand/model",
        "hand/fitting",
        "io",
        "cli",
        "protocol",
        "protocol/fleet",
        "idl",
        "client/cpp",
        "viz",
    },
}
# Files of protocol/ that form the pure fleet library (graspga_fleet_rules).
FLEET_FILES = {"fleet_rules", "fleet_machine", "delivery_machine", "uuid"}
# Folders whose code may include anything (programs and tests of the whole).
UNCHECKED = ("bench/", "fuzz/", "tests/", "web/", "docker/", "idl/")
# Third-party headers by the first part of their path: who may include them.
THIRD_PARTY: dict[str, set[str]] = {
    "fastdds": {"protocol", "viz", "server", "client/cpp", "client/python/src"},
    "fastrtps": {"protocol", "server", "client/cpp", "client/python/src"},
    "assimp": {"io"},
    "CGAL": {"io"},
    "nlohmann": {"io", "apps", "server", "client/cpp", "client/python/src"},
    "libqhull_r": {"core/quality"},
    "pybind11": {"client/python/src"},
    "kdl": {"hand/model", "hand/fitting"},
    "urdf_model": {"hand/model"},
    "console_bridge": {"hand/model"},
    "urdf_parser": {"hand/model"},
    "yaml-cpp": {"hand/model"},
    "fcl": {"hand/fitting"},
}
# Generated at build time: fastddsgen's headers of each idl/*.idl, and protocol's wire fields.
GENERATED_SUFFIXES = ("", "PubSubTypes", "CdrAux")
GENERATED_OTHER = {"wire_fields.h"}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
SOURCE_LIMIT = 600
WEB_LIMIT = 400


def library_of(path: str) -> str | None:
    """The library a tracked file belongs to, or None for unchecked folders."""
    if path.startswith(UNCHECKED):
        return None
    if path.startswith("protocol/") and Path(path).stem in FLEET_FILES:
        return "protocol/fleet"
    for name in sorted(LIBRARIES, key=len, reverse=True):
        if path.startswith(name + "/"):
            return name
    return None


def allowed(source: str, target: str) -> bool:
    if source == target:
        return True
    rules = LIBRARIES[source]
    if target in rules:
        return True
    return target.startswith("core/") and "core/*" in rules


def resolve(root: Path, including: str, name: str) -> str | None:
    """The tracked path a quoted include names, "idl" for generated code, or None."""
    for candidate in (name, str(Path(including).parent / name), "client/cpp/" + name):
        if (root / candidate).is_file():
            return str(Path(candidate))
    stems = {idl.stem + suffix for idl in (root / "idl").glob("*.idl") for suffix in GENERATED_SUFFIXES}
    if Path(name).stem in stems or Path(name).name in GENERATED_OTHER:
        return "idl"
    return None


def check_includes(root: Path, files: list[str]) -> list[str]:
    findings = []
    for path in files:
        if not path.endswith((".h", ".cc", ".c", ".hpp", ".cpp")):
            continue
        source = library_of(path)
        if source is None:
            continue
        for number, line in enumerate((root / path).read_text(errors="replace").splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            bracket, name = match.groups()
            where = f"{path}:{number}"
            if bracket == "<":
                top = name.split("/")[0]
                owners = THIRD_PARTY.get(top)
                if owners is not None and source not in owners:
                    findings.append(f"{where}: includes <{name}>: {source} may not use {top}")
                if top == "libqhull_r" and path != "core/quality/qhull_quality.cc":
                    findings.append(f"{where}: includes <{name}>: only core/quality/qhull_quality.cc may")
                continue
            target_path = resolve(root, path, name)
            if target_path is None:
                findings.append(f'{where}: includes "{name}", which is no file of the tree')
                continue
            target = "idl" if target_path == "idl" else library_of(target_path)
            if target is None:
                findings.append(f'{where}: includes "{name}" from {target_path}, outside every library')
            elif not allowed(source, target):
                findings.append(f'{where}: includes "{name}": {source} may not depend on {target}')
    return findings


def python_imports(package: Path) -> dict[str, list[tuple[str, int]]]:
    """Each module of the package and the package modules it imports (with the line)."""
    modules = {}
    for file in sorted(package.rglob("*.py")):
        relative = file.relative_to(package.parent).with_suffix("")
        parts = list(relative.parts)
        is_package = parts[-1] == "__init__"
        if is_package:
            parts = parts[:-1]
        modules[".".join(parts)] = (file, is_package)
    graph: dict[str, list[tuple[str, int]]] = {}
    for name, (file, is_package) in modules.items():
        base = name.split(".") if is_package else name.split(".")[:-1]
        edges = []
        for node in ast.walk(ast.parse(file.read_text(), str(file))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    anchor = base[: len(base) - node.level + 1]
                    prefix = ".".join(anchor + ([node.module] if node.module else []))
                else:
                    prefix = node.module or ""
                targets = [prefix] + [f"{prefix}.{alias.name}" for alias in node.names]
            for target in targets:
                # The longest module the name lies in ("graspga.errors.Timeout" -> graspga.errors).
                while target and target not in modules:
                    target = target.rpartition(".")[0]
                # A package's own __init__ is not a dependency of its submodules on themselves.
                if target and target != name and not name.startswith(target + "."):
                    edges.append((target, node.lineno))
        graph[name] = edges
    return graph


def check_python_cycles(root: Path) -> list[str]:
    package = root / "client/python/graspga"
    if not package.is_dir():
        return []
    graph = python_imports(package)
    findings, state, stack, reported = [], {}, [], set()

    def visit(module: str) -> None:
        state[module] = 1
        stack.append(module)
        for target, line in graph.get(module, []):
            if state.get(target) == 1:
                cycle = stack[stack.index(target) :] + [target]
                key = frozenset(cycle)
                if key in reported:
                    continue
                reported.add(key)
                findings.append(
                    f"client/python/{module.replace('.', '/')}.py:{line}: import cycle " + " -> ".join(cycle)
                )
            elif target not in state:
                visit(target)
        stack.pop()
        state[module] = 2

    for module in graph:
        if module not in state:
            visit(module)
    return findings


def check_sizes(root: Path, files: list[str]) -> list[str]:
    findings = []
    for path in files:
        if path.startswith(("tests/", "docs/")) or "/tests/" in path or "/test/" in path:
            continue
        if path.startswith("web/src/") and path.endswith((".js", ".mjs")):
            limit = WEB_LIMIT
        elif path.endswith((".cc", ".h", ".c", ".py")):
            limit = SOURCE_LIMIT
        else:
            continue
        lines = len((root / path).read_text(errors="replace").splitlines())
        if lines > limit:
            findings.append(f"{path}:{lines}: {lines} lines, over the limit of {limit}: split it by concern")
    return findings


def tracked_files(root: Path) -> list[str]:
    try:
        listing = subprocess.run(
            ["git", "-C", str(root), "ls-files"], check=True, capture_output=True, text=True
        ).stdout.split()
        if listing:
            return [path for path in listing if (root / path).is_file()]
    except (OSError, subprocess.CalledProcessError):
        pass
    skip = ("build", "node_modules", ".venv", ".git", "dist")
    return [
        str(p.relative_to(root))
        for p in root.rglob("*")
        if p.is_file() and not any(part.startswith(skip) for part in p.relative_to(root).parts)
    ]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=Path(__file__).resolve().parent.parent)
    args = parser.parse_args()
    root = args.root.resolve()
    files = tracked_files(root)
    findings = check_includes(root, files) + check_python_cycles(root) + check_sizes(root, files)
    for finding in findings:
        print(finding, file=sys.stderr)
    if findings:
        print(f"check-architecture.py: {len(findings)} findings (above)", file=sys.stderr)
        return 1
    print(f"check-architecture.py: {len(files)} files keep the architecture (docs/architecture.md)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
