#!/usr/bin/env bash
# Resource limits on a large generated map (part of `make bench`; runs alone too): a 316 × 317 grid
# (100,172 vertices, exits in the middle of each outer wall) is generated, loaded, and swept for 10
# runs per cell from its centre. Reports wall time and peak resident memory of each step (GNU time)
# (and CPU time, user + system: the wall time of a shared machine) beside the sweep's own
# peak-memory line; the limit to compare against is 2 GiB.
#   GRID_ROWS, GRID_COLS   grid size (default 316 × 317)
#   GRID_RUNS              runs per cell (default 10)
# Then map loading at scale: a LOAD_ROWS × LOAD_COLS grid (default 1000 × 1000, 10⁶ vertices) as a
# binary hazsim-map file and as node-link JSON, each loaded alone (`map info --load-only`);
# targets: under 3 s and 300 MB.
#   LOAD_ROWS, LOAD_COLS   grid size for the loading measurement (LOAD_ROWS=0 skips it)
# Then a sweep at that size: the binary grid, its western half burning, 100 runs × 2 cells
# (risk-aware with no-sensor and VL-3, τ = 4, from the centre); target: 5 minutes on 2 cores
# within 1 GiB. Needs the perception caches (make experiment); skipped without them.
#   SWEEP6_RUNS            runs per cell (default 100)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD="${HAZSIM_BUILD_DIR:-$ROOT/build}"
RESULTS="${HAZSIM_RESULTS:-$ROOT/results}" # hazsim's default: results/ in the source tree
ROWS=${GRID_ROWS:-316}
COLS=${GRID_COLS:-317}
RUNS=${GRID_RUNS:-10}
cd "$ROOT"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

# Runs a command under GNU time; prints its wall time and peak RSS, keeps its output in $WORK/out.
measured() {
  local label=$1
  shift
  /usr/bin/time -v -o "$WORK/time" "$@" >"$WORK/out"
  awk -v label="$label" -F': ' '
    /Elapsed \(wall clock\)/ { n = split($2, t, ":"); wall = (n == 3 ? t[1] * 3600 + t[2] * 60 + t[3] : t[1] * 60 + t[2]) }
    /User time|System time/ { cpu += $2 }
    /Maximum resident set size/ { rss = $2 / 1024 }
    END { printf "   %-34s wall %7.2f s, CPU %7.2f s, peak RSS %7.1f MiB\n", label, wall, cpu, rss }' "$WORK/time"
}

echo "== A ${ROWS} × ${COLS} grid map: generate, load, and a ${RUNS}-run sweep (limit: 2 GiB)"
measured "map generate grid" "$BUILD/hazsim" map generate grid --rows "$ROWS" --cols "$COLS" --out "$WORK/grid.json"
sed 's/^/   /' "$WORK/out"
centre=$(grep -oP 'centre vertex \K[0-9]+' "$WORK/out")
measured "map info (load + statistics)" "$BUILD/hazsim" map info "$WORK/grid.json"

# The western half burns, the rest is intact; modalities that need perception caches only when
# they exist (make experiment builds them).
modalities='"no-sensor", "full-knowledge", "oracle"'
caches=()
if [ -f "$RESULTS/perception/language_cache.h5" ] && [ -f "$RESULTS/perception/vision_cache.h5" ]; then
  modalities='"no-sensor", "vision", "VL-3", "full-knowledge", "oracle"'
  caches=(--language-cache "$RESULTS/perception/language_cache.h5" --vision-cache "$RESULTS/perception/vision_cache.h5")
fi
{
  printf 'name = "grid-bench"\nseed = 1\nruns = %s\ntaus = [2]\nstart = %s\n\n[map]\nfile = "grid.json"\n\n' "$RUNS" "$centre"
  printf '[[segments]]\nname = "west, burning"\nscenes = ["TheFinalDestination/BurningRoom_111"]\nvertices = ['
  awk -v rows="$ROWS" -v cols="$COLS" 'BEGIN { sep = ""; for (r = 0; r < rows; ++r) for (c = 0; c < cols / 2 - 1; ++c) { printf "%s%d", sep, r * cols + c; sep = ", " } }'
  printf ']\n\n[[segments]]\nname = "the rest"\nvertices = "remaining"\nscenes = ["Titanic/FancyInterior_59"]\n\n'
  printf '[[planners]]\nname = "risk-aware"\nmodalities = [%s]\n\n' "$modalities"
  printf '[[planners]]\nname = "shortest-path"\nmodalities = ["no-sensor"]\n'
} >"$WORK/grid.toml"
measured "sweep (${RUNS} runs per cell)" "$BUILD/hazsim" sweep "$WORK/grid.toml" --out "$WORK/results" --quiet "${caches[@]}"
grep '^simulated' "$WORK/out" | sed 's/^/   /'

LOAD_ROWS=${LOAD_ROWS:-1000}
LOAD_COLS=${LOAD_COLS:-1000}
if [ "$LOAD_ROWS" != 0 ]; then
  echo "== Loading a ${LOAD_ROWS} × ${LOAD_COLS} grid map (targets: under 3 s, within 300 MB)"
  measured "map generate grid (binary)" "$BUILD/hazsim" map generate grid --rows "$LOAD_ROWS" --cols "$LOAD_COLS" --out "$WORK/load.h5"
  measured "map convert binary to JSON" "$BUILD/hazsim" map convert "$WORK/load.h5" "$WORK/load.json"
  measured "map convert JSON to binary" "$BUILD/hazsim" map convert "$WORK/load.json" "$WORK/again.h5"
  for form in h5 json; do
    measured "load ${form} (map info --load-only)" "$BUILD/hazsim" map info --load-only "$WORK/load.$form"
    sed 's/^/      /' "$WORK/out"
  done
  printf '   file sizes: binary %s MB, JSON %s MB\n' "$(( $(stat -c %s "$WORK/load.h5") / 1000000 ))" "$(( $(stat -c %s "$WORK/load.json") / 1000000 ))"

  SWEEP6_RUNS=${SWEEP6_RUNS:-100}
  echo "== A sweep on the ${LOAD_ROWS} × ${LOAD_COLS} grid: ${SWEEP6_RUNS} runs × 2 cells (targets: 5 minutes, 1 GiB)"
  if [ ${#caches[@]} -gt 0 ]; then
    centre6=$(( (LOAD_ROWS / 2) * LOAD_COLS + LOAD_COLS / 2 ))
    {
      printf 'name = "grid-sweep"\nseed = 1\nruns = %s\ntaus = [4]\nstart = %s\n\n[map]\nfile = "load.h5"\n\n' "$SWEEP6_RUNS" "$centre6"
      printf '[[segments]]\nname = "west, burning"\nscenes = ["TheFinalDestination/BurningRoom_111"]\nvertices = ['
      awk -v rows="$LOAD_ROWS" -v cols="$LOAD_COLS" 'BEGIN { sep = ""; for (r = 0; r < rows; ++r) for (c = 0; c < cols / 2 - 1; ++c) { printf "%s%d", sep, r * cols + c; sep = ", " } }'
      printf ']\n\n[[segments]]\nname = "the rest"\nvertices = "remaining"\nscenes = ["Titanic/FancyInterior_59"]\n\n'
      printf '[[planners]]\nname = "risk-aware"\nmodalities = ["no-sensor", "VL-3"]\n'
    } >"$WORK/sweep6.toml"
    measured "sweep (${SWEEP6_RUNS} runs per cell)" "$BUILD/hazsim" sweep "$WORK/sweep6.toml" --out "$WORK/results6" --quiet "${caches[@]}"
    grep '^simulated' "$WORK/out" | sed 's/^/   /'
  else
    echo "   skipped: no perception caches in $RESULTS/perception (run make experiment first)"
  fi
fi
