#!/bin/sh
# Closing the loop on a coupled recording (examples/calibrate/README.md, section 4).
# usage: sh coupled-walkthrough.sh [path/to/elevsim]   (default: ./build/elevsim); ~1 min.
set -e
E=${1:-./build/elevsim}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p calibrate-example && cd calibrate-example
case "$E" in /*) ;; *) E="$OLDPWD/$E" ;; esac
# 1. A coupled run of the short default case (1.2 s of direct-flow feeding at 0.79 m/s) whose
#    tachometer reads 2 % high; the recording does not say so.
"$E" synth --coupled "$here/coupled-direct-flow.yaml" -o coupled.csv --effect sensor:speed_gain=1.02 --seed 11
# 2. Calibrate: the recorded head-shaft torque is the replay's known load.
"$E" calibrate -o out-coupled coupled.csv
echo "see calibrate-example/out-coupled/report.md"
