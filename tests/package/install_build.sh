#!/bin/sh
# `cmake --install` into a temporary prefix, move the tree, then use it as a user would:
#   - the installed files are where docs say (binary, four libraries, headers under elevsim/,
#     data under share/elevsim, the CMake package and elevsim.pc);
#   - a man page per command (from its --help) and a bash completion that completes commands
#     and options;
#   - the moved elevsim answers --version with the git revision and finds its data beside it
#     (materials, machines and the bulk materials library);
#   - examples/c-api/drop.c builds with find_package(elevsim) and with pkg-config and runs (and
#     against the shared libraries too when the build made them).
# Usage: install_build.sh <build dir> <source dir> <work dir>
B=$1 S=$2 W=$3
set -u
rm -rf "$W" && mkdir -p "$W"
fail=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }
if cmake --install "$B" --prefix "$W/prefix" > "$W/install.log" 2>&1; then
    ok "cmake --install into $W/prefix"
else
    bad "cmake --install"; cat "$W/install.log"; exit 1
fi
mv "$W/prefix" "$W/moved"
P=$W/moved
for f in bin/elevsim include/elevsim/dem/dem.h include/elevsim/drive/drive.h \
         include/elevsim/mdl/data.h include/elevsim/cpl/sim.h \
         share/elevsim/materials.yaml share/elevsim/validation-elevator.yaml \
         share/elevsim/bulk-materials.yaml share/elevsim/buckets.yaml \
         lib/cmake/elevsim/elevsimConfig.cmake lib/cmake/elevsim/elevsimConfigVersion.cmake \
         lib/cmake/elevsim/elevsimTargets.cmake lib/pkgconfig/elevsim.pc; do
    if [ -e "$P/$f" ]; then ok "installed $f"; else bad "missing $f"; fi
done
for l in dem drive models coupling; do
    if ls "$P"/lib/libelevsim_$l.* > /dev/null 2>&1; then ok "installed libelevsim_$l"
    else bad "missing lib/libelevsim_$l.*"; fi
done
for c in elevsim elevsim-run elevsim-dem elevsim-sweep-discharge elevsim-calibrate-material; do
    f=$P/share/man/man1/$c.1
    if [ -e "$f" ] && head -1 "$f" | grep -q '^\.TH ' &&
        { ! command -v man > /dev/null || MANWIDTH=100 man -l "$f" 2> /dev/null | grep -q "usage: "; }; then
        ok "man page $c.1 (from --help)"
    else
        bad "man page $c.1"
    fi
done
comp=$P/share/bash-completion/completions/elevsim
r=$(bash -c ". '$comp'; COMP_WORDS=('$P/bin/elevsim' run --duration-); COMP_CWORD=2; _elevsim;
             echo \"\${COMPREPLY[*]}\"; COMP_WORDS=('$P/bin/elevsim' sw); COMP_CWORD=1; _elevsim;
             echo \"\${COMPREPLY[*]}\"" 2>&1)
if [ "$(echo "$r" | head -1)" = "--duration-s" ] && [ "$(echo "$r" | tail -1)" = "sweep" ]; then
    ok "bash completion: 'elevsim sw' -> sweep, 'elevsim run --duration-' -> --duration-s"
else
    bad "bash completion: '$r'"
fi
v=$(env -u ELEVSIM_DATA "$P/bin/elevsim" --version)
rc=$?
echo "$v" | sed 's/^/     /'
if [ $rc -eq 0 ] && echo "$v" | grep -Eq '^elevsim [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]{7,}' &&
    echo "$v" | grep -qF "data: $P/bin/../share/elevsim"; then
    ok "moved elevsim --version: version, git revision, data beside it"
else
    bad "moved elevsim --version (exit $rc)"
fi
# the bulk materials library is read from the data beside the binary as well (the message of
# an unknown material names the file)
env -u ELEVSIM_DATA "$P/bin/elevsim" sweep --material no-such --no-speeds --no-takeup \
    -o "$W/sweep" > /dev/null 2> "$W/bulk.err"
rc=$?
if [ $rc -eq 2 ] && grep -qF "$P/bin/../share/elevsim/bulk-materials.yaml: no bulk material 'no-such'" \
    "$W/bulk.err"; then
    ok "moved elevsim reads bulk-materials.yaml beside it"
else
    bad "moved elevsim's bulk materials (exit $rc)"; cat "$W/bulk.err"
fi
# find_package
if cmake -S "$S/examples/c-api" -B "$W/cm" -DCMAKE_PREFIX_PATH="$P" > "$W/cm.log" 2>&1 &&
    cmake --build "$W/cm" > "$W/cmb.log" 2>&1; then
    ok "examples/c-api builds with find_package(elevsim)"
    if ELEVSIM_DATA="$P/share/elevsim" "$W/cm/drop" > "$W/cm.out" 2>&1 &&
        grep -qF "(data $P/share/elevsim)" "$W/cm.out"; then
        ok "drop (find_package) runs: $(tail -1 "$W/cm.out")"
    else
        bad "drop (find_package) run"; cat "$W/cm.out"
    fi
else
    bad "find_package build"; tail -20 "$W/cm.log"; [ -e "$W/cmb.log" ] && tail -20 "$W/cmb.log"
fi
# the shared libraries, when the build made them (-DELEVSIM_SHARED_LIBS=ON)
if [ -e "$P/lib/libelevsim_coupling.so" ] && [ -e "$P/lib/libelevsim_coupling.a" ]; then
    if cmake -S "$S/examples/c-api" -B "$W/cms" -DCMAKE_PREFIX_PATH="$P" -DDROP_SHARED=ON \
          > "$W/cms.log" 2>&1 && cmake --build "$W/cms" >> "$W/cms.log" 2>&1 &&
        ldd "$W/cms/drop" | grep -q "libelevsim_.*\.so => $P/lib" &&
        ELEVSIM_DATA="$P/share/elevsim" "$W/cms/drop" > "$W/cms.out" 2>&1; then
        ok "drop with elevsim::coupling_shared: linked to $P/lib/*.so, runs"
    else
        bad "drop with the shared libraries"; tail -20 "$W/cms.log"; cat "$W/cms.out" 2>/dev/null
    fi
else
    echo "note: static libraries only (configure with -DELEVSIM_SHARED_LIBS=ON for shared ones too)"
fi
# pkg-config
if cc -std=c11 -Wall -Wextra "$S/examples/c-api/drop.c" -o "$W/drop-pc" \
      $(PKG_CONFIG_PATH="$P/lib/pkgconfig" pkg-config --cflags --libs elevsim) > "$W/pc.log" 2>&1
then
    ok "examples/c-api builds with pkg-config --cflags --libs elevsim"
    if ELEVSIM_DATA="$P/share/elevsim" "$W/drop-pc" > "$W/pc.out" 2>&1 &&
        grep -qF "(data $P/share/elevsim)" "$W/pc.out"; then
        ok "drop (pkg-config) runs: $(tail -1 "$W/pc.out")"
    else
        bad "drop (pkg-config) run"; cat "$W/pc.out"
    fi
else
    bad "pkg-config build"; cat "$W/pc.log"
fi
exit $fail
