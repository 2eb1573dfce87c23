#!/bin/sh
# A coupled run stops when a contact gets deeper than the DEM case's run.max_overlap_R: the
# default run's deepest contacts are about 0.1 R (its summary); with the limit at 0.02 R it
# exits 1 naming the spheres or the part, the time and the limit, and prints and leaves no
# summary. Usage: overlap_stop.sh <elevsim> <source dir> <work dir>
set -e
E=$1
S=$2
W=$3
rm -rf "$W" && mkdir -p "$W"
sed -e 's|^  seed: 1|  seed: 1\n  max_overlap_R: 0.02|' "$S/examples/validation-default.dem.yaml" > "$W/tight.dem.yaml"
grep -q "max_overlap_R: 0.02" "$W/tight.dem.yaml"
sed -e "s|^dem_case: .*|dem_case: tight.dem.yaml|" \
    -e "s|^machine: .*|machine: validation-elevator|" "$S/examples/validation-default.yaml" > "$W/tight.yaml"
if OMP_NUM_THREADS=1 "$E" run "$W/tight.yaml" --out "$W/out/run" > "$W/stdout.txt" 2> "$W/stderr.txt"; then
    echo "FAIL: the run finished with contacts beyond the limit"; exit 1
fi
grep -E "beyond 0.02 \(run.max_overlap_R|max_overlap_R = 0.02" "$W/stderr.txt"
grep -q "the run stops" "$W/stderr.txt"
if [ -e "$W/out/run_summary.json" ]; then echo "FAIL: a summary was left"; exit 1; fi
if grep -q "deepest contacts" "$W/stdout.txt"; then echo "FAIL: a summary was printed"; exit 1; fi
echo "stopped at the limit, no summary"
