#!/bin/sh
# elevsim dem / run refuse settings that would never advance or would run past the request,
# and restart files that cannot be read or written: each case below exits with status 1,
# prints a message naming the file and line (or the option) and the cause, prints no summary
# and writes nothing (no _summary.txt, _summary.json or _series.csv). A case file whose name needs JSON escaping gives a valid summary.
# Usage: cmd_refusals.sh <elevsim> <source dir> <work dir>
E=$1
EX=$2/examples
W=$3
rm -rf "$W" && mkdir -p "$W/case"
fail=0
# expect 'EXPECTED MESSAGE' SUBCOMMAND ARGS...
expect() {
    msg=$1
    shift
    "$@" > "$W/stdout" 2> "$W/stderr"
    rc=$?
    if [ $rc -ne 1 ] || ! grep -qF -- "$msg" "$W/stderr" || [ -n "$(ls -A "$W/out" 2>/dev/null)" ] ||
        [ -s "$W/stdout" ]; then
        echo "FAIL: $*: exit $rc (want 1), stderr:"; head -3 "$W/stderr"; ls "$W/out" 2>/dev/null
        fail=1
    else
        echo "ok: $*: $(head -1 "$W/stderr")"
    fi
    if [ -e "$W/out" ] && [ -n "$NO_OUT_DIR" ]; then
        echo "FAIL: $*: made $W/out"; fail=1
    fi
    rm -rf "$W/out"
}
# a DEM case whose outputs go to $W/out, with one interval replaced
dem_case() { # key value
    sed -e "s|prefix: ../out/dem-box-fill.*|prefix: ../out/box|" \
        -e "s|^\(  $1:\).*|\1 $2|" "$EX/dem-box-fill.yaml" > "$W/case/box.yaml"
}
for k in snapshot_every_s restart_every_s part_loads_every_s log_every_s; do
    dem_case $k 1e-300
    line=$(grep -n "^  $k:" "$W/case/box.yaml" | cut -d: -f1)
    expect "$W/case/box.yaml:$line: output.$k = 1e-300 s: shorter than the time step" \
        "$E" dem "$W/case/box.yaml" --steps 10
done
# the coupled run: the same interval check, and an exchange interval longer than the run
sed -e "s|prefix: ../out/validation-default|prefix: ../out/v|" \
    -e "s|^\(  snapshot_every_s:\).*|\1 1e-300|" "$EX/validation-default.dem.yaml" \
    > "$W/case/validation-default.dem.yaml"
cp "$EX/validation-default.yaml" "$W/case/v.yaml"
line=$(grep -n "^  snapshot_every_s:" "$W/case/validation-default.dem.yaml" | cut -d: -f1)
expect "$W/case/validation-default.dem.yaml:$line: output.snapshot_every_s = 1e-300 s: shorter than the time step" \
    "$E" run "$W/case/v.yaml" --no-plots --quiet --out "$W/out/run"
# the duration under its current name and its deprecated one, the prefix as -o and --out
expect "elevsim run: --exchange-every 2000: 2000 steps of dt = " \
    "$E" run "$EX/validation-default.yaml" --exchange-every 2000 --duration-s 0.01 --no-plots \
    --quiet -o "$W/out/run"
expect "elevsim run: --exchange-every 2000: 2000 steps of dt = " \
    "$E" run "$EX/validation-default.yaml" --exchange-every 2000 --duration 0.01 --no-plots \
    --quiet --out "$W/out/run"
# an inserter whose region lies inside a part (below the floor plane): none placed, refused
sed -e "s|prefix: ../out/dem-box-fill.*|prefix: ../out/box|" -e 's|lo_m: \[0, 0, 0.01\]|lo_m: [0, 0, -0.045]|' \
    -e 's|hi_m: \[0.1, 0.1, 0.20\]|hi_m: [0.1, 0.1, -0.005]|' -e 's|count: 2000|count: 200|' \
    "$EX/dem-box-fill.yaml" > "$W/case/box.yaml"
line=$(grep -n "^  - name: cloud" "$W/case/box.yaml" | cut -d: -f1)
NO_OUT_DIR=1
expect "$W/case/box.yaml:$line: insert[0] 'cloud': placed none of its 200 particles" \
    "$E" dem "$W/case/box.yaml" --steps 10
NO_OUT_DIR=''
# gravity 1e8 g: the spheres sink into the floor; the run stops at run.max_overlap_R (its
# outputs so far stay, for a look at what happened)
sed -e "s|prefix: ../out/dem-box-fill.*|prefix: ../out/box|" -e 's|gravity: earth|gravity_m_s2: [0, 0, -1e9]|' \
    "$EX/dem-box-fill.yaml" > "$W/case/box.yaml"
"$E" dem "$W/case/box.yaml" > "$W/stdout" 2> "$W/stderr"
rc=$?
if [ $rc -ne 1 ] || ! grep -qF "of its radius inside part 0" "$W/stderr" ||
    ! grep -qF "beyond run.max_overlap_R = 0.5 (the default)" "$W/stderr" || [ -s "$W/stdout" ]; then
    echo "FAIL: gravity 1e9: exit $rc (want 1)"; tail -2 "$W/stderr"; fail=1
else
    echo "ok: gravity 1e9: $(tail -1 "$W/stderr")"
fi
rm -rf "$W/out"
# elevsim dem with a restart file that cannot be read: no output directory made
dem_case snapshot_every_s 0.025
NO_OUT_DIR=1
expect "elevsim dem: --restart $W/none.h5:" "$E" dem "$W/case/box.yaml" --steps 10 --restart "$W/none.h5"
NO_OUT_DIR=
# restart files: missing, not HDF5, an unwritable --save-restart
echo "not HDF5" > "$W/junk.h5"
for opt in "--restart $W/none.h5|none.h5: cannot be opened" "--restart $W/junk.h5|junk.h5: not an HDF5 file" \
           "--save-restart $W/no-dir/r.h5|no-dir/r.h5"; do
    expect "${opt#*|}" "$E" run "$EX/validation-default.yaml" --duration-s 0.003 --no-plots --quiet \
        -o "$W/out/run" ${opt%%|*}
done
# a case named c"q.yaml: the summary's "case" string is escaped; the text summary is the one
# printed; no temporary left behind
cp "$EX/validation-default.yaml" "$W/case/c\"q.yaml"
cp "$EX/validation-default.dem.yaml" "$W/case/"
mkdir -p "$W/q"
if "$E" run "$W/case/c\"q.yaml" --duration 0.003 --no-plots --quiet --out "$W/q/r" > "$W/stdout" \
        2> "$W/stderr" && grep -qF '"case": "c\"q"' "$W/q/r_summary.json" &&
    ! ls "$W/q" | grep -q '\.tmp$' && [ -s "$W/q/r_series.csv" ] &&
    grep -v '^   outputs:' "$W/stdout" | cmp -s - "$W/q/r_summary.txt"; then
    echo "ok: case c\"q.yaml: $(grep '"case"' "$W/q/r_summary.json")"
else
    echo "FAIL: case c\"q.yaml:"; head -3 "$W/stderr"; grep '"case"' "$W/q/r_summary.json"; ls "$W/q"
    fail=1
fi
exit $fail
