#!/bin/sh
# A coupled run stops when the integration creates energy (run.max_energy_gain): the book's
# paint-test case without the belt as a DEM surface traps spheres in the wedge between a
# bucket's flat plate and the boot drum, where they rattle pinched to ~1 R and their contacts
# burn about ten times what the energy balance allows (docs/analyses.md, Wear). The run exits 1
# naming the gain, the dissipation and the key, and prints and leaves no summary; the same case
# with the belt surface (as examples/ has it) does not stop on it.
# Usage: energy_gain_stop.sh <elevsim> <source dir> <work dir>
set -e
E=$1
S=$2
W=$3
rm -rf "$W" && mkdir -p "$W"
cp "$S/examples/wear-scooping-1.97.dem.yaml" "$W/"
sed -e 's|^belt_legs_in_dem: true|belt_legs_in_dem: false|' \
    -e 's|^machine: .*|machine: validation-elevator|' "$S/examples/wear-scooping-1.97.yaml" > "$W/nobelt.yaml"
grep -q "^belt_legs_in_dem: false" "$W/nobelt.yaml"
if OMP_NUM_THREADS=1 "$E" run "$W/nobelt.yaml" --settle-s 0.3 --duration-s 1.0 --quiet \
       --out "$W/out/run" > "$W/stdout.txt" 2> "$W/stderr.txt"; then
    echo "FAIL: the run finished though its contacts burnt more than the balance allows"; exit 1
fi
cat "$W/stderr.txt"
grep -q "beyond run.max_energy_gain = 3" "$W/stderr.txt"
grep -q "the integration creates energy" "$W/stderr.txt"
if [ -e "$W/out/run_summary.json" ]; then echo "FAIL: a summary was left"; exit 1; fi
if grep -q "energy audit" "$W/stdout.txt"; then echo "FAIL: a summary was printed"; exit 1; fi
echo "stopped on the energy gain, no summary"
