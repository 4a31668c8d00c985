#!/usr/bin/env bash
# The main job behind `make experiment`, run after the set-up. It tells the whole story:
#   1. perception: the dataset, Table I (the surrogate CNN calibrated to it), Table II, the
#      tempering exponents, Table III with the tempered rows, the reliability of ŝ, their plots;
#   2. the paper's experiment (iros22), and the corridor fire that follows the paper's story, at
#      1000 runs per cell, with Fig. 8 and one mission on the map; the same on Hollinger's office
#      and museum (the MESPP graphs);
#   3. the scenario families at 1000 runs per cell (school-segments and school-blobs pre-registered,
#      school-decision-points designed after measuring iros22; blobs on the two Hollinger buildings
#      pre-registered), with their plots;
#   4. the planners' leaderboard, short (5 scenarios per family and of the small maps, 50 runs; make
#      bench runs it whole);
#   5. a planner written in Python, swept beside the built-ins from the Python module;
#   6. "Reproducing the paper": each claim, the paper's figure and ours, from paired tests;
#   7. results/report.html: the paper's experiment on one self-contained page (hazsim report).
# Every cache, table and sweep whose inputs key is unchanged is reused (sweeps and studies with
# --reuse / automatically), so a second run with nothing changed prints and redraws the plots only.
# HAZSIM_VISION_IMPORT=preds.csv uses a real CNN's outputs instead of the surrogate CNN.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
HAZSIM="${HAZSIM_BUILD_DIR:-$ROOT/build}/hazsim"
PYTHON=/usr/bin/python3 # Debian's, with h5py and matplotlib
RESULTS="${HAZSIM_RESULTS:-$ROOT/results}" # hazsim's default: results/ in the source tree
PERCEPTION="$RESULTS/perception"
STARTED=$SECONDS
cd "$ROOT"

section() { printf '\n== %s\n' "$*"; }

section "Dataset (hazsim data info)"
"$HAZSIM" data info

section "Language perception: the cache, rebuilt only when an input changes (hazsim perceive language)"
"$HAZSIM" perceive language

section "Table II: the word classifiers on the test tuples, measured only when an input changes (hazsim perceive language --table)"
"$HAZSIM" perceive language --table

if [ -n "${HAZSIM_VISION_IMPORT:-}" ]; then
  section "Vision perception from $HAZSIM_VISION_IMPORT (hazsim perceive vision --import)"
  "$HAZSIM" perceive vision --import "$HAZSIM_VISION_IMPORT"
  SURROGATE=()
else
  section "Table I and the vision cache: the SURROGATE CNN calibrated to Table I on the test images (hazsim perceive vision --table)"
  "$HAZSIM" perceive vision --table
  SURROGATE=(--surrogate)
fi

section "Tempered fusion: the exponents α_k fitted by 9-fold cross-validation on train+val (hazsim perceive tempering)"
"$HAZSIM" perceive tempering

section "Table III: fusion of vision and words, with the tempered rows VLt-k (hazsim perceive fusion --table)"
"$HAZSIM" perceive fusion --table

section "Reliability of the estimated survival ŝ (hazsim perceive reliability)"
"$HAZSIM" perceive reliability

section "Perception plots (analysis/)"
"$PYTHON" analysis/plot_likelihoods.py
"$PYTHON" analysis/plot_fusion.py
"$PYTHON" analysis/plot_reliability.py

# sweep NAME: scenarios/NAME.toml at its 1000 runs per cell, reused when its inputs are unchanged,
# with Fig. 8 and run 17 of risk-aware VL-10 at τ = 3 on the map.
FIGURES=()
sweep() {
  local name=$1 out="$RESULTS/$1"
  section "The planning experiment $name: hazsim sweep scenarios/$name.toml --out $out --reuse"
  "$HAZSIM" sweep "scenarios/$name.toml" --out "$out" --reuse
  "$HAZSIM" run "scenarios/$name.toml" --planner risk-aware --modality VL-10 --tau 3 --run 17 \
    --json "$out/mission_VL-10_tau3_run17.json" >/dev/null
  FIGURES+=("$("$PYTHON" analysis/plot_success_rate.py "$out/results.h5" --out "$out/success_rate.png")   ($name: success rate and gain vs τ, the paper's Fig. 8)")
  FIGURES+=("$("$PYTHON" analysis/plot_map.py "$out/mission_VL-10_tau3_run17.json" --out "$out/mission_VL-10_tau3_run17.png")   ($name: one mission, the beliefs at each choice)")
  FIGURES+=("$("$PYTHON" analysis/animate_mission.py "$out/mission_VL-10_tau3_run17.json" --out "$out/mission_VL-10_tau3_run17.gif")   ($name: the same mission animated, a frame per decision)")
}
sweep iros22
sweep iros22-corridor-fire
sweep iros22-spreading # the authors' smoke model, spreading while the team escapes
sweep hollinger-office # Hollinger & Singh's office (basfora/milp_mespp G60V), no coordinates
sweep hollinger-museum # and their museum (G70V)
sweep three-floors # a generated three-storey building: stairs between floors

# study FAMILY: every scenario and variant of scenarios/families/FAMILY.toml, continued or reused.
COLUMNS=(iros22="$RESULTS/iros22" "corridor fire"="$RESULTS/iros22-corridor-fire"
         "Hollinger office"="$RESULTS/hollinger-office" "Hollinger museum"="$RESULTS/hollinger-museum"
         "three floors"="$RESULTS/three-floors")
study() {
  local name=$1 out="$RESULTS/$1"
  section "The family $name: hazsim study scenarios/families/$name.toml --out $out"
  "$HAZSIM" study "scenarios/families/$name.toml" --out "$out" --quiet
  FIGURES+=("$("$PYTHON" analysis/plot_study.py "$out" "${SURROGATE[@]}")   ($name: gains per modality, and against the oracle's headroom)")
  COLUMNS+=("$name=$out")
}
study school-segments
study school-blobs
study school-decision-points
study school-fire-spread # time: a fire spreading from a random vertex at a random rate, and forecasting
study hollinger-office-blobs # the same blobs on the other buildings
study hollinger-museum-blobs
study three-floors-blobs
time_study=$("$PYTHON" analysis/time_study.py "$RESULTS/school-fire-spread" "${SURROGATE[@]}")
FIGURES+=("$(tail -n 1 <<<"$time_study")   (school-fire-spread: perception and forecasting against the fire's speed; tables in $(head -n 1 <<<"$time_study"))")

section "The planners' leaderboard, short: 5 scenarios per family and of the small maps, 50 runs each (make bench runs it whole)"
"$HAZSIM" study scenarios/leaderboard.toml --runs 50 --count 5 --out "$RESULTS/leaderboard-short" --quiet
FIGURES+=("$("$PYTHON" analysis/plot_leaderboard.py "$RESULTS/leaderboard-short" "${SURROGATE[@]}")   (planners: gain against decision time, short leaderboard)")

section "A planner written in Python beside the built-ins (examples/python/compare_planners.py, docs/python.md)"
python_example=$(PYTHONPATH="${HAZSIM_BUILD_DIR:-$ROOT/build}/python" "$PYTHON" examples/python/compare_planners.py \
  --out "$RESULTS/python-example")
echo "$python_example"
FIGURES+=("$(sed -n 's/^plot: //p' <<<"$python_example")   (a Python planner against risk-aware and the oracle, paired per run)")

section "Reproducing the paper (hazsim claims; the README explains each row)"
"$HAZSIM" claims "${COLUMNS[@]}" --out "$RESULTS/reproducing_the_paper.md"

section "One page for the paper's experiment: hazsim report $RESULTS/iros22 --out $RESULTS/report.html"
report=$("$HAZSIM" report "$RESULTS/iros22" --out "$RESULTS/report.html")

echo
echo "figures:"
for figure in "${FIGURES[@]}"; do
  echo "  $figure"
done
echo "  $PERCEPTION/likelihoods.png   $PERCEPTION/fusion_vs_words.png   $PERCEPTION/reliability.png"
echo "tables: $PERCEPTION/{vision_calibration.csv,language_table.md,fusion_table.md,reliability.csv}"
echo "        $RESULTS/{iros22,iros22-corridor-fire,iros22-spreading,hollinger-office,hollinger-museum,three-floors}/summary.md"
echo "        $RESULTS/school-*/study.md   $RESULTS/hollinger-*-blobs/study.md   $RESULTS/three-floors-blobs/study.md"
echo "        $RESULTS/school-fire-spread/time_study.md"
echo "        $RESULTS/reproducing_the_paper.md   $RESULTS/leaderboard-short/leaderboard.md"
echo "report: $report   (the paper's experiment on one self-contained page: open it in a browser)"
echo "experiment done in $((SECONDS - STARTED)) s"
