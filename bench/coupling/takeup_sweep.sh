#!/bin/sh
# bench/coupling/takeup_sweep.sh: the take-up sizing sweep of the drive issue, run coupled
# The default case (0.79 m/s, 0.3 kg/s direct flow) at each take-up force, then the
# drive-only sweep with the analytic load (`elevsim sweep`, drive/load.h) at the run's own
# filling factor for comparison. Prints per force: min slip margin, deflection at feed height
# and max, tension range, mean power.
#   bench/coupling/takeup_sweep.sh [build-dir] [duration s] [forces N ...]
# Defaults: build, 1.2 s, 30 50 70 100 150 200 N. Results: docs/coupled-run.md.
set -e
B=${1:-build}
T=${2:-1.2}
shift 2 2>/dev/null || true
F=${*:-30 50 70 100 150 200}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${OUT:-$(mktemp -d)}
CASE=$SRC/examples/validation-default.yaml
for f in $F; do
    "$B/elevsim" run "$CASE" --duration "$T" --takeup-force "$f" --no-plots --quiet \
        --out "$OUT/takeup-$f" > "$OUT/takeup-$f.log"
done
python3 - "$OUT" $F <<'PY'
import json, sys
out, forces = sys.argv[1], sys.argv[2:]
print("coupled take-up sweep (validation-default, 0.79 m/s, 0.3 kg/s direct flow)")
print("  F_A [N]  slip margin min  deflection feed [mm]  max [mm]  tension [N]      P [W]  k_phi")
for f in forces:
    with open(f"{out}/takeup-{f}_summary.json") as fh:
        s = json.load(fh)
    print(f"  {float(f):7.1f}  {s['slip_margin_min']:15.3f}  {1e3 * s['deflection_feed_m']:20.3f}  "
          f"{1e3 * s['deflection_max_m']:8.3f}  {s['tension_min_N']:5.1f}..{s['tension_max_N']:5.1f}  "
          f"{s['power_mean_W']:9.2f}  {s['filling_factor_mean']:.3f}")
PY
echo "outputs in $OUT"
