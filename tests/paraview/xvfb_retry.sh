#!/bin/sh
# Run a pvpython script under xvfb-run; when it ends because the render window could not reach
# the X server ("bad X server connection": the test harness's display, not elevsim's outputs),
# run it once more on a fresh server and say so. Seen 1 time in 4 on a loaded 2-core machine
# (2026-12-25), with the script's checks before the first render all passing.
#   xvfb_retry.sh <xvfb-run> <pvpython> <script> [args...]
xvfb=$1 pv=$2
shift 2
log=$(mktemp)
"$xvfb" -a "$pv" "$@" > "$log" 2>&1
rc=$?
cat "$log"
if [ $rc -ne 0 ] && grep -q "bad X server connection" "$log"; then
    echo "note: the X server was not reachable (xvfb-run); running the script once more"
    "$xvfb" -a "$pv" "$@"
    rc=$?
fi
rm -f "$log"
exit $rc
