#!/usr/bin/env bash
# The README's install step on a fresh prefix: `cmake --install` into a temporary directory,
# then examples/heavy_top.c and examples/user_system.c built against the installed tree with
# find_package(chetayev) (static and shared targets) and with pkg-config (shared), and run with
# no LD_LIBRARY_PATH; the .pc file right for a two-level libdir and for /usr; the installed
# program finds a scene by name. Usage: install.sh BUILD_DIR SOURCE_DIR CC
set -euo pipefail
# (no `cmd | grep -q` below: grep -q exits at the first match, the writer may then die of
# SIGPIPE, and pipefail would report that as a failure)
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) cc=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset LD_LIBRARY_PATH
prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" > "$tmp/install.log"
pc=$(find "$prefix" -name chetayev.pc)
[ -n "$pc" ] || { echo "no chetayev.pc installed"; exit 1; }
export PKG_CONFIG_PATH=$(dirname "$pc")
libdir=$(pkg-config --variable=libdir chetayev)
includedir=$(pkg-config --variable=includedir chetayev)
[ "$includedir" = "$prefix/include" ] || { echo "includedir $includedir, not $prefix/include"; exit 1; }
[ -e "$libdir/libchetayev.so" ] && [ -e "$libdir/libchetayev.a" ] ||
    { echo "libdir $libdir holds no libchetayev"; exit 1; }
[ -e "$includedir/chetayev/chetayev.h" ] || { echo "no headers under $includedir"; exit 1; }

# pkg-config: the shared library, found at run time through the rpath given at link time
for ex in heavy_top user_system; do
    "$cc" -std=c11 "$src/examples/$ex.c" -o "$tmp/pc_$ex" $(pkg-config --cflags --libs chetayev) \
        -lm -Wl,-rpath,"$libdir"
    deps=$(ldd "$tmp/pc_$ex")
    grep -qF "$libdir/libchetayev.so" <<< "$deps" ||
        { echo "pc_$ex does not use $libdir/libchetayev.so"; ldd "$tmp/pc_$ex"; exit 1; }
    "$tmp/pc_$ex" > "$tmp/pc_$ex.out" || { cat "$tmp/pc_$ex.out"; echo "pc_$ex failed"; exit 1; }
done

# find_package: chetayev::chetayev (static) and chetayev::chetayev_shared (CMake gives the
# build tree an rpath to the installed library)
mkdir -p "$tmp/consumer"
cat > "$tmp/consumer/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(consumer LANGUAGES C)
find_package(chetayev REQUIRED)
foreach(ex heavy_top user_system)
  add_executable(static_\${ex} "$src/examples/\${ex}.c")
  target_link_libraries(static_\${ex} PRIVATE chetayev::chetayev m)
  add_executable(shared_\${ex} "$src/examples/\${ex}.c")
  target_link_libraries(shared_\${ex} PRIVATE chetayev::chetayev_shared m)
endforeach()
CMAKE
cmake -S "$tmp/consumer" -B "$tmp/consumer/build" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_C_COMPILER="$cc" > "$tmp/consumer.log"
cmake --build "$tmp/consumer/build" >> "$tmp/consumer.log" ||
    { cat "$tmp/consumer.log"; exit 1; }
for ex in heavy_top user_system; do
    for kind in static shared; do
        "$tmp/consumer/build/${kind}_$ex" > "$tmp/$kind.out" ||
            { cat "$tmp/$kind.out"; echo "${kind}_$ex failed"; exit 1; }
    done
    deps=$(ldd "$tmp/consumer/build/shared_$ex")
    grep -qF "$libdir/libchetayev.so" <<< "$deps" ||
        { echo "shared_$ex does not use the installed library"; echo "$deps"; exit 1; }
    deps=$(ldd "$tmp/consumer/build/static_$ex")
    ! grep -q libchetayev <<< "$deps" ||
        { echo "static_$ex needs libchetayev at run time"; exit 1; }
done

# the installed program finds scenes by name, with and without .ini, and in subfolders
"$prefix/bin/chetayev" run heavy_top --duration 0.1 > "$tmp/run.csv"
[ "$(head -c 2 "$tmp/run.csv")" = "t," ] || { echo "run heavy_top wrote no CSV"; exit 1; }
"$prefix/bin/chetayev" check heavy_top.ini > "$tmp/check.out"
"$prefix/bin/chetayev" run hard/fast_top --duration 0.01 > /dev/null
[ -e "$prefix/share/chetayev/scenes/heavy_top.ini" ] || { echo "scenes not installed"; exit 1; }

# /usr with a two-level libdir: the .pc file names /usr/include, not /usr/lib/include
DESTDIR=$tmp/root cmake --install "$build" --prefix /usr > /dev/null
pc=$(find "$tmp/root" -name chetayev.pc)
[ "$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --variable=includedir chetayev)" = /usr/include ] || { echo "/usr install: includedir is not /usr/include"; cat "$pc"; exit 1; }
grep -qx "libdir=\${prefix}/$(realpath --relative-to="$prefix" "$libdir")" "$pc" ||
    { echo "/usr install: wrong libdir"; cat "$pc"; exit 1; }
# Debian's two-level libdir (what GNUInstallDirs picks for /usr): the same install script with
# lib/x86_64-linux-gnu; the old ${pcfiledir}/../.. gave -I/usr/lib/include here
sed -e "s|\"LIBDIR;[^\"]*\"|\"LIBDIR;lib/x86_64-linux-gnu\"|" \
    -e "s|\"[^\"]*/chetayev.pc\" @ONLY|\"$tmp/two/chetayev.pc\" @ONLY|" \
    "$build/chetayev_pc.cmake" > "$tmp/two.cmake"
cmake -DCMAKE_INSTALL_PREFIX=/usr -P "$tmp/two.cmake"
[ "$(PKG_CONFIG_PATH=$tmp/two pkg-config --variable=libdir chetayev)" = \
  /usr/lib/x86_64-linux-gnu ] &&
[ "$(PKG_CONFIG_PATH=$tmp/two pkg-config --cflags chetayev)" != "-I/usr/lib/include" ] &&
[ "$(PKG_CONFIG_PATH=$tmp/two pkg-config --variable=includedir chetayev)" = /usr/include ] ||
    { echo "two-level libdir: wrong .pc"; cat "$tmp/two/chetayev.pc"; exit 1; }
echo "installed, built with find_package and pkg-config, run without LD_LIBRARY_PATH: ok"
