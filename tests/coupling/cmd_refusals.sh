#!/bin/sh
# elevsim dem / run refuse settings that would never advance or would run past the request:
# each case below exits with status 1, prints a message naming the file and line (or the
# option) and the cause, and writes nothing.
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
expect "elevsim run: --exchange-every 2000: 2000 steps of dt = " \
    "$E" run "$EX/validation-default.yaml" --exchange-every 2000 --duration 0.01 --no-plots \
    --quiet --out "$W/out/run"
exit $fail
