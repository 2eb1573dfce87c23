#!/bin/sh
# A coupled run killed with SIGKILL at 30 %, 60 % and 90 % of its duration and resumed from its
# last checkpoint (--resume) gives the uninterrupted run's outputs byte for byte: the series
# CSV, the particle and geometry snapshots (HDF5 and XDMF) and the summary (text and JSON, the
# wall and CPU times left out). The uninterrupted run checkpoints at the same interval (a
# checkpoint restarts the drive integrator's history, docs/command-line.md). Then SIGTERM: exit
# 143, a checkpoint and a valid partial summary. And a checkpoint of another case is refused
# with the key that differs, writing no summary.
# Usage: checkpoint_kill.sh <elevsim> <source dir> <work dir>
E=$1
C=$2/examples/validation-default.yaml
W=$3
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 1
fail=0
ARGS="--duration-s 0.3 --checkpoint-every-s 0.05 --no-plots --quiet --threads 1"
same() { # same A B: every output of run A equals run B's
    for f in "$1"/r*; do
        b=$2/$(basename "$f")
        case $f in
        *summary*) grep -v -E 'wall|cpu_s|CPU|simulated in|"case"|outputs:' "$f" > x1
                   grep -v -E 'wall|cpu_s|CPU|simulated in|"case"|outputs:' "$b" > x2
                   cmp -s x1 x2 || { echo "FAIL: $b differs from $f"; diff x1 x2 | head -5; fail=1; } ;;
        *checkpoint.h5|*paraview.py) ;;
        *) cmp -s "$f" "$b" || { echo "FAIL: $b differs from $f"; fail=1; } ;;
        esac
    done
}
mkdir A && "$E" run "$C" $ARGS -o A/r > A.txt 2>&1 || { echo "FAIL: reference run"; cat A.txt; exit 1; }
for k in 30 60 90; do
    mkdir K$k
    t=$(awk "BEGIN{print 0.3 * $k / 100}")
    ELEVSIM_TEST_KILL_AT_S=$t "$E" run "$C" $ARGS -o K$k/r > K$k.txt 2>&1
    rc=$?
    [ $rc -eq 137 ] || { echo "FAIL: kill at $t s: exit $rc (want 137)"; fail=1; }
    [ ! -e K$k/r_summary.json ] || { echo "FAIL: a killed run left a summary"; fail=1; }
    "$E" run "$C" $ARGS -o K$k/r --resume K$k/r_checkpoint.h5 > K$k.r.txt 2>&1 ||
        { echo "FAIL: resume after kill at $t s"; cat K$k.r.txt; fail=1; }
    same A K$k
    echo "killed at $t s ($k %), resumed: $(ls K$k | wc -l) files compared with the uninterrupted run's"
done
# SIGTERM: checkpoint, partial summary, status 143
mkdir T
"$E" run "$C" --duration-s 3 --checkpoint-every-s 0.05 --no-plots --quiet --threads 1 -o T/r > T.txt 2>&1 &
pid=$!
n=0
while [ ! -e T/r_checkpoint.h5 ] && [ $n -lt 600 ]; do sleep 0.1; n=$((n + 1)); done
kill -TERM $pid
wait $pid
rc=$?
[ $rc -eq 143 ] || { echo "FAIL: SIGTERM: exit $rc (want 143)"; fail=1; }
grep -q "stopped by signal 15" T.txt || { echo "FAIL: SIGTERM: no message"; cat T.txt; fail=1; }
python3 -c "import json,sys; json.load(open('T/r_summary.json'))" 2>/dev/null ||
    { echo "FAIL: SIGTERM: partial summary is not valid JSON"; fail=1; }
echo "SIGTERM: exit $rc, $(grep -o 'stopped by signal.*s;' T.txt)"
# another case's checkpoint: refused, naming the key
"$E" run "$C" $ARGS --exchange-every 7 -o X/r --resume A/r_checkpoint.h5 > X.txt 2>&1
rc=$?
[ $rc -eq 1 ] && grep -q "exchange_every" X.txt || { echo "FAIL: foreign checkpoint: exit $rc"; cat X.txt; fail=1; }
[ ! -e X/r_summary.json ] || { echo "FAIL: a refused resume wrote a summary"; fail=1; }
echo "foreign checkpoint: $(head -1 X.txt)"
[ $fail -eq 0 ] && echo "ok: killed runs resume to the uninterrupted outputs"
exit $fail
