#!/usr/bin/env bash
# Builds the viewer (web/ -> web/dist/) from the npm packages pinned in web/package-lock.json;
# with an argument, also copies the result there (the Dockerfile's build stage).
set -euo pipefail
cd "$(dirname "$0")/../web"
if [[ ! -d node_modules ]] || [[ package-lock.json -nt node_modules/.package-lock.json ]]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
npm run --silent build
if [[ $# -ge 1 ]]; then
  mkdir -p "$1"
  cp -r dist/. "$1/"
fi
