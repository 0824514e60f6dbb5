#!/usr/bin/env bash
# The Python wheel, built offline from the staged package (BUILD_DIR/python) and installed into
# a fresh venv on top of Debian's python3-* packages; `python -m graspga plan duck` then plans
# on this build's graspga-server (DDS domain 192), run from outside the source tree.
#
#   tests/install/wheel_test.sh BUILD_DIR
set -euo pipefail
build_dir=$(realpath "$1")
domain=192
work=$(mktemp -d)
server=""
cleanup() {
  local status=$?
  set +e
  if [[ -n $server ]]; then kill -TERM "$server" 2> /dev/null; wait "$server" 2> /dev/null; fi
  rm -rf "$work"
  exit $status
}
trap cleanup EXIT
fail() { echo "wheel_test: $*" >&2; exit 1; }
python=/usr/bin/python3
tag=$($python -c 'import sys; print(f"cp{sys.version_info[0]}{sys.version_info[1]}")')

# A copy of the staged package alone: setuptools' build/ of an earlier install must not leak in.
mkdir "$work/stage"
cp -r "$build_dir/python/setup.py" "$build_dir/python/graspga" "$work/stage/"
find "$work/stage" -name __pycache__ -prune -exec rm -rf {} +
$python -m pip wheel --quiet --no-deps --no-build-isolation --no-index -w "$work/wheels" "$work/stage" \
  > "$work/wheel.log" 2>&1 || { cat "$work/wheel.log"; fail "pip wheel failed"; }
wheel=$work/wheels/graspga-0.1.0-$tag-$tag-linux_x86_64.whl
[[ -f $wheel ]] || { ls "$work/wheels"; fail "no wheel tagged $tag-$tag-linux_x86_64"; }
$python - "$wheel" <<'PY' || fail "the wheel's contents"
import sys, zipfile
names = zipfile.ZipFile(sys.argv[1]).namelist()
native = [n for n in names if n.startswith("graspga/_native.") and n.endswith(".so")]
assert native, "no compiled extension in the wheel"
for needed in ("graspga/cli.py", "graspga/__main__.py", "graspga/server/http.py"):
    assert needed in names, f"{needed} is not in the wheel"
entry = [n for n in names if n.endswith(".dist-info/entry_points.txt")]
assert entry, "no entry points"
print(f"wheel_test: {sys.argv[1].rsplit('/', 1)[1]}: {len(names)} files, {native[0]}")
PY
echo "wheel_test: wheel size $(stat -c %s "$wheel") bytes"

$python -m venv --system-site-packages "$work/venv"
"$work/venv/bin/pip" install --quiet --no-index --no-deps "$wheel" > "$work/install.log" 2>&1 \
  || { cat "$work/install.log"; fail "pip install of the wheel failed"; }

"$build_dir/bin/graspga-server" --domain $domain --workers 1 > "$work/server.log" 2>&1 &
server=$!
mkdir "$work/elsewhere"
cd "$work/elsewhere"
# Nothing of the tree on the path: the package must come from the venv.
where=$(env -u PYTHONPATH "$work/venv/bin/python" -c 'import graspga; print(graspga.__file__)')
[[ $where == "$work/venv/"* ]] || fail "graspga imported from $where, not from the venv"
set +e
env -u PYTHONPATH "$work/venv/bin/python" -m graspga plan duck --domain $domain --points 300 --population 20 \
  --generations 5 --server-timeout 30 --quiet --db "$work/runs.sqlite" --json "$work/run.json" \
  > "$work/plan.out" 2> "$work/plan.err"
code=$?
set -e
cat "$work/plan.out"
((code == 0)) || { cat "$work/plan.err" "$work/server.log"; fail "graspga plan duck exited $code"; }
grep -q "succeeded" "$work/plan.out" || fail "graspga plan duck did not say it succeeded"
$python -c "import json, sys; r = json.load(open(sys.argv[1])); assert r['grasps'], 'no grasps'
print(f\"wheel_test: {len(r['grasps'])} grasps, best epsilon {r['grasps'][0]['epsilon']:.6e}\")" "$work/run.json" \
  || fail "the run record has no grasps"
env -u PYTHONPATH "$work/venv/bin/graspga" runs --db "$work/runs.sqlite" | grep -q succeeded \
  || fail "the console script does not list the recorded run"
kill -TERM "$server"
wait "$server" || { cat "$work/server.log"; fail "the server exited $? on SIGTERM"; }
server=""
echo "wheel_test: passed"
