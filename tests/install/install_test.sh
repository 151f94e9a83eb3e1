#!/bin/sh
# install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER [CXX_LAUNCHER]: uwbsim as an installed package.
#  1. `cmake --install BUILD_DIR --prefix WORK_DIR/prefix`; the layout: bin/uwbsim, the seven libraries, every
#     public header of core/ .. pipeline/ (none of internal/), scenes/ (recipes, layouts) and robots/ under
#     share/uwbsim, uwbsimConfig.cmake + uwbsimConfigVersion.cmake + uwbsimTargets.cmake.
#  2. All installed headers in one translation unit, with only the prefix and Eigen on the include path:
#     no installed header needs an internal/ one or a private dependency's.
#  3. consumer/ (README.md's example: find_package(uwbsim REQUIRED), uwb::localization and uwb::model)
#     configured with only the prefix on CMAKE_PREFIX_PATH, built and run: its WLS fix from 4 anchors must
#     be within 1 cm of the truth, and its classifier give the same P(LOS) in [0, 1] once read back.
#  4. The installed uwbsim, run from WORK_DIR: `generate --scene office` must read the installed scene, not
#     the source tree's. The installed office.yaml is renamed office_installed, which the run's sidecar
#     must report; with UWBSIM_DATA_DIR=SOURCE_DIR it must report office again (the variable wins); with
#     share/uwbsim removed, the source tree serves as before.
# Exits 1 with one line naming the step that failed.
set -eu
if [ $# -lt 4 ] || [ $# -gt 5 ]; then
  echo "usage: install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER [CXX_LAUNCHER]" >&2
  exit 2
fi
build=$1 source=$2 work=$3 cxx=$4 launcher=${5:-}
here=$(cd "$(dirname "$0")" && pwd)
fail() {
  echo "install_test: $*" >&2
  exit 1
}
rm -rf "$work" && mkdir -p "$work" && cd "$work"
prefix=$work/prefix

# 1. Install, and what it put where.
cmake --install "$build" --prefix "$prefix" > install.log 2>&1 ||
  fail "cmake --install $build failed: $(grep -m1 -i error install.log || tail -1 install.log)"
config_dir=$(dirname "$(find "$prefix" -path '*/cmake/uwbsim/uwbsimConfig.cmake' | head -1)")
[ "$config_dir" != . ] || fail "no lib/cmake/uwbsim/uwbsimConfig.cmake under $prefix"
lib_dir=$(dirname "$(dirname "$config_dir")")
for f in bin/uwbsim share/uwbsim/scenes/office.yaml share/uwbsim/scenes/materials.yaml \
         share/uwbsim/scenes/recipes/training.yaml share/uwbsim/scenes/layouts/office_ceiling_6.yaml \
         share/uwbsim/scenes/experiments/paper.yaml share/uwbsim/robots/diff_drive.urdf; do
  [ -f "$prefix/$f" ] || fail "the install lacks $f"
done
for f in uwbsimConfigVersion.cmake uwbsimTargets.cmake; do
  [ -f "$config_dir/$f" ] || fail "the install lacks $config_dir/$f"
done
for m in core io sim model localization renders pipeline; do
  [ -f "$lib_dir/libuwb_$m.a" ] || fail "the install lacks $lib_dir/libuwb_$m.a"
  for h in "$source/$m"/*.h; do
    [ -f "$prefix/include/uwbsim/$m/$(basename "$h")" ] || fail "the install lacks include/uwbsim/$m/$(basename "$h")"
  done
  grep -q "add_library(uwb::$m " "$config_dir/uwbsimTargets.cmake" || fail "uwbsimTargets.cmake does not define uwb::$m"
done
internal=$(find "$prefix/include" -path '*/internal*' | head -1)
[ -z "$internal" ] || fail "an internal header was installed: $internal"

# 2. The installed headers on their own.
for h in "$prefix"/include/uwbsim/*/*.h; do
  echo "#include \"${h#"$prefix/include/uwbsim/"}\""
done > all_headers.cc
# shellcheck disable=SC2046
"$cxx" -std=c++17 -fsyntax-only -I "$prefix/include/uwbsim" $(pkg-config --cflags eigen3) all_headers.cc \
  > headers.log 2>&1 || fail "the installed headers do not compile on their own: $(grep -m1 error headers.log)"

# 3. A consumer project that knows only the prefix.
launcher_flag=""
[ -z "$launcher" ] || launcher_flag="-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher"
# shellcheck disable=SC2086
cmake -S "$here/consumer" -B consumer -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" $launcher_flag \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF > consumer_configure.log 2>&1 ||
  fail "find_package(uwbsim) in consumer/ failed: $(grep -m1 -A2 'CMake Error' consumer_configure.log | tr -s ' \n' ' ')"
found=$(sed -n 's/^uwbsim_DIR:PATH=//p' consumer/CMakeCache.txt)
if [ -z "$found" ] || [ "$(cd "$found" && pwd -P)" != "$(cd "$config_dir" && pwd -P)" ]; then
  fail "the consumer found uwbsim in '$found', not in $config_dir"
fi
cmake --build consumer > consumer_build.log 2>&1 ||
  fail "consumer/ does not build against the install: $(grep -m1 -E 'error|undefined reference' consumer_build.log)"
./consumer/consumer > consumer.out 2>&1 || fail "the consumer exited $?: $(tr '\n' ' ' < consumer.out)"
awk '$1 == "fix" { fix = ($2 == "ok" && $7 + 0 < 0.01) }
     $1 == "p_los" { p = ($2 == $3 && $2 + 0 >= 0 && $2 + 0 <= 1) }
     END { exit !(fix && p) }' consumer.out ||
  fail "the consumer's output is wrong (want 'fix ok ... error_m' below 0.01 and 'p_los P P' in [0, 1]): $(tr '\n' ' ' < consumer.out)"

# 4. The installed uwbsim finds the installed scenes, from a folder outside the source tree.
sed -i 's/^name: office$/name: office_installed/' "$prefix/share/uwbsim/scenes/office.yaml"
grep -q '^name: office_installed$' "$prefix/share/uwbsim/scenes/office.yaml" ||
  fail "could not rename the installed office scene (its 'name: office' line moved?)"
# generate OUT [VAR=VALUE...]: the installed uwbsim, 1 s of the office, with only these variables of
# uwbsim's own set; $scene is then the scene name its sidecar reports.
generate() {
  out=$1
  shift
  env -u UWBSIM_DATA_DIR "$@" "$prefix/bin/uwbsim" generate --scene office --duration 1 --out "$out" \
    > "$out.log" 2>&1 || fail "installed uwbsim generate --scene office $* exited $?: $(tail -1 "$out.log")"
  [ -s "$out" ] || fail "installed uwbsim generate wrote no $out"
  scene=$(sed -n 's/^ *"scene": "\(.*\)",$/\1/p' "$out.meta.json")
}
generate installed.csv
[ "$scene" = office_installed ] ||
  fail "the installed uwbsim did not read $prefix/share/uwbsim/scenes/office.yaml (its sidecar says scene '$scene')"
generate env.csv UWBSIM_DATA_DIR="$source"
[ "$scene" = office ] || fail "UWBSIM_DATA_DIR=$source did not win over the installed data (scene '$scene')"
rm -rf "$prefix/share/uwbsim"
generate fallback.csv
[ "$scene" = office ] || fail "without share/uwbsim the installed uwbsim did not fall back to $source (scene '$scene')"

echo "install_test: installed to $prefix; all installed headers compile alone; consumer: $(tr '\n' ' ' < consumer.out)"
echo "install_test: installed uwbsim reads share/uwbsim (then UWBSIM_DATA_DIR, then the source tree as fallback)"
