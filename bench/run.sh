#!/bin/bash
# boot-fill throughput benchmark: elevsim against LIGGGHTS and LAMMPS on the same settled bed,
# the same machine, in one go. Prints particle-steps per second and the ratios.
#
# usage: bench/run.sh [reps] [nsteps] [configs...]
#   reps     repetitions of each configuration (default 3)
#   nsteps   timed steps per run (default 20000; use e.g. 2000 for a quick look)
#   configs  subset of: elevsim1 elevsim2 liggghts1 lammps1 (default: these four) and the
#            distributed ones: mpi2 (elevsim on 2 MPI ranks, 1 thread each), liggghts2, lammps2
#            (the peers on 2 MPI processes)
# Runs are interleaved (round 1 of every configuration, then round 2, ...). Before each run the
# script waits (up to QUIET_MAX s) until the machine is >= 95 % idle over 2 s, and it records the
# CPU time other processes used during the run, so that a contaminated run can be spotted.
#
# Environment:
#   ELEVSIM_BENCH_DATA  settled bed (LAMMPS data file); default $WORK/settled.data. If it does
#                       not exist, the settle stage runs
#                       first (elevsim inserts 20 000 spheres and settles 0.45 s; slow: ~10 min
#                       on 2 threads) and writes $WORK/settled.data.
#   WORK                scratch directory for logs (default /tmp/elevsim_bench)
#   BUILD               elevsim build directory (default <repo>/build-bench-run; configured and
#                       built here with the project's default RelWithDebInfo = -O2 flags)
#   BUILD_MPI           the build with -DELEVSIM_MPI=ON for mpi2 (default <repo>/build-bench-mpi)
#   CMAKE_ARGS          extra cmake arguments (e.g. -DELEVSIM_NATIVE=ON, a reported option only)
#   QUIET_MAX           longest wait for an idle machine before a run [s] (default 300)
#   NICE                scheduling priority of every timed run (default -15 when run as root,
#                       else 0), applied alike to all four configurations: each run starts in a
#                       session of its own (setsid), whose autogroup gets this nice value (with
#                       kernel.sched_autogroup_enabled = 1 a plain `nice` only ranks processes
#                       within one session), and the process itself is niced too. On a machine
#                       that others keep busy this keeps the timed processes on the CPUs.
# The peer codes come from Debian (packages liggghts, lammps, openmpi-bin); they are installed
# with apt-get when missing.
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/.." && pwd)
WORK=${WORK:-/tmp/elevsim_bench}
BUILD=${BUILD:-$REPO/build-bench-run}
BUILD_MPI=${BUILD_MPI:-$REPO/build-bench-mpi}
DATA=${ELEVSIM_BENCH_DATA:-$WORK/settled.data}
QUIET_MAX=${QUIET_MAX:-300}
REPS=${1:-3}
NSTEPS=${2:-20000}
shift 2 2>/dev/null
CONFIGS=${*:-elevsim1 elevsim2 liggghts1 lammps1}
HZ=$(getconf CLK_TCK)
NICE=${NICE:-$([ "$(id -u)" = 0 ] && echo -15 || echo 0)}

# ---- peer codes ----
need=()
command -v liggghts >/dev/null || need+=(liggghts)
command -v lmp >/dev/null || need+=(lammps)
if [ ${#need[@]} -gt 0 ]; then
  echo "installing ${need[*]} (apt-get)"
  SUDO=; [ "$(id -u)" != 0 ] && SUDO=sudo
  $SUDO apt-get update -qq && $SUDO apt-get install -y -qq "${need[@]}" || {
    echo "run.sh: could not install ${need[*]}" >&2; exit 1; }
fi

# ---- elevsim ----
cmake -S "$REPO" -B "$BUILD" ${CMAKE_ARGS:-} >/dev/null || { echo "run.sh: cmake failed" >&2; exit 1; }
cmake --build "$BUILD" --target boot_fill -j2 >/dev/null || {
  echo "run.sh: building boot_fill failed" >&2; exit 1; }
BOOT="$BUILD/bench/boot_fill"
MPIRUN="mpirun --allow-run-as-root --oversubscribe --bind-to none -np 2"
case " $CONFIGS " in *" mpi2 "*)
  command -v mpirun >/dev/null || { echo "run.sh: mpi2 needs Open MPI (apt-get install libopenmpi-dev openmpi-bin)" >&2; exit 1; }
  cmake -S "$REPO" -B "$BUILD_MPI" -DELEVSIM_MPI=ON ${CMAKE_ARGS:-} >/dev/null &&
    cmake --build "$BUILD_MPI" --target boot_fill -j2 >/dev/null || {
      echo "run.sh: building boot_fill with MPI failed" >&2; exit 1; };;
esac
BOOT_MPI="$BUILD_MPI/bench/boot_fill"

mkdir -p "$WORK"
cd "$WORK" || exit 1
if [ ! -f "$DATA" ]; then
  echo "settled bed $DATA not found: settling one with elevsim (slow)"
  DATA="$WORK/settled.data"
  [ -f "$DATA" ] || "$BOOT" --settle "$DATA" --threads 2 | tee settle.log || exit 1
fi

# run "$@" at priority $NICE in a session (autogroup) of its own, and wait for it
prio() {
  setsid -w bash -c 'echo "$1" > /proc/self/autogroup 2>/dev/null; n=$1; shift; exec nice -n "$n" "$@"' _ "$NICE" "$@"
}
busy() { awk '/^cpu /{print $2+$3+$4+$7+$8+$9}' /proc/stat; }
idle_frac() {
  local a b; a=($(awk '/^cpu /{print $2+$3+$4+$5+$6+$7+$8+$9, $5+$6}' /proc/stat)); sleep 2
  b=($(awk '/^cpu /{print $2+$3+$4+$5+$6+$7+$8+$9, $5+$6}' /proc/stat))
  echo "${a[0]} ${a[1]} ${b[0]} ${b[1]}" | awk '{print ($4-$2)/($3-$1)}'; }

{ echo "# $(date -u) $(uname -r)"; lscpu | grep -E "Model name|^CPU\(s\)|Thread|MHz"; } > machine.txt
: > results.txt
for rep in $(seq 1 "$REPS"); do
  for cfg in $CONFIGS; do
    case $cfg in
      elevsim1) cmd="$BOOT --data $DATA --steps $NSTEPS --threads 1";;
      elevsim2) cmd="$BOOT --data $DATA --steps $NSTEPS --threads 2";;
      liggghts1) cmd="liggghts -in $HERE/in.bench.liggghts -var data $DATA -var nsteps $NSTEPS";;
      lammps1) cmd="lmp -in $HERE/in.bench.lammps -var data $DATA -var nsteps $NSTEPS";;
      mpi2) cmd="$MPIRUN $BOOT_MPI --data $DATA --steps $NSTEPS --threads 1";;
      liggghts2) cmd="$MPIRUN liggghts -in $HERE/in.bench.liggghts -var data $DATA -var nsteps $NSTEPS";;
      lammps2) cmd="$MPIRUN lmp -in $HERE/in.bench.lammps -var data $DATA -var nsteps $NSTEPS";;
      *) echo "unknown configuration $cfg" >&2; exit 1;;
    esac
    log=log.$cfg.$rep
    waited=0
    while [ "$(idle_frac | awk '{print ($1 >= 0.95)}')" != 1 ] && [ $waited -lt "$QUIET_MAX" ]; do
      waited=$((waited + 2)); done
    b0=$(busy)
    case $cfg in
      elevsim*|mpi2) prio /usr/bin/time -f "%e %U %S" -o $log.time $cmd > $log 2>&1;;
      *) prio /usr/bin/time -f "%e %U %S" -o $log.time $cmd -log $log > $log.screen 2>&1;;
    esac
    rc=$?
    b1=$(busy)
    read -r wall usr sys < $log.time
    case $cfg in
      elevsim*|mpi2) loop=$(sed -n 's/^RESULT.* loop_s=\([0-9.]*\).*/\1/p' $log);;
      *) loop=$(grep "^Loop time" $log | sed -n 2p | awk '{print $4}');;
    esac
    other=$(echo "$b0 $b1 $HZ $usr $sys" | awk '{o=($2-$1)/$3-($4+$5); if(o<0)o=0; printf "%.1f", o}')
    echo "$cfg rep=$rep rc=$rc nsteps=$NSTEPS loop_s=${loop:-NA} process_wall_s=$wall process_cpu_s=$(echo "$usr $sys" | awk '{print $1 + $2}') other_cpu_s=$other waited_s=$waited nice=$NICE" | tee -a results.txt
  done
done

# ---- summary: particle-steps/s at the min and median loop time, and the ratios ----
echo
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) CPUs; N = 20000 particles, $NSTEPS steps"
awk -v N=20000 -v S="$NSTEPS" '
  { split($1, a, " "); cfg = $1
    for (k = 2; k <= NF; k++) if ($k ~ /^loop_s=/) { v = substr($k, 8); if (v != "NA") t[cfg] = t[cfg] " " v } }
  END {
    for (c in t) {
      n = split(substr(t[c], 2), x, " ")
      for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (x[j] < x[i]) { y = x[i]; x[i] = x[j]; x[j] = y }
      med = (n % 2) ? x[(n + 1) / 2] : 0.5 * (x[n / 2] + x[n / 2 + 1])
      mn[c] = x[1]; md[c] = med
      printf "%-10s runs %d  loop min %8.2f s  median %8.2f s  particle-steps/s min-time %.3e  median %.3e\n",
             c, n, x[1], med, N * S / x[1], N * S / med
    }
    print ""
    if (("elevsim1" in mn) && ("liggghts1" in mn))
      printf "elevsim 1 thread / LIGGGHTS 1 proc: %.2fx (min vs min), %.2fx (median vs median); target >= 2\n", mn["liggghts1"] / mn["elevsim1"], md["liggghts1"] / md["elevsim1"]
    if (("elevsim1" in mn) && ("lammps1" in mn))
      printf "elevsim 1 thread / LAMMPS 1 proc:   %.2fx (min vs min), %.2fx (median vs median); target >= 1.3\n", mn["lammps1"] / mn["elevsim1"], md["lammps1"] / md["elevsim1"]
    if (("elevsim1" in mn) && ("elevsim2" in mn))
      printf "elevsim 2 threads / 1 thread:       %.2fx (min vs min), %.2fx (median vs median); target >= 1.8\n", mn["elevsim1"] / mn["elevsim2"], md["elevsim1"] / md["elevsim2"]
    if (("mpi2" in mn) && ("liggghts2" in mn))
      printf "elevsim 2 ranks / LIGGGHTS 2 procs: %.2fx (min vs min), %.2fx (median vs median)\n", mn["liggghts2"] / mn["mpi2"], md["liggghts2"] / md["mpi2"]
    if (("mpi2" in mn) && ("lammps2" in mn))
      printf "elevsim 2 ranks / LAMMPS 2 procs:   %.2fx (min vs min), %.2fx (median vs median)\n", mn["lammps2"] / mn["mpi2"], md["lammps2"] / md["mpi2"]
    if (("mpi2" in mn) && ("elevsim1" in mn))
      printf "elevsim 2 ranks / 1 rank:           %.2fx (min vs min), %.2fx (median vs median); target >= 1.85\n", mn["elevsim1"] / mn["mpi2"], md["elevsim1"] / md["mpi2"]
  }' results.txt | tee summary.txt

# ---- same physics? bed statistics at the start and end of the timed part (first round) ----
echo
echo "bed statistics (round 1): contacts per particle Z, KE [J], mean z [m]"
for cfg in $CONFIGS; do
  log=log.$cfg.1
  [ -f $log ] || continue
  case $cfg in
    elevsim*|mpi2) sed -n 's/^\(start\|end\): .* pp_contacts \([0-9]*\) Z \([0-9.]*\) KE \([0-9.e+-]*\) J .* mean_z \([0-9.]*\) m .*/\1 Z \3 KE \4 mean_z \5 (pp contacts \2)/p' $log | sed "s/^/$cfg /";;
    *) awk -v c=$cfg '/^ *Step/{hdr=$0; next} /^Loop time/{n++} hdr ~ /Zpp/ && $1 ~ /^[0-9]+$/ && NF == 6 { printf "%s %s Z %s KE %s mean_z %s (step %s)\n", c, (n == 0 ? "start" : "end"), $6, $3, $5, $1 }' $log;;
  esac
done | tee -a summary.txt
