#!/bin/sh
# The command-line convention (docs/command-line.md), for every subcommand:
#   - `--help` prints the usage on stdout (starting "usage: elevsim <command>"), nothing on
#     stderr, exit 0; `--version` prints "elevsim X.Y.Z (git REV)" and the data directory on
#     stdout, exit 0;
#   - the old spellings of run (--duration, --frequency, --takeup-force, --settle) still work,
#     say which name replaces them, and give the same series as the new ones (-o, --duration-s,
#     --frequency-Hz, --takeup-force-N, --settle-s, --threads);
#   - drive's output.dir is relative to the case file, -o to the working directory;
#   - run writes the text summary it prints to <prefix>_summary.txt;
#   - sweep takes --frequencies-Hz (the older --frequencies with a deprecation message);
#   - `elevsim dem --duration-s` sets the end time on the DEM clock, so a run resumed from a
#     restart continues to a new end and prints the straight run's summary.
# Usage: cmd_convention.sh <elevsim> <source dir> <work dir>
E=$1 S=$2 W=$3
rm -rf "$W" && mkdir -p "$W"
fail=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }
for c in dem calibrate synth run drive sweep "sweep discharge" fill calibrate-material; do
    # shellcheck disable=SC2086
    $E $c --help > "$W/out" 2> "$W/err"
    rc=$?
    if [ $rc -eq 0 ] && [ ! -s "$W/err" ] && head -1 "$W/out" | grep -q "^usage: elevsim $c"; then
        ok "elevsim $c --help: stdout, exit 0"
    else
        bad "elevsim $c --help: exit $rc, stdout '$(head -1 "$W/out")', stderr '$(head -1 "$W/err")'"
    fi
    # shellcheck disable=SC2086
    $E $c --version > "$W/out" 2> "$W/err"
    rc=$?
    if [ $rc -eq 0 ] && [ ! -s "$W/err" ] &&
        head -1 "$W/out" | grep -Eq '^elevsim [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-z]' &&
        grep -q '^data: ' "$W/out"; then
        ok "elevsim $c --version: $(head -1 "$W/out")"
    else
        bad "elevsim $c --version: exit $rc, stdout '$(head -1 "$W/out")'"
    fi
done
"$E" --help > "$W/out" 2> "$W/err" && [ -s "$W/out" ] && [ ! -s "$W/err" ] && ok "elevsim --help" ||
    bad "elevsim --help"
"$E" > /dev/null 2>&1
[ $? -eq 2 ] && ok "elevsim without a command: exit 2" || bad "elevsim without a command"

# old and new spellings of run
CASE=$S/examples/validation-default.yaml
"$E" run "$CASE" --duration 0.004 --frequency 45 --takeup-force 900 --settle 0 --no-plots \
    --quiet --out "$W/old/run" > /dev/null 2> "$W/old.err"
rc=$?
n=$(grep -c "is deprecated, use" "$W/old.err")
if [ $rc -eq 0 ] && [ "$n" -eq 4 ] && grep -q -- "--duration is deprecated, use --duration-s" "$W/old.err"; then
    ok "run with the old spellings: exit 0, 4 deprecation messages"
else
    bad "run with the old spellings: exit $rc, $n deprecation messages"; cat "$W/old.err"
fi
"$E" run "$CASE" --duration-s 0.004 --frequency-Hz 45 --takeup-force-N 900 --settle-s 0 \
    --threads 1 --no-plots --quiet -o "$W/new/run" > "$W/new.out" 2> "$W/new.err"
rc=$?
if [ $rc -eq 0 ] && ! grep -q deprecated "$W/new.err"; then
    ok "run with the new spellings: exit 0, no deprecation message"
else
    bad "run with the new spellings: exit $rc"; cat "$W/new.err"
fi
if grep -v '^   outputs:' "$W/new.out" | cmp -s - "$W/new/run_summary.txt"; then
    ok "run writes the summary it prints to <prefix>_summary.txt"
else
    bad "run_summary.txt differs from the printed summary"
fi
if cmp -s "$W/old/run_series.csv" "$W/new/run_series.csv"; then
    ok "old and new spellings give the same run_series.csv"
else
    bad "old and new spellings differ"
fi

# sweep (its unit-suffixed options): --frequencies-Hz, the old --frequencies with
# its message, a frequency outside the converter's range refused with exit 2, both in --help
"$E" sweep --help > "$W/out" 2>&1
if grep -q -- "--frequencies-Hz" "$W/out" && grep -q -- "--mass-rate-t-h" "$W/out" &&
    grep -q -- "-o|--out" "$W/out"; then
    ok "sweep --help names --frequencies-Hz, --mass-rate-t-h, -o|--out"
else
    bad "sweep --help"; cat "$W/out"
fi
"$E" sweep --frequencies-Hz 40,50 --no-speeds --no-takeup -o "$W/sweep" > /dev/null 2> "$W/sweep.err"
rc=$?
"$E" sweep --frequencies 40,50 --no-speeds --no-takeup -o "$W/sweep" > /dev/null 2> "$W/sweep-old.err"
rc_old=$?
"$E" sweep --frequencies-Hz 40,500 --no-speeds --no-takeup -o "$W/sweep" > /dev/null 2> "$W/sweep-bad.err"
rc_bad=$?
if [ $rc -eq 0 ] && [ ! -s "$W/sweep.err" ] && [ $rc_old -eq 0 ] &&
    grep -q -- "--frequencies is deprecated, use --frequencies-Hz" "$W/sweep-old.err" &&
    [ $rc_bad -eq 2 ] && grep -q "500 Hz: outside the converter's range" "$W/sweep-bad.err"; then
    ok "sweep --frequencies-Hz; --frequencies deprecated; 500 Hz refused (exit 2)"
else
    bad "sweep frequencies: exit $rc / $rc_old / $rc_bad"; cat "$W/sweep.err" "$W/sweep-old.err" "$W/sweep-bad.err"
fi

# drive: output.dir in the case is relative to the case file, -o to the working directory
mkdir -p "$W/cases" "$W/cwd"
cp "$S/examples/drive-empty.yaml" "$W/cases/"
(cd "$W/cwd" && "$E" drive ../cases/drive-empty.yaml > /dev/null 2>&1 &&
    "$E" drive ../cases/drive-empty.yaml -o mine > /dev/null 2>&1)
if [ -e "$W/cases/out/drive-empty.csv" ] && [ -e "$W/cases/out/drive-empty_power.png" ] &&
    [ -e "$W/cwd/mine/drive-empty.csv" ] && [ ! -e "$W/cwd/out" ]; then
    ok "drive: output.dir relative to the case file, -o to the working directory, <name>_power.png"
else
    bad "drive output places"; find "$W/cases" "$W/cwd"
fi

# dem: --duration-s is an end time; a restart continues to it
cat > "$W/case.yaml" <<'YAML'
elevsim: dem-case-1
materials: [abs-particles, plexiglas]
run: {duration_s: 0.002, dt_fraction: 0.25, gravity: earth}
insert:
  - {type: box, lo_m: [0, 0, 0.01], hi_m: [0.05, 0.05, 0.05], count: 60,
     radius: {distribution: uniform, min_m: 0.0025, max_m: 0.003}, material: abs-particles}
output: {prefix: out/run, restart_every_s: 0.003}
YAML
"$E" dem "$W/case.yaml" --duration-s 0.006 -o "$W/full/run" > "$W/full.txt" 2> /dev/null &&
"$E" dem "$W/case.yaml" --duration-s 0.003 --out "$W/part/run" > /dev/null 2>&1 &&
"$E" dem "$W/case.yaml" --restart "$W/part/run_restart.h5" --duration-s 0.006 \
    -o "$W/resumed/run" > "$W/resumed.txt" 2> /dev/null
rc=$?
grep -v -e '^wall_s' -e '^output' "$W/full.txt" > "$W/a.txt"
grep -v -e '^wall_s' -e '^output' "$W/resumed.txt" > "$W/b.txt"
if [ $rc -eq 0 ] && grep -q '^time_s  *0.006' "$W/a.txt" && diff "$W/a.txt" "$W/b.txt" > /dev/null; then
    ok "dem --duration-s 0.006: a run resumed at 0.003 s continues to it, same summary"
else
    bad "dem --duration-s with --restart (exit $rc)"; diff "$W/a.txt" "$W/b.txt"; head -3 "$W/a.txt"
fi
exit $fail
