#!/usr/bin/env bash
# Routing benchmark: `missionc route` at 2 s and 10 s on the instances of
# ../shared/bench/routing/, against their best-known (or optimal) values. Each budget is run
# with seeds 1..RUNS (default 3) and the median cost is reported. Prints a markdown table:
# instance, best-known, median cost and gap at 2 s and at 10 s, and whether the independent
# checker (../shared/bench/peers/routing/check.py, when present) accepts every run's routes.
# "CMTk nocap" rows drop the capacity (`--ignore-capacity`: duration + service only) and are
# compared with the capacity-free references of ../shared/bench/routing/README.md.
# Usage: [RUNS=3] [ONLY=REGEX] bench/routing.sh [TIME1 TIME2]  (default 2 10). Runs one solve at
# a time. ONLY keeps the rows whose name matches the extended regex (e.g. ONLY='^CMT10').
set -euo pipefail
cd "$(dirname "$0")/.."
B=${ROUTING_BENCH:-../shared/bench/routing}
CHECK=../shared/bench/peers/routing/check.py
T1=${1:-2}
T2=${2:-10}
RUNS=${RUNS:-3}
ONLY=${ONLY:-}
cargo build --release --quiet
BIN=target/release/missionc
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# name|file|flags|reference
ROWS="
CMT6|cmt/CMT6.vrp||555.43
CMT7|cmt/CMT7.vrp||909.68
CMT8|cmt/CMT8.vrp||865.94
CMT9|cmt/CMT9.vrp||1162.55
CMT10|cmt/CMT10.vrp||1395.85
CMT13|cmt/CMT13.vrp||1541.14
CMT14|cmt/CMT14.vrp||866.37
CMT6 nocap|cmt/CMT6.vrp|--ignore-capacity|555.43
CMT7 nocap|cmt/CMT7.vrp|--ignore-capacity|900.84
CMT8 nocap|cmt/CMT8.vrp|--ignore-capacity|865.50
CMT9 nocap|cmt/CMT9.vrp|--ignore-capacity|1160.68
CMT10 nocap|cmt/CMT10.vrp|--ignore-capacity|1372.20
CMT13 nocap|cmt/CMT13.vrp|--ignore-capacity|1541.14
CMT14 nocap|cmt/CMT14.vrp|--ignore-capacity|821.75
A034-02f|acvrp/A034-02f.vrp||1406
A045-03f|acvrp/A045-03f.vrp||1740
A056-03f|acvrp/A056-03f.vrp||1739
A071-03f|acvrp/A071-03f.vrp||2054
ftv33|atsp/ftv33.atsp||1286
ftv70|atsp/ftv70.atsp||1950
kro124p|atsp/kro124p.atsp||36230
bridge-n030|bridge/bridge-n030.vrp||224.075
bridge-n080|bridge/bridge-n080.vrp||328.970
"

median() { python3 -c 'import json,sys,statistics; print("%.3f" % statistics.median(json.load(open(f))["cost"] for f in sys.argv[1:]))' "$@"; }
gap() { python3 -c 'import sys; c,r=map(float,sys.argv[1:]); print("%+.2f %%" % (100*(c-r)/r))' "$1" "$2"; }

echo "median of $RUNS seeds; load average at start: $(cut -d' ' -f1-3 /proc/loadavg) ($(nproc) cores)"
echo
echo "| instance | best-known | ${T1} s (median) | gap | ${T2} s (median) | gap | checker |"
echo "| --- | ---: | ---: | ---: | ---: | ---: | --- |"
echo "$ROWS" | while IFS='|' read -r name file flags ref; do
  [ -z "$name" ] && continue
  if [ -n "$ONLY" ] && ! [[ $name =~ $ONLY ]]; then continue; fi
  row="| $name | $ref"
  verdict="-"
  [ -f "$CHECK" ] && verdict=ok
  variant=orig
  [ -n "$flags" ] && variant=nocap
  for t in "$T1" "$T2"; do
    for seed in $(seq 1 "$RUNS"); do
      out="$TMP/$t.$seed.json"
      # shellcheck disable=SC2086
      "$BIN" route "$B/$file" --time-limit "$t" --seed "$seed" --json $flags >"$out"
      if [ -f "$CHECK" ] && ! python3 "$CHECK" "$B/$file" "$out" --variant "$variant" >/dev/null; then
        verdict=INFEASIBLE
      fi
    done
    c=$(median "$TMP/$t".*.json)
    rm -f "$TMP/$t".*.json
    row="$row | $c | $(gap "$c" "$ref")"
  done
  echo "$row | $verdict |"
done
echo
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
