#!/bin/sh
# colcon_build_test.sh WORK_DIR: `colcon build` of io/ros2/uwbsim_msgs, the interface package of uwbsim's
# bags, with Debian 12's colcon, ament_cmake and ROS 2's own IDL generators (rosidl_cmake,
# rosidl_generator_c, rosidl_generator_cpp). Debian has no ROS 2, so rosidl_default_generators, std_msgs
# and builtin_interfaces are small stand-ins (stand_ins/README.md); uwbsim_msgs is built as it is. Then a
# C++ program (consumer.cc) compiles against the generated headers and prints a message with the generated
# to_yaml, which must show every field and the NLOS_HARD constant's value. Exits 1 with one line naming
# what failed; fails (never skips) when a package is missing.
set -eu
if [ $# -ne 1 ]; then
  echo "usage: colcon_build_test.sh WORK_DIR" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
work=$1
fail() {
  echo "colcon_build_test: $*" >&2
  exit 1
}
command -v colcon > /dev/null || fail "colcon is not installed (Debian's colcon and python3-colcon-ros: scripts/setup.sh)"
for dir in /usr/share/ament_cmake /usr/share/rosidl_generator_cpp; do
  [ -d "$dir" ] || fail "$dir is missing (Debian's ament-cmake and rosidl-core: scripts/setup.sh)"
done
rm -rf "$work" && mkdir -p "$work/src" && cd "$work"
cp -r "$here/../../io/ros2/uwbsim_msgs" "$here"/stand_ins/rosidl_default_generators "$here"/stand_ins/std_msgs \
  "$here"/stand_ins/builtin_interfaces src/
# Debian's interpreter, which has ament_package and rosidl (a pyenv or venv python first on PATH has not).
PATH=/usr/bin:/bin colcon build --event-handlers console_direct- > colcon.log 2>&1 ||
  fail "colcon build failed: $(grep -m1 -E 'Error|error:' colcon.log || tail -1 colcon.log)"
grep -q "Finished <<< uwbsim_msgs" colcon.log || fail "colcon did not build uwbsim_msgs: $(tail -1 colcon.log)"
includes=""
for p in uwbsim_msgs std_msgs builtin_interfaces; do
  includes="$includes -Iinstall/$p/include/$p"
done
# shellcheck disable=SC2086
g++ -std=c++17 $includes -I/usr/include/rosidl_runtime_cpp -I/usr/include/rosidl_runtime_c \
  -I/usr/include/rosidl_typesupport_interface -I/usr/include/rcutils "$here/consumer.cc" -o consumer \
  > compile.log 2>&1 || fail "consumer.cc does not compile against the generated headers: $(grep -m1 error compile.log)"
./consumer > consumer.yaml || fail "consumer exited $?"
for want in 'frame_id: "map"' "sec: 12" "nanosec: 340000000" "anchor_id: 3" "los: false" "condition: 3" \
            "range_m: 7.25000" "true_range_m: 6.50000"; do
  grep -qF "$want" consumer.yaml || fail "the generated to_yaml lacks '$want': $(tr '\n' ' ' < consumer.yaml)"
done
echo "colcon_build_test: uwbsim_msgs built by colcon with ROS 2's C and C++ generators; consumer: $(tr -s ' \n' ' ' < consumer.yaml)"
