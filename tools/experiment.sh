#!/usr/bin/env bash
# The main job behind `make experiment`, run after the set-up. It grows with the project: today it
# prints the dataset statistics.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
HAZSIM="${HAZSIM_BUILD_DIR:-$ROOT/build}/hazsim"
cd "$ROOT"

echo "== Dataset (hazsim data info)"
"$HAZSIM" data info
