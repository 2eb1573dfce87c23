#!/bin/sh
# `elevsim fill --branch`: a checkpoint continued with the case's material values (dem/io.h,
# dem_io_restart_set_branch), for sensitivity studies from one steady state. Into the same case
# it gives the uninterrupted run's filling outputs byte for byte (as --resume does). Into a case
# whose sphere-bucket friction is 0.70 instead of 0.54: --resume is refused naming the pair, the
# key and both values, and writes nothing; --branch runs, names the change on stderr, and its
# outputs differ from the base run's after the branch time only. --resume with --branch: exit 2.
# The physics of a branch (sliding at the new mu g) is checked against the analytic solution in
# tests/dem/io/restart_branch.c.
# Usage: fill_branch.sh <elevsim> <source dir> <work dir>
E=$1
S=$2/examples
W=$3
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 1
fail=0
# the case next to its DEM file, and a copy whose sphere-bucket friction is 0.70
sed 's|prefix: .*|prefix: out/v|' "$S/validation-default.dem.yaml" > base.dem.yaml
sed 's|static_friction: 0.54, rolling_friction: 0.024|static_friction: 0.70, rolling_friction: 0.024|' \
    base.dem.yaml > mu.dem.yaml
cmp -s base.dem.yaml mu.dem.yaml && { echo "FAIL: the friction was not changed"; exit 1; }
sed 's|dem_case: .*|dem_case: base.dem.yaml|' "$S/validation-default.yaml" > base.yaml
sed 's|dem_case: .*|dem_case: mu.dem.yaml|' "$S/validation-default.yaml" > mu.yaml
ARGS="--duration-s 0.3 --zone 0.1 0.6 --checkpoint-every-s 0.15 --no-plots --quiet --threads 1"
mkdir A B M R
"$E" fill base.yaml $ARGS -o A/f > A.txt 2>&1 || { echo "FAIL: base run"; cat A.txt; exit 1; }
cp A/f_checkpoint.h5 ck.h5
# the checkpoint at 0.3 s is the end's; the one at 0.15 s is what a branch starts from
ELEVSIM_TEST_KILL_AT_S=0.16 "$E" fill base.yaml $ARGS -o K > K.txt 2>&1
[ -e K_checkpoint.h5 ] || { echo "FAIL: no checkpoint at 0.15 s"; cat K.txt; exit 1; }
"$E" fill base.yaml $ARGS -o B/f --branch K_checkpoint.h5 > B.txt 2> B.err ||
    { echo "FAIL: branch into the same case"; cat B.err; fail=1; }
grep -q "a plain resume" B.err || { echo "FAIL: the same case's branch names no change"; cat B.err; fail=1; }
for f in A/f_fill_*; do
    cmp -s "$f" "B/$(basename "$f")" || { echo "FAIL: B/$(basename "$f") differs"; fail=1; }
done
"$E" fill mu.yaml $ARGS -o R/f --resume K_checkpoint.h5 > R.txt 2>&1
rc=$?
[ $rc -eq 1 ] && grep -q "'abs-particles'-'abs-printed': mu_s = 0.54000000000000004 in the restart, 0.69999999999999996 in the case" R.txt ||
    { echo "FAIL: --resume into mu 0.70: exit $rc"; cat R.txt; fail=1; }
[ ! -e R/f_fill_summary.json ] || { echo "FAIL: a refused resume wrote outputs"; fail=1; }
"$E" fill mu.yaml $ARGS -o M/f --branch K_checkpoint.h5 > M.txt 2> M.err ||
    { echo "FAIL: branch into mu 0.70"; cat M.err; fail=1; }
grep -q "branch K_checkpoint.h5: interaction 'abs-particles'-'abs-printed': mu_s = 0.54000000000000004 in the restart, 0.69999999999999996 in the case" M.err ||
    { echo "FAIL: the branch does not name the change"; cat M.err; fail=1; }
cmp -s A/f_fill_series.csv M/f_fill_series.csv && { echo "FAIL: the branch changed nothing"; fail=1; }
# the series before the branch time are the base run's
awk -F, 'NR == 1 || $1 <= 0.15' A/f_fill_series.csv > a.csv
awk -F, 'NR == 1 || $1 <= 0.15' M/f_fill_series.csv > m.csv
cmp -s a.csv m.csv || { echo "FAIL: the branch's series differs before 0.15 s"; fail=1; }
"$E" fill mu.yaml $ARGS -o X --resume ck.h5 --branch ck.h5 > X.txt 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "one checkpoint to start from" X.txt || { echo "FAIL: --resume with --branch: exit $rc"; cat X.txt; fail=1; }
echo "branch into the same case: outputs equal to the run's; into mu 0.70: $(cut -c1-160 M.err)"
echo "refused resume: $(head -c 200 R.txt)"
exit $fail
