#!/usr/bin/env bash
# The generated-mission flight benchmark (issue 19): plans COUNT random realistic missions of
# `missionc::corpus` (seeds SEED, SEED+1, ...), flies every one that plans as `missionc sim`
# would (in its own forecast wind and gusts) and, with RUNS > 0, RUNS Monte Carlo flights in
# random gusts each, and prints: how many succeed (by structure and vehicle), why the others
# failed (with their seeds), the flights that entered an obstacle's clearance or half of it,
# the quadrotors' farthest distance from their points while dwelling, the chatter figure
# (sign changes per second of each commanded rate), and the Monte Carlo success rate.
# Change the seed often: never tune on one.
# Usage: bench/flights.sh [COUNT] [SEED] [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
COUNT="${1:-200}"
SEED="${2:-$(date +%s)}"
RUNS="${3:-0}"
cargo build --release --quiet --example flights
echo "seed $SEED"
target/release/examples/flights --count "$COUNT" --seed "$SEED" --monte-carlo "$RUNS" --quiet
