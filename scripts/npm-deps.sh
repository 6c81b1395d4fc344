#!/usr/bin/env bash
# Installs the npm packages the tests need into a cache folder (default .cache/npm), pinned:
# three.js for the threejs export's page. Safe to run again: nothing happens when it is there.
#   scripts/npm-deps.sh [CACHE_DIR]
set -euo pipefail

cache=${1:-.cache/npm}
three_version=0.187.0
if [ -f "$cache/node_modules/three/package.json" ] && \
   grep -q "\"version\": \"$three_version\"" "$cache/node_modules/three/package.json"; then
  exit 0
fi
if ! command -v npm >/dev/null; then
  echo "npm-deps: npm is missing; install Node.js 18 or later (Debian: apt-get install nodejs npm)" >&2
  exit 1
fi
mkdir -p "$cache"
echo "npm-deps: installing three@$three_version into $cache"
npm install --prefix "$cache" --no-save --no-audit --no-fund --loglevel=error "three@$three_version"
