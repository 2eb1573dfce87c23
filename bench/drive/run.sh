#!/bin/sh
# Drive-train benchmark (issues #3 and #4), one core. Usage: bench/drive/run.sh [build-dir]
# (default: build). Prints the load average first: on a shared machine CPU time is the figure,
# wall time includes other people's work.
#  1. `elevsim drive bench/drive/empty-10s.yaml` - the empty validation elevator, start-up
#     0 -> 50 Hz in 1 s, 9 s at 50 Hz, output every 0.1 s, no files - for 50, 100, 200, 400 belt
#     nodes: CPU (user) time of the whole command and x real time (10 s / CPU).
#  2. `drive_bench run` - the same run inside one process (no start-up, no machine parsing) with
#     the integrator's counters, for each linear solver at 200 nodes.
#  3. `drive_bench percall` - the coupled run's pattern: 4000 calls of 5e-5 s, loads on all 18
#     buckets changed every call: CPU per call.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-$here/../../build}" && pwd)
exe=$build/elevsim
bench=$build/bench/drive/drive_bench
[ -x "$exe" ] && [ -x "$bench" ] || { echo "build first: cmake --build $build --target elevsim drive_bench"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "uptime: $(uptime)"
printf '%6s %10s %10s %14s\n' nodes cpu_s wall_s x_real_time
for n in 50 100 200 400; do
  sed "s/belt_nodes: 200/belt_nodes: $n/" "$here/empty-10s.yaml" > "$tmp/case.yaml"
  ( cd "$tmp" && OMP_NUM_THREADS=1 /usr/bin/time -f '%U %e' -o "$tmp/time" "$exe" drive case.yaml > "$tmp/log" 2>&1 )
  read -r u e < "$tmp/time"
  printf '%6d %10.2f %10.2f %14.1f\n' "$n" "$u" "$e" "$(echo "10 / $u" | bc -l)"
done
for s in klu gmres-bandpre; do OMP_NUM_THREADS=1 "$bench" run --solver "$s"; done
for s in klu gmres-bandpre; do OMP_NUM_THREADS=1 "$bench" percall --solver "$s"; done
echo "uptime: $(uptime)"
