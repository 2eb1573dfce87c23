#!/bin/sh
# Closing the loop on a coupled recording: `elevsim synth --coupled` runs the coupled
# case examples/calibrate/coupled-direct-flow.yaml (DEM + drive train, 1.2 s of direct-flow
# feeding) with a tachometer gain of 1.02 the header does not declare; `elevsim calibrate`
# replays it with the recorded head-shaft torque as the known load and must find the sensor
# effect, hold 1.02 in the 95 % interval of sensor.speed_gain, bring the drum-speed residual to
# the noise level (RMSE after <= 1.2 x noise, before >= 10 x noise) and reproduce the power
# with the declared model already (RMSE before <= 1.2 x noise: the particle load is in the
# replayed torque). Usage: coupled.sh <elevsim> <source dir> <work dir>
set -e
E=$1
SRC=$2
W=$3
rm -rf "$W" && mkdir -p "$W" && cd "$W"
"$E" synth --coupled "$SRC/examples/calibrate/coupled-direct-flow.yaml" -o rec.csv \
     --effect sensor:speed_gain=1.02 --seed 11
"$E" calibrate -o out rec.csv
J=out/report.json
fail=0
check() { # what, condition (awk expression over got)
  if awk -v got="$2" "BEGIN { exit !($3) }"; then echo "ok   $1: got $2 ($4)"; else echo "FAIL $1: got $2 ($4)"; fail=1; fi
}
verdict=$(sed -n 's/.*"verdict": "\([a-z]*\)".*/\1/p' $J)
found=$(sed -n 's/.*"found": \[{"effect": "\([a-z_]*\)".*/\1/p' $J)
[ "$verdict" = found ] && echo "ok   verdict found" || { echo "FAIL verdict '$verdict', want found"; fail=1; }
[ "$found" = sensor ] && echo "ok   effect sensor" || { echo "FAIL first effect '$found', want sensor"; fail=1; }
ci=$(grep '"name": "sensor.speed_gain"' $J | sed 's/.*"ci95": \[\([^]]*\)\].*/\1/')
lo=${ci%%,*}; hi=${ci##*, }
if awk -v lo="$lo" -v hi="$hi" 'BEGIN { exit !(lo <= 1.02 && hi >= 1.02) }'; then
  echo "ok   sensor.speed_gain 95 % CI [$lo, $hi] holds the true 1.02"
else echo "FAIL sensor.speed_gain 95 % CI [$lo, $hi] misses the true 1.02"; fail=1; fi
line() { grep -A2 "\"channel\": \"$1\"" $J | tr -d '\n'; }
num() { echo "$1" | sed "s/.*\"$2\": {\"rmse\": \([^,]*\),.*/\1/"; }
noise() { echo "$1" | sed 's/.*"noise": \([^,]*\),.*/\1/'; }
sp=$(line drum_speed_rpm); pw=$(line motor_power_W)
ns=$(noise "$sp"); np=$(noise "$pw")
check "drum speed RMSE before / noise" "$(awk -v a="$(num "$sp" before)" -v b="$ns" 'BEGIN{print a/b}')" "got >= 10" "want >= 10"
check "drum speed RMSE after / noise" "$(awk -v a="$(num "$sp" after)" -v b="$ns" 'BEGIN{print a/b}')" "got <= 1.2" "want <= 1.2"
check "power RMSE before / noise (declared, torque-driven replay)" "$(awk -v a="$(num "$pw" before)" -v b="$np" 'BEGIN{print a/b}')" "got <= 1.2" "want <= 1.2"
exit $fail
