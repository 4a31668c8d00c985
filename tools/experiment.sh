#!/usr/bin/env bash
# The main job behind `make experiment`, run after the set-up: the dataset statistics, the
# perception caches and tables with their plots, then the paper's planning experiment — the sweep
# of scenarios/iros22.toml, Fig. 8 and the map of one mission — ending with the summary table and
# the paths of the figures. Every cache, table and sweep whose inputs key is unchanged is reused
# (the sweep with --reuse), so a second run with nothing changed only prints and redraws the plots.
# HAZSIM_VISION_IMPORT=preds.csv uses a real CNN's outputs instead of the surrogate CNN.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
HAZSIM="${HAZSIM_BUILD_DIR:-$ROOT/build}/hazsim"
PYTHON=/usr/bin/python3 # Debian's, with h5py and matplotlib
RESULTS="${HAZSIM_RESULTS:-$ROOT/results}" # hazsim's default: results/ in the source tree
cd "$ROOT"

echo "== Dataset (hazsim data info)"
"$HAZSIM" data info

echo
echo "== Language perception: the cache, rebuilt only when an input changes (hazsim perceive language)"
"$HAZSIM" perceive language

echo
echo "== Table II: the word classifiers on the test tuples, measured only when an input changes (hazsim perceive language --table)"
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
echo "== Table III: fusion of vision and words, measured only when an input changes (hazsim perceive fusion --table)"
"$HAZSIM" perceive fusion --table

echo
echo "== Perception plots (analysis/)"
"$PYTHON" analysis/plot_likelihoods.py
"$PYTHON" analysis/plot_fusion.py

OUT="$RESULTS/iros22"
echo
echo "== The planning experiment: hazsim sweep scenarios/iros22.toml --out $OUT --reuse"
SUMMARY=$("$HAZSIM" sweep scenarios/iros22.toml --out "$OUT" --reuse)

# One mission drawn on the map: run 17 of risk-aware VL-10 at τ = 3.
"$HAZSIM" run scenarios/iros22.toml --planner risk-aware --modality VL-10 --tau 3 --run 17 \
  --json "$OUT/mission_VL-10_tau3_run17.json" >/dev/null
echo
echo "== Figures (analysis/)"
FIGURE=$("$PYTHON" analysis/plot_success_rate.py "$OUT/results.h5" --out "$OUT/success_rate.png")
MAP=$("$PYTHON" analysis/plot_map.py "$OUT/mission_VL-10_tau3_run17.json" --out "$OUT/mission_VL-10_tau3_run17.png")

echo
echo "== Summary (success %, 95 % Wilson intervals; Δ: paired difference with shortest-path; $OUT/summary.md has the McNemar p-values)"
echo "$SUMMARY"
echo
echo "figures:"
echo "  $FIGURE   (success rate vs τ, the paper's Fig. 8)"
echo "  $MAP   (the school coloured by danger, one mission's path)"
echo "  $RESULTS/perception/likelihoods.png   $RESULTS/perception/fusion_vs_words.png"
