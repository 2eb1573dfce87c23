#!/bin/sh
# bench/coupling/takeup_sweep.sh: the take-up sizing of `elevsim design`, run coupled
# The default case (0.79 m/s, 0.3 kg/s direct flow) at each take-up force, over a belt loop
# after the first fifth of one (the window the design's take-up sizing measures over: the
# sweep's runs of mdl/drive_sweep.h), then per force: the smallest slip margin, the largest
# deflection at the feed height and over the up leg, in that window and over the whole run, the
# tension range and the mean power of the second half. docs/validation.md ("The take-up
# minimum against a coupled sweep") has the figures; compare with `elevsim design` on the duty.
#   bench/coupling/takeup_sweep.sh [build-dir] [duration s] [forces N ...]
# Defaults: build, 6.8 s (5.64 s loop + 1.13 s), 50 60 70 80 100 150 N; CASE=... another case.
set -e
B=${1:-build}
T=${2:-6.8}
if [ $# -ge 2 ]; then shift 2; else shift $#; fi
F=${*:-50 60 70 80 100 150}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${OUT:-$(mktemp -d)}
CASE=${CASE:-$SRC/examples/validation-default.yaml}
for f in $F; do
    "$B/elevsim" run "$CASE" --duration-s "$T" --takeup-force-N "$f" --no-snapshots --no-plots --quiet \
        --out "$OUT/takeup-$f" > "$OUT/takeup-$f.log"
done
python3 - "$OUT" "$T" $F <<'PY'
import csv, json, sys
out, T, forces = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
t0 = T - T / 1.2 if T > 2 else 0.0  # T is 1.2 loops: measure after the first fifth of one
print(f"coupled take-up sweep (validation-default, 0.79 m/s, 0.3 kg/s direct flow), window {t0:.2f}-{T:.2f} s")
print("  F_A [N]  slip min  defl feed [mm]  defl max [mm]  (whole run)  tension [N]    P [W]")
for f in forces:
    with open(f"{out}/takeup-{f}_summary.json") as fh:
        s = json.load(fh)
    rows = [r for r in csv.DictReader(open(f"{out}/takeup-{f}_series.csv")) if float(r["time_s"]) >= t0]
    feed = max(abs(float(r["deflection_feed_m"])) for r in rows)
    dmax = max(abs(float(r["deflection_max_m"])) for r in rows)
    slip = min(float(r["slip_margin"]) for r in rows)
    print(f"  {float(f):7.1f}  {slip:8.3f}  {1e3 * feed:14.2f}  {1e3 * dmax:13.2f}  "
          f"({1e3 * abs(s['deflection_max_m']):6.2f})  {s['tension_min_N']:5.1f}..{s['tension_max_N']:5.1f}"
          f"  {s['power_mean_W']:7.2f}")
PY
echo "outputs in $OUT"
