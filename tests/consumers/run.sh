#!/usr/bin/env bash
# The consumer checks (README.md beside this file): plans the test missions into every format
# that has a real consumer here, then runs the consumers on them. Needs $MISSIONC (the binary),
# $PYTHON (a Python with requirements.txt installed) and this folder's node_modules (npm ci).
set -euo pipefail
cd "$(dirname "$0")"
: "${MISSIONC:?the missionc binary}" "${PYTHON:?a Python with requirements.txt}"

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
geojson=()
for name in five-points deck-pass; do
  mission="../data/emit/$name.mission"
  "$MISSIONC" plan "$mission" -o "$out/$name.json"
  "$MISSIONC" plan "$mission" --format waypoints -o "$out/$name.waypoints"
  "$MISSIONC" plan "$mission" --format kml -o "$out/$name.kml"
  "$MISSIONC" plan "$mission" --format geojson -o "$out/$name.geojson"
  tours="$("$PYTHON" -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["tours"]))' "$out/$name.json")"
  if [ "$tours" -eq 1 ]; then
    files=("$out/$name.waypoints")
  else
    files=()
    for k in $(seq 1 "$tours"); do files+=("$out/$name-tour$k.waypoints"); done
  fi
  "$PYTHON" check_waypoints.py "$mission" "$out/$name.json" "${files[@]}"
  "$PYTHON" check_kml.py "$mission" "$out/$name.json" "$out/$name.kml"
  geojson+=("$out/$name.json" "$out/$name.geojson")
done
# A track mission (its reference instead of tours; no waypoint file), anchored here.
sed 's/^mission ".*" {$/&\n  origin lat 48.629 deg lon 2.441 deg alt 35 m/' \
  ../../missions/tracking-line.mission > "$out/track.mission"
"$MISSIONC" plan "$out/track.mission" -o "$out/track.json"
"$MISSIONC" plan "$out/track.mission" --format kml -o "$out/track.kml"
"$MISSIONC" plan "$out/track.mission" --format geojson -o "$out/track.geojson"
"$PYTHON" check_kml.py "$out/track.mission" "$out/track.json" "$out/track.kml"
geojson+=("$out/track.json" "$out/track.geojson")

node check-geojson.js "${geojson[@]}"

# The flight report (report/check_report.py) in headless Chromium: the five points flown, with
# Monte Carlo runs. The PNG reader's own tests first; and a page with a console error must fail.
"$PYTHON" report/test_pixels.py
"$MISSIONC" sim ../data/emit/five-points.mission --monte-carlo 4 --report "$out/report.html" > /dev/null
"$PYTHON" report/check_report.py --tours 2 --monte-carlo "$out/report.html"
sed -e 's|<meta http-equiv="Content-Security-Policy"[^>]*>||' \
  -e 's|<footer>|<script>console.error("deliberate")</script><footer>|' \
  "$out/report.html" > "$out/broken.html"
if "$PYTHON" report/check_report.py --tours 2 --monte-carlo "$out/broken.html" 2> "$out/broken.log"; then
  echo "check_report.py passed a page with a console error" >&2
  exit 1
fi
grep -q 'console.error: deliberate' "$out/broken.log"
