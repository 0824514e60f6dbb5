#!/usr/bin/env bash
# Fails on any C++ file that differs from .clang-format and on Python that black would reformat
# or flake8 flags (settings: pyproject.toml, .flake8). Run by scripts/test.sh, so CI fails too.
# Fix with: git ls-files '*.cc' '*.h' '*.c' | xargs clang-format -i; black $(git ls-files '*.py')
set -euo pipefail
cd "$(dirname "$0")/.."

mapfile -t cpp < <(git ls-files '*.cc' '*.h' '*.cpp' '*.hpp' '*.c')
mapfile -t python < <(git ls-files '*.py')
status=0
if ! clang-format --dry-run --Werror "${cpp[@]}"; then
  echo "check-format.sh: the C++ files above differ from .clang-format" >&2
  status=1
fi
if ! black --check --quiet "${python[@]}"; then
  black --check "${python[@]}" 2>&1 | grep '^would reformat' >&2 || true
  echo "check-format.sh: black would reformat the Python files above" >&2
  status=1
fi
if ! flake8 "${python[@]}"; then
  echo "check-format.sh: flake8 findings above" >&2
  status=1
fi
[[ $status -eq 0 ]] && echo "check-format.sh: ${#cpp[@]} C++ and ${#python[@]} Python files are formatted and lint-free"
exit $status
