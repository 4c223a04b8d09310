#!/usr/bin/env bash
# Side by side: missionc's plan::collocation and the CasADi + IPOPT peer on the same scenarios
# (S1 in Wx = 0, 0.3, 1.5, -1.5 m/s and the piecewise wind, S2; trapezoidal, N = 50), in one run.
# Prints per scenario: T (both, fastest heading winding), relative difference, solve time (both,
# medians of REPS identical solves) and the ratio missionc / peer, for all windings and for one NLP.
#
#   bench/trajectory.sh [REPS]      (default 5; from the crate root; needs python3 with the
#                                    peer's requirements: ../shared/bench/peers/trajectory)
set -euo pipefail
cd "$(dirname "$0")/.."
REPS="${1:-5}"
PEER=../shared/bench/peers/trajectory/mintime_casadi.py
OUT="$(mktemp -d)"
trap 'rm -rf "$OUT"' EXIT

cargo bench --quiet --bench trajectory -- "$REPS" > "$OUT/missionc.json"
python3 "$PEER" --scenario S1 S2 --N 50 --disc trap --reps "$REPS" --quiet \
  --results "$OUT/peer.json" > /dev/null

python3 - "$OUT/missionc.json" "$OUT/peer.json" <<'PY'
import json, sys
mine = json.load(open(sys.argv[1]))
peer = json.load(open(sys.argv[2]))
def peer_run(label):
    scen = "S2" if label == "S2" else "S1"
    for r in peer[scen]["runs"]:
        if r.get("discretization") != "trapezoidal" or r.get("N") != 50:
            continue
        if r["label"] == label or (label == "S1 pw-exact" and r["label"].startswith("S1 pw-exact")):
            return r
    return None
print("| scenario | T missionc s | T peer s | rel. diff | ms missionc (all k) | ms peer (all k) | ratio | ms missionc (1 NLP) | ms peer (1 NLP) | ratio | iter missionc / peer |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for row in mine:
    r = peer_run(row["label"])
    a, o = row.get("all", {}), row.get("one", {})
    if r is None or "T" not in a:
        print(f"| {row['label']} | {a.get('T', a.get('error'))} | (peer missing) |")
        continue
    hm = r["heading_mod_2pi"]
    t_peer = hm["T_opt"]
    one_peer = r["solve_ms_median"]
    all_peer = one_peer + sum(b.get("solve_ms", 0.0) for b in hm["branches"] if b["k"] != 0)
    best = [b for b in hm["branches"] if b["k"] == hm["best_k"]][0]
    rel = (a["T"] - t_peer) / t_peer
    one_ms = o.get("ms_median", float("nan"))
    print(f"| {row['label']} (k={a['winding']}) | {a['T']:.5f} | {t_peer:.5f} | {100*rel:+.3f} % "
          f"| {a['ms_median']:.1f} | {all_peer:.1f} | {a['ms_median']/all_peer:.2f} "
          f"| {one_ms:.1f} | {one_peer:.1f} | {one_ms/one_peer:.2f} "
          f"| {a['iterations']} / {best['iterations']} |")
PY
