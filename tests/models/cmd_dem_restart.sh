#!/bin/sh
# elevsim dem --restart continues a run bit-identically: a run of 0.01 s, and a run stopped
# after 1700 steps (mid-way through a mass-rate insertion, a projectile ploughing through the
# particle cloud: contacts with history) and resumed from its restart file,
# print the same summary (time, steps, particles, contacts, energies to 6 digits, inserter
# counts; wall time and paths excepted), and the resumed run, into the interrupted run's prefix,
# continues its snapshot series and particle log to the uninterrupted run's files, byte for
# byte. Resuming an earlier restart into the finished series is refused (nothing changed);
# with --overwrite it is done. Usage: cmd_dem_restart.sh <elevsim> <work dir>
set -e
E=$1
W=$2
rm -rf "$W" && mkdir -p "$W"
cat > "$W/case.yaml" <<'YAML'
elevsim: dem-case-1
materials: [abs-particles, plexiglas]
run: {duration_s: 0.01, dt_fraction: 0.25, gravity: earth}
particles:
  - {position_m: [0.025, 0.025, 0.005], velocity_m_s: [0.1, 0, 3], radius_m: 0.003,
     material: abs-particles}
insert:
  - {type: box, lo_m: [0, 0, 0.01], hi_m: [0.05, 0.05, 0.05], count: 100,
     radius: {distribution: uniform, min_m: 0.0025, max_m: 0.003}, material: abs-particles}
  - {type: rectangle, corner_m: [0, 0, 0.08], edge1_m: [0.05, 0, 0], edge2_m: [0, 0.05, 0],
     mass_rate_kg_s: 0.5, radius: {radius_m: 0.003}, velocity_m_s: [0, 0, -1],
     velocity_spread_m_s: 0.1, material: abs-particles}
output: {prefix: out/run, restart_every_s: 0.002, snapshot_every_s: 0.001,
         log_particles: [1, 50], log_every_s: 0.0005, log_format: csv}
YAML
"$E" dem "$W/case.yaml" --output "$W/full/run" > "$W/full.txt"
"$E" dem "$W/case.yaml" --steps 1700 --output "$W/part/run" > /dev/null
# the rest of the full run's steps (a resumed run that ignored the restart would end early)
total=$(sed -n 's/^time_s .*(\([0-9]*\) steps.*/\1/p' "$W/full.txt")
cp "$W/part/run_restart.h5" "$W/mid_restart.h5"
"$E" dem "$W/case.yaml" --restart "$W/part/run_restart.h5" --out "$W/part/run" \
    --steps $((total - 1700)) > "$W/resumed.txt"
grep -v -e '^wall_s' -e '^output' "$W/full.txt" > "$W/a.txt"
grep -v -e '^wall_s' -e '^output' "$W/resumed.txt" > "$W/b.txt"
cat "$W/b.txt"
grep -q 'insert\[1\] .*placed [1-9]' "$W/b.txt"
! grep -q 'dissipated 0$' "$W/b.txt"
diff "$W/a.txt" "$W/b.txt" && echo "summaries identical"
# the resumed run continued the series under the same prefix: the XDMF, every snapshot and the
# particle log are the uninterrupted run's, byte for byte
cmp "$W/full/run.xdmf" "$W/part/run.xdmf"
n=0
for f in "$W"/full/run_0*.h5; do cmp "$f" "$W/part/$(basename "$f")"; n=$((n + 1)); done
[ "$(ls "$W"/part/run_0*.h5 | wc -l)" = "$n" ] && [ "$n" -ge 10 ]
cmp "$W/full/run_particles.csv" "$W/part/run_particles.csv"
echo "series continued: $n snapshots and the particle log identical"
# resuming the mid-run restart into the finished series is refused and leaves it as it was
cp "$W/part/run.xdmf" "$W/finished.xdmf"
if "$E" dem "$W/case.yaml" --restart "$W/mid_restart.h5" --out "$W/part/run" \
       --steps 10 > /dev/null 2> "$W/refused.txt"; then
    echo "FAIL: resuming into a finished series was accepted"; exit 1
fi
grep -q "finished run's series" "$W/refused.txt" && cat "$W/refused.txt"
cmp "$W/finished.xdmf" "$W/part/run.xdmf"
# ... and done with --overwrite, to the same end, gives the same series again
"$E" dem "$W/case.yaml" --restart "$W/mid_restart.h5" --out "$W/part/run" --overwrite \
    --steps $((total - 1700)) > /dev/null
cmp "$W/full/run.xdmf" "$W/part/run.xdmf"
cmp "$W/full/run_particles.csv" "$W/part/run_particles.csv"
echo "refused without --overwrite, the same series with it"
