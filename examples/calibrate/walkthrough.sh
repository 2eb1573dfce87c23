#!/bin/sh
# Closing the loop on a recording, step by step (examples/calibrate/README.md).
# usage: sh walkthrough.sh [-o DIR] [path/to/elevsim]
#   (default: ./build/elevsim; every file goes under DIR, default ./calibrate-example)
set -e
out=calibrate-example
while [ $# -gt 0 ]; do
  case "$1" in
    -o) out=$2; shift 2 ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) break ;;
  esac
done
E=${1:-./build/elevsim}
# absolute paths first: the script then works in $out, wherever it was started from
case "$E" in /*) ;; *) E="$(pwd)/$E" ;; esac
[ -x "$E" ] || { echo "walkthrough: no elevsim at $E (give its path)" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out" && cd "$out"

# 1. Three commissioning runs of the empty validation elevator: the same frequency steps at
#    three take-up forces. The "rig" has a gearbox churning loss the machine file does not
#    declare; the recordings do not say so.
for F in 120 200 300; do
  "$E" synth -o run_$F.csv --takeup-force-N $F --seed $F --steps 20,60,100,40,80 --hold-s 3 \
       --effect gear_churning:torque_N_m=0.02,viscous_N_m_s=1e-4
done
# a fourth run, kept back for the cross-check
"$E" synth -o check_250.csv --takeup-force-N 250 --seed 250 --steps 20,60,100,40,80 --hold-s 3 \
     --effect gear_churning:torque_N_m=0.02,viscous_N_m_s=1e-4

# 2. Close the loop: residual -> candidate effects -> fit -> error before and after.
"$E" calibrate -o out run_120.csv run_200.csv run_300.csv --check check_250.csv

# 2b. The fitted machine file is a machine file: run the belt-resolving drive train with it
#     (its effects: section switches the churning loss on) and with the declared machine.
for M in validation-elevator "$PWD/out/machine.yaml"; do
  printf 'machine: %s\nrun: {duration_s: 3, output_interval_s: 0.01, initial_speed_m_s: 0.79}\nschedule: [[0, 40]]\noutput: {dir: drive-out, h5: false, plots: false}\n' "$M" > drive-case.yaml
  "$E" drive drive-case.yaml | grep "electric power"
done

# 3. Real data: the book's Table 8.1 (drum speed of the empty rig at 17 frequencies).
"$E" calibrate -o out-table81 "$here/table-8.1-empty-rig.csv"

echo "see $(pwd)/out/report.md and $(pwd)/out-table81/report.md"
