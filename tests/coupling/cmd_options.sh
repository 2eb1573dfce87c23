#!/bin/sh
# elevsim run / fill / dem (and sweep discharge) refuse a bad command line before any work: each case below must exit with
# status 2, print a message naming the subcommand, the option and the text, and write nothing.
# (a lax reader would take "--duration abc" as 0, i.e. the case's own duration, and "1e-3x" as 1e-3.)
# Usage: cmd_options.sh <elevsim> <source dir> <work dir>
E=$1
CASE=$2/examples/validation-default.yaml
W=$3
rm -rf "$W" && mkdir -p "$W"
fail=0
# expect SUBCOMMAND 'EXPECTED MESSAGE' ARGS...
expect() {
    sub=$1 msg=$2
    shift 2
    "$E" "$sub" "$@" --no-plots --quiet --out "$W/out" > "$W/stdout" 2> "$W/stderr"
    rc=$?
    if [ $rc -ne 2 ] || ! grep -qF -- "$msg" "$W/stderr" || ls "$W"/out* > /dev/null 2>&1; then
        echo "FAIL: elevsim $sub $*: exit $rc (want 2), stderr:"; head -3 "$W/stderr"
        fail=1
    else
        echo "ok: elevsim $sub $*: $(head -1 "$W/stderr")"
    fi
}
expect run "elevsim run: --duration 'abc': not a number" "$CASE" --duration abc
expect run "elevsim run: --duration '1e-3x': not a number" "$CASE" --duration 1e-3x
expect run "elevsim run: --duration -1: outside" "$CASE" --duration -1
expect run "elevsim run: --frequency 'nan': not a number" "$CASE" --frequency nan
expect run "elevsim run: --speed 'inf': not a number" "$CASE" --speed inf
expect run "elevsim run: --exchange-every 2.5: not a whole number" "$CASE" --exchange-every 2.5
expect run "elevsim run: --takeup-force 0: outside" "$CASE" --takeup-force 0
expect run "elevsim run: unknown option '--durationn'" "$CASE" --durationn 1
# the current names are read as strictly as the deprecated ones
expect run "elevsim run: --duration-s '1e-3x': not a number" "$CASE" --duration-s 1e-3x
expect run "elevsim run: --frequency-Hz 'nan': not a number" "$CASE" --frequency-Hz nan
expect run "elevsim run: --takeup-force-N 0: outside" "$CASE" --takeup-force-N 0
expect run "elevsim run: --settle-s -1: outside" "$CASE" --settle-s -1
expect run "elevsim run: --threads 1.5: not a whole number" "$CASE" --threads 1.5
expect run "elevsim run: one case file, not 'other.yaml' too" "$CASE" other.yaml
expect run "elevsim run: no case file given" --duration 1
expect fill "elevsim fill: --zone TO_M 'x': not a number" "$CASE" --zone 0.1 x
expect fill "elevsim fill: --observe-every 0: outside" "$CASE" --observe-every 0
expect fill "elevsim fill: --bulk-density '1068kg': not a number" "$CASE" --bulk-density 1068kg
# elevsim dem names the option and the text too
for a in "--steps 1e3|elevsim dem: --steps '1e3': not a whole number in [0, 1000000000000]" \
         "--threads 0|elevsim dem: --threads '0': not a whole number in [1, 256]" \
         "--stpes 10|elevsim dem: unknown option '--stpes'" "other.yaml|elevsim dem: one case file, not 'other.yaml' too" \
         "--steps|elevsim dem: option '--steps' needs a value" \
         "-o|elevsim dem: option '-o' needs a value" "--out|elevsim dem: option '--out' needs a value" \
         "--output|elevsim dem: option '--output' needs a value" \
         "--duration-s|elevsim dem: option '--duration-s' needs a value" \
         "--duration-s 1e-3x|elevsim dem: --duration-s '1e-3x': not a time >= 0" \
         "--duration-s -1|elevsim dem: --duration-s '-1': not a time >= 0" \
         "--output $W/o --steps x|elevsim dem: --output is deprecated, use --out"; do
    msg=${a#*|}
    "$E" dem "$2/examples/dem-box-fill.yaml" ${a%%|*} > /dev/null 2> "$W/stderr"
    rc=$?
    if [ $rc -ne 2 ] || ! grep -qF -- "$msg" "$W/stderr"; then
        echo "FAIL: elevsim dem ${a%%|*}: exit $rc (want 2), stderr:"; head -2 "$W/stderr"; fail=1
    else
        echo "ok: elevsim dem ${a%%|*}: $(head -1 "$W/stderr")"
    fi
done
# a value missing at the end of the line
"$E" run "$CASE" --duration > /dev/null 2> "$W/stderr"
rc=$?
if [ $rc -ne 2 ] || ! grep -qF "elevsim run: option '--duration' needs a value" "$W/stderr"; then
    echo "FAIL: elevsim run CASE --duration: exit $rc"; fail=1
else
    echo "ok: elevsim run CASE --duration: $(head -1 "$W/stderr")"
fi
# the discharge sweep's numbers, read the same way
"$E" sweep discharge --settle-s 0.5s --out "$W/sweep" > /dev/null 2> "$W/stderr"
rc=$?
if [ $rc -ne 2 ] || ! grep -qF "elevsim sweep discharge: --settle-s '0.5s': not a number" "$W/stderr" ||
    [ -e "$W/sweep" ]; then
    echo "FAIL: elevsim sweep discharge --settle-s 0.5s: exit $rc"; fail=1
else
    echo "ok: elevsim sweep discharge --settle-s 0.5s: $(head -1 "$W/stderr")"
fi
# --no-snapshots: the run writes its series and summary and no particle or geometry snapshot
# (the case's output.snapshot_every_s is 0.1 s: two would be due in 0.12 s)
mkdir -p "$W/ns"
"$E" run "$CASE" --duration-s 0.12 --no-snapshots --no-plots --quiet --threads 1 -o "$W/ns/x" \
    > "$W/ns.txt" 2>&1
rc=$?
if [ $rc -ne 0 ] || [ ! -e "$W/ns/x_series.csv" ] || ls "$W"/ns/x_*.h5 "$W"/ns/*.xdmf > /dev/null 2>&1 ||
    grep -q "snapshots" "$W/ns.txt"; then
    echo "FAIL: elevsim run --no-snapshots: exit $rc, files: $(ls "$W/ns")"; fail=1
else
    echo "ok: elevsim run --no-snapshots: $(ls "$W/ns" | tr '\n' ' ')"
fi
exit $fail
