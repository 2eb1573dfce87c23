#!/bin/sh
# A fuzzing campaign of every reader: builds the libFuzzer harnesses with clang (ASan + UBSan,
# coverage on every library) in build-fuzz/, then runs each for SECONDS seconds (default 60)
# from its seed corpus and regression inputs. The growing corpus stays in build-fuzz/corpus/,
# crashes, leaks and time-outs of this campaign go to build-fuzz/findings/<harness>/ (copy a
# fixed one to tests/fuzz/regress/<harness>/ so that the suite keeps it); a summary line per harness
# gives the executions and the findings. Needs clang and its fuzzer runtime
# (apt-get install clang libclang-rt-14-dev).
# usage: tests/fuzz/run.sh [SECONDS] [HARNESS...]
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
secs=${1:-60}
[ $# -gt 0 ] && shift
harnesses=${*:-"cfg dem_case coupled_case machine recording material stl"}
build=${ELEVSIM_FUZZ_BUILD:-$here/build-fuzz}
command -v clang > /dev/null || { echo "run.sh: clang not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }
CC=clang cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DELEVSIM_FUZZ=ON > /dev/null
for h in $harnesses; do targets="${targets:-} fuzz_$h"; done
cmake --build "$build" -j"$(nproc)" --target $targets 2>&1 | grep -E "warning|error" || true
status=0
for h in $harnesses; do
    exe=$(find "$build" -name "fuzz_$h" -type f -perm -u+x | head -1)
    [ -n "$exe" ] || { echo "run.sh: fuzz_$h was not built" >&2; exit 1; }
    corpus=$build/corpus/$h findings=$build/findings/$h
    rm -rf "$findings" # this campaign's findings only (a fixed one belongs in regress/)
    mkdir -p "$corpus" "$findings"
    log=$build/fuzz_$h.log
    # -timeout: an input taking over 10 s is a finding (a hang); -rss_limit_mb: one using over
    # 2 GB is one too (an expansion). Regression inputs and seeds start the corpus.
    OMP_NUM_THREADS=1 "$exe" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
        -max_len=8192 -print_final_stats=1 -artifact_prefix="$findings/" \
        "$corpus" "$here/tests/fuzz/corpus/$h" "$here/tests/fuzz/regress/$h" > "$log" 2>&1 || status=1
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
    nfind=$(find "$findings" -type f | wc -l)
    echo "fuzz_$h: $secs s, $execs executions, $cov, $nfind findings (log $log)"
    [ "$nfind" -eq 0 ] || status=1
done
exit $status
