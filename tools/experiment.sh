#!/usr/bin/env bash
# The main job behind `make experiment`, run after the set-up. It grows with the project: the
# dataset statistics, the perception caches and tables, and their plots.
# HAZSIM_VISION_IMPORT=preds.csv uses a real CNN's outputs instead of the surrogate CNN.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
HAZSIM="${HAZSIM_BUILD_DIR:-$ROOT/build}/hazsim"
PYTHON=/usr/bin/python3 # Debian's, with h5py and matplotlib
cd "$ROOT"

echo "== Dataset (hazsim data info)"
"$HAZSIM" data info

echo
echo "== Language perception: the cache, rebuilt only when an input changes (hazsim perceive language)"
"$HAZSIM" perceive language

echo
echo "== Table II: the word classifiers on the test tuples (hazsim perceive language --table)"
"$HAZSIM" perceive language --table

echo
if [ -n "${HAZSIM_VISION_IMPORT:-}" ]; then
  echo "== Vision perception from $HAZSIM_VISION_IMPORT (hazsim perceive vision --import)"
  "$HAZSIM" perceive vision --import "$HAZSIM_VISION_IMPORT"
else
  echo "== Vision perception: the SURROGATE CNN like VGG-13 (hazsim perceive vision)"
  "$HAZSIM" perceive vision
fi

echo
echo "== Table III: fusion of vision and words (hazsim perceive fusion --table)"
"$HAZSIM" perceive fusion --table

echo
echo "== Plots (analysis/)"
"$PYTHON" analysis/plot_likelihoods.py
"$PYTHON" analysis/plot_fusion.py
