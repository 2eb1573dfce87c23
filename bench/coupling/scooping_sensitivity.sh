#!/bin/bash
# bench/coupling/scooping_sensitivity.sh: the scooping figure at 1.58 m/s against the assumed
# inputs of the shaped-boot case (docs/validation.md, "Scooping at 1.58 m/s against the assumed
# inputs"). Each variant is a copy of examples/validation-scooping-boot*.yaml with one input
# changed; it settles its own bed (0.6 s, machine parked), runs 0.3 s at 80 Hz from it and prints
# the first bucket passage's (0-0.14 s) extra input over the empty elevator (51.260 W at 80 Hz)
# and its digging resistance. About 3-5 min per variant on one core.
#   bench/coupling/scooping_sensitivity.sh [build-dir]        (OUT=dir keeps the runs)
set -e
B=$(cd "${1:-build}" && pwd)
EX=$(cd "$(dirname "$0")/../../examples" && pwd)
OUT=${OUT:-$(mktemp -d)}
variant() { # name, sed script for the DEM case, sed script for the coupled case
    local d=$OUT/$1
    mkdir -p "$d" && cd "$d"
    sed "$2" "$EX/validation-scooping-boot.dem.yaml" |
        sed 's|prefix: ../out/validation-scooping-boot|prefix: out/v|' > v.dem.yaml
    sed "s|dem_case: validation-scooping-boot.dem.yaml|dem_case: v.dem.yaml|; $3" \
        "$EX/validation-scooping-boot-1.58.yaml" > v.yaml
    "$B/elevsim" run v.yaml --settle-s 0.6 --save-restart settled.h5 --duration-s 0.001 \
        --no-plots --quiet --out s > settle.txt 2>&1
    "$B/elevsim" run v.yaml --restart settled.h5 --duration-s 0.3 --no-plots --quiet \
        --out r > run.txt 2>&1
    awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        $1 <= 0.1401 { p += $c["power_W"]; f += $c["boot_resistance_N"]; n++ }
        END { printf "%s: first passage extra %.2f W, digging resistance %.2f N\n", name,
              p / n - 51.260, f / n }' r_series.csv
}
variant base "" ""
variant mu_pw "s/static_friction: 0.54/static_friction: 0.70/; s/static_friction: 0.44/static_friction: 0.60/" ""
variant mu_pp "s/restitution: 0.49, static_friction: 0.40/restitution: 0.49, static_friction: 0.55/" ""
variant e_pp "s/restitution: 0.49/restitution: 0.30/" ""
variant clear6 "" "s/boot_clearance_m: 0.012/boot_clearance_m: 0.006/"
variant G30 "s/shear_modulus_Pa: 8.89e6/shear_modulus_Pa: 2.667e7/g; s/shear_modulus_Pa: 3.92e7/shear_modulus_Pa: 1.176e8/; s/shear_modulus_Pa: 8.26e6/shear_modulus_Pa: 2.478e7/" "s/G_scale: 0.01/G_scale: 0.03/"
