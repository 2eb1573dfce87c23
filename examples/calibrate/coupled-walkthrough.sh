#!/bin/sh
# Closing the loop on a coupled recording (examples/calibrate/README.md, section 4).
# usage: sh coupled-walkthrough.sh [-o DIR] [path/to/elevsim]   (default: ./build/elevsim); ~1 min.
#   every file goes under DIR (default ./calibrate-example)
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
# 1. A coupled run of the short default case (1.2 s of direct-flow feeding at 0.79 m/s) whose
#    tachometer reads 2 % high; the recording does not say so.
"$E" synth --coupled "$here/coupled-direct-flow.yaml" -o coupled.csv --effect sensor:speed_gain=1.02 --seed 11
# 2. Calibrate: the recorded head-shaft torque is the replay's known load.
"$E" calibrate -o out-coupled coupled.csv
echo "see $(pwd)/out-coupled/report.md"
