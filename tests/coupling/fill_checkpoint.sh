#!/bin/sh
# `elevsim fill` killed with SIGKILL at 30 % and 70 % of its duration and resumed from its last
# checkpoint (--resume) gives the uninterrupted run's filling outputs byte for byte (passes,
# force series, summary JSON: the observer's state travels in the checkpoint). The uninterrupted
# run checkpoints at the same interval (a checkpoint restarts the drive integrator's history).
# A checkpoint of `elevsim run` (no observer state) is refused, and so is a fill checkpoint
# given to `elevsim run`; neither writes outputs.
# Usage: fill_checkpoint.sh <elevsim> <source dir> <work dir>
E=$1
C=$2/examples/validation-default.yaml
W=$3
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 1
fail=0
# the zone around the feed chute: one bucket pass with content (0.05 kg) in 0.9 s, open at
# both kills
ARGS="--duration-s 0.9 --zone 0.1 0.6 --checkpoint-every-s 0.05 --no-plots --quiet --threads 1"
mkdir A && "$E" fill "$C" $ARGS -o A/f > A.txt 2>&1 || { echo "FAIL: reference run"; cat A.txt; exit 1; }
grep -q "1 bucket passes" A.txt || { echo "FAIL: the reference run has no pass"; cat A.txt; exit 1; }
for k in 30 70; do
    mkdir K$k
    t=$(awk "BEGIN{print 0.9 * $k / 100}")
    ELEVSIM_TEST_KILL_AT_S=$t "$E" fill "$C" $ARGS -o K$k/f > K$k.txt 2>&1
    rc=$?
    [ $rc -eq 137 ] || { echo "FAIL: kill at $t s: exit $rc (want 137)"; fail=1; }
    [ ! -e K$k/f_fill_summary.json ] || { echo "FAIL: a killed run left a summary"; fail=1; }
    "$E" fill "$C" $ARGS -o K$k/f --resume K$k/f_checkpoint.h5 > K$k.r.txt 2>&1 ||
        { echo "FAIL: resume after kill at $t s"; cat K$k.r.txt; fail=1; }
    n=0
    for f in A/f_fill_*; do
        cmp -s "$f" "K$k/$(basename "$f")" || { echo "FAIL: K$k/$(basename "$f") differs"; fail=1; }
        n=$((n + 1))
    done
    [ $n -ge 3 ] || { echo "FAIL: only $n fill outputs"; fail=1; }
    echo "killed at $t s ($k %), resumed: $n fill outputs equal to the uninterrupted run's"
done
# a run's checkpoint has no observer state; a fill checkpoint is no run's
RARGS="--duration-s 0.1 --checkpoint-every-s 0.05 --no-plots --quiet --threads 1"
mkdir R && "$E" run "$C" $RARGS -o R/r > R.txt 2>&1 || { echo "FAIL: run"; cat R.txt; fail=1; }
"$E" fill "$C" $RARGS -o X/f --resume R/r_checkpoint.h5 > X.txt 2>&1
rc=$?
[ $rc -eq 1 ] && grep -q "not written by elevsim fill" X.txt || { echo "FAIL: run checkpoint to fill: exit $rc"; cat X.txt; fail=1; }
[ ! -e X/f_fill_summary.json ] || { echo "FAIL: a refused resume wrote outputs"; fail=1; }
"$E" run "$C" $RARGS -o Y/r --resume A/f_checkpoint.h5 > Y.txt 2>&1
rc=$?
[ $rc -eq 1 ] || { echo "FAIL: fill checkpoint to run: exit $rc"; cat Y.txt; fail=1; }
[ ! -e Y/r_summary.json ] || { echo "FAIL: a refused resume wrote a summary"; fail=1; }
echo "refused: $(head -1 X.txt); $(head -1 Y.txt)"
exit $fail
