#!/bin/sh
# any elevator, not only the laboratory rig. A family of machines spanning drum radius
# 0.1-0.6 m, centres 1.6-40 m, 18-400 buckets and 0.5-4 m/s, each written as a machine file with
# no casing, no motor circuit and no gear ratio (all derived: the casing from the drums and
# buckets, the circuit from the nameplate, the ratio from the belt speed), must load, build its
# casing and run a short coupled case without a refusal.
# usage: machine_family.sh ELEVSIM WORKDIR
E=$1
W=$2
rm -rf "$W" && mkdir -p "$W" || exit 1
fail=0
# r [m], centres [m], buckets, belt speed [m/s]
for spec in "0.10 1.6 18 0.5" "0.10 40 400 0.5" "0.125 1.6 18 1.0" "0.30 12 60 2.5" \
            "0.60 1.6 18 4.0" "0.60 40 400 4.0" "0.40 20 120 3.0"; do
    set -- $spec
    r=$1 H=$2 n=$3 v=$4
    tag="r$r-H$H-n$n-v$v"
    # buckets scale with the drum, and fit their pitch; the belt is 50 mm wider than a bucket and
    # stiffer on long machines (a 1e6 N belt on 40 m centres and a 0.1 m drum sends the drive
    # train's take-up metres off at the start: a known limit, docs/machine-format.md)
    eval "$(awk -v r="$r" -v H="$H" -v n="$n" 'BEGIN {
        L = 2 * H + 2 * 3.14159265358979 * r; p = L / n;
        h = 0.35 * r; if (h > 0.6 * p) h = 0.6 * p;
        EA = 2.5e5 * H; if (EA < 1e6) EA = 1e6;
        printf "L=%.6f proj=%.4f h=%.4f w=%.4f bw=%.4f EA=%.4g",
               L, 0.4 * r, h, 0.7 * r, 0.7 * r + 0.05, EA }')"
    cat > "$W/$tag.machine.yaml" <<YAML
machine: family-$tag
gravity_m_s2: 9.81
drums: {radius_m: $r, head_height_m: $H, head_inertia_kg_m2: 2.0, boot_inertia_kg_m2: 2.0}
belt:
  material: EP rubber
  width_m: $bw
  thickness_m: 0.008
  mass_kg_m: 2.0
  EA_N: $EA
  retardation_s: 0.002
  length_m: $L
  drum_friction: 0.35
  wrap_deg: 180
buckets:
  count: $n
  mass_kg: 0.5
  shape: {width_m: $w, projection_m: $proj, height_m: $h, front_tilt_deg: 15, wall_m: 0.003}
takeup: {type: gravity, force_N: 6000, carriage_mass_kg: 100, travel_min_m: -0.2, travel_max_m: 0.2}
motor:
  poles: 4
  rated_power_W: 7500
  rated_speed_rpm: 1465
  rated_voltage_V: 400
  rated_frequency_Hz: 50
  rated_current_A: 14.6
  power_factor: 0.82
  efficiency: 0.904
  starting_current_ratio: 7.0
  inertia_kg_m2: 0.035
gearbox: {belt_speed_m_s: $v, efficiency: 0.95}
vfd: {f_min_Hz: 5, f_max_Hz: 60, V_rated_V: 400, f_rated_Hz: 50, boost_V: 0}
YAML
    cat > "$W/$tag.dem.yaml" <<YAML
elevsim: dem-case-1
materials:
  - {name: grain, poisson: 0.30, shear_modulus_Pa: 1.0e7, density_kg_m3: 1400}
  - {name: steel, poisson: 0.30, shear_modulus_Pa: 5.6e7, density_kg_m3: 7850}
  - {name: glass, poisson: 0.22, shear_modulus_Pa: 1.8e7, density_kg_m3: 2500}
interactions:
  - {materials: [grain, grain], restitution: 0.5, static_friction: 0.5, rolling_friction: 0.02}
  - {materials: [grain, steel], restitution: 0.5, static_friction: 0.35, rolling_friction: 0.02}
  - {materials: [grain, glass], restitution: 0.5, static_friction: 0.3, rolling_friction: 0.02}
run:
  duration_s: 0.004
  dt_fraction: 0.1
  max_impact_speed_m_s: 8
  seed: 1
  threads: 1
  domain: {lo_m: [-2, -1, -2], hi_m: [3, 1, $(awk -v H="$H" 'BEGIN { print H + 2 }')]}
insert:                # a few grains falling outside the casing: the run has particles
  - {name: stray, type: rectangle, corner_m: [-1.9, -0.05, 1.0], edge1_m: [0.1, 0, 0],
     edge2_m: [0, 0.1, 0], mass_rate_kg_s: 0.5, radius: {distribution: constant, radius_m: 0.005},
     velocity_m_s: [0, 0, 0], material: grain}
YAML
    cat > "$W/$tag.yaml" <<YAML
elevsim: coupled-case-1
dem_case: $tag.dem.yaml
machine: $tag.machine.yaml
drive: {frequency_Hz: 50, initial_speed_m_s: $v}
bucket: {material: steel}
casing: {walls_material: steel, covers_material: glass}
YAML
    if "$E" run "$W/$tag.yaml" --no-plots --quiet --out "$W/$tag" > "$W/$tag.txt" 2>&1; then
        # the belt runs at the machine's speed (within 5 %: slip and the start)
        got=$(sed -n 's/.*"belt_speed_m_s": \([-0-9.e+]*\).*/\1/p' "$W/${tag}_summary.json")
        if awk -v g="$got" -v v="$v" 'BEGIN { exit !(g > 0.95 * v && g < 1.05 * v) }'; then
            echo "ok: $tag: casing built, belt at $got m/s (machine $v m/s)"
        else
            echo "FAIL: $tag: belt at $got m/s, the machine's $v m/s"; fail=1
        fi
    else
        echo "FAIL: $tag:"; cat "$W/$tag.txt"; fail=1
    fi
done
exit $fail
