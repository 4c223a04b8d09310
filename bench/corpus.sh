#!/usr/bin/env bash
# The generated-mission benchmark (issue 18): plans COUNT random realistic missions of
# `missionc::corpus` (seeds SEED, SEED+1, ...) one after the other, as `missionc plan` would,
# and prints: how many checked clean and planned (every leg verified by
# `plan::trajectory::verify`), the refusals whose suggested fix plans, the failures by
# diagnostic code (with their seeds), the outcome by structure and vehicle, and the plan times
# (median, p95, max; of all, then of the planned ones) with the five slowest seeds. Missions that failed are written to OUT (default: a temporary folder,
# printed) for `missionc plan` to reproduce. Change the seed often: never tune on one.
# Usage: bench/corpus.sh [COUNT] [SEED] [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
COUNT="${1:-500}"
SEED="${2:-$(date +%s)}"
OUT="${3:-$(mktemp -d)}"
cargo build --release --quiet --example corpus
echo "seed $SEED, failing missions in $OUT"
target/release/examples/corpus --count "$COUNT" --seed "$SEED" --write "$OUT" --quiet
