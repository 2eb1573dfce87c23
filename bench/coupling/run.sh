#!/bin/sh
# bench/coupling/run.sh: what the coupling costs over the DEM step alone (at most
# 10 %), on the 10 000-sphere scooping case at 0.39 m/s, and the effect of the exchange interval.
#   bench/coupling/run.sh [build-dir] [simulated seconds]      (default: build, 0.05 s)
# Runs `elevsim run examples/validation-scooping-0.39.yaml` four times for the same simulated
# time: prescribed bucket kinematics (the DEM alone, no drive) and coupled with exchange every
# 1, 10 and 100 DEM steps, then prints the loop's process CPU time (robust on a shared machine)
# and the ratios. RESTART=FILE starts every run from a settled bed (elevsim run --restart).
# Results: docs/coupled-run.md ("Performance").
set -e
B=${1:-build}
T=${2:-0.05}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${OUT:-$(mktemp -d)}
CASE=$SRC/examples/validation-scooping-0.39.yaml
run() { # name, extra args
    n=$1; shift
    "$B/elevsim" run "$CASE" --duration "$T" --no-plots --quiet --out "$OUT/$n" \
        ${RESTART:+--restart "$RESTART"} "$@" > "$OUT/$n.log"
}
run prescribed --prescribed 0.39
run m1 --exchange-every 1
run m10 --exchange-every 10
run m100 --exchange-every 100
python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
def load(n):
    with open(f"{out}/{n}_summary.json") as f:
        return json.load(f)
p = load("prescribed")
# the loop's CPU time, measured (cpu_s_loop); the split per part is estimated from sampled
# intervals (cpl/sim.h) and printed for orientation only
base = p["cpu_s_loop"]
print(f"DEM alone (prescribed kinematics): {base:.2f} s CPU for {p['simulated_s']:.4f} s simulated, "
      f"{p['particles']} particles")
for n in ("m1", "m10", "m100"):
    s = load(n)
    c = s["cpu_s_split"]
    tot = s["cpu_s_loop"]
    print(f"coupled, exchange every {s['exchange_every']:3d}: loop {tot:.2f} s CPU (split ~ DEM {c['dem']:.2f}, "
          f"drive {c['drive']:.2f}, exchange {c['exchange']:.2f}): total / DEM alone = {tot / base:.3f} "
          f"(coupling cost {100 * (tot / base - 1):.1f} %), simulated s per CPU hour "
          f"{s['simulated_s'] / tot * 3600:.3g}; mean power {s['power_mean_W']:.2f} W, "
          f"material torque {s['head_torque_material_N_m']:.4f} N m, audit {100 * s['energy_J']['relative']:.3f} %")
PY
echo "outputs in $OUT"
