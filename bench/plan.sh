#!/usr/bin/env bash
# Planning benchmark (issue 7): wall-clock time of `missionc plan` (release) on the bridge
# example and on a generated 50-point inspection mission, median of RUNS runs (default 3).
# The 50-point mission (bench/generate_mission.py) spreads 50 inspection points over the faces
# of a four-span viaduct like missions/bridge-inspection.mission: piers as cylinders, the deck
# as a box, points 4-8 m off the structure, steady wind, endurance for several tours.
# Usage: [RUNS=3] bench/plan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-3}
cargo build --release --quiet
BIN=target/release/missionc
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
python3 bench/generate_mission.py 50 > "$TMP/fifty.mission"
"$BIN" check "$TMP/fifty.mission" > /dev/null

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "| mission | median wall time (s) | runs |"
echo "|---|---|---|"
for m in missions/bridge-inspection.mission "$TMP/fifty.mission"; do
  times=$(for _ in $(seq "$RUNS"); do
    /usr/bin/time -f "%e" "$BIN" plan "$m" -o "$TMP/plan.json" 2>&1 >/dev/null | tail -1
  done)
  echo "| $(basename "$m") | $(echo "$times" | median) | $RUNS |"
done
