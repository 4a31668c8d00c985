#!/usr/bin/env bash
# The main job behind `make experiment`, run after the set-up. It grows with the project: the
# dataset statistics, the perception caches and tables, and their plots.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
HAZSIM="${HAZSIM_BUILD_DIR:-$ROOT/build}/hazsim"
cd "$ROOT"

echo "== Dataset (hazsim data info)"
"$HAZSIM" data info

echo
echo "== Language perception: the cache, rebuilt only when an input changes (hazsim perceive language)"
"$HAZSIM" perceive language

echo
echo "== Table II: the word classifiers on the test tuples (hazsim perceive language --table)"
"$HAZSIM" perceive language --table
