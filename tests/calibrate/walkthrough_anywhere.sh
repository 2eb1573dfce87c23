#!/bin/sh
# The calibration walk-through run as a user would, from a directory that is neither the
# repository nor the build, by a relative path to the script, with -o: it must finish, write
# its reports under -o and leave nothing else in the working directory.
# usage: walkthrough_anywhere.sh ELEVSIM SOURCE_DIR WORK_DIR
set -e
E=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work/run" && cd "$work/run"
mkdir -p ../repo-link && ln -sfn "$src" ../repo-link/src
sh ../repo-link/src/examples/calibrate/walkthrough.sh -o wt-out "$E" > ../log.txt 2>&1 || { cat ../log.txt; exit 1; }
test -f wt-out/out/report.md || { echo "FAIL no wt-out/out/report.md"; exit 1; }
test -f wt-out/out-table81/report.md || { echo "FAIL no wt-out/out-table81/report.md"; exit 1; }
left=$(ls -A | grep -v '^wt-out$' || true)
[ -z "$left" ] || { echo "FAIL left in the working directory: $left"; exit 1; }
tail -1 ../log.txt
echo "1 passed, 0 failed"
