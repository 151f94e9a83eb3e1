# Sourced by the harness's tests, called as `sh TEST.sh UWBSIM NODE_DIR WORK_DIR` with `test_name` set:
# installs the clients into NODE_DIR (setup.sh), starts in a fresh WORK_DIR, and defines fail().
uwbsim=$1
node_dir=$2
work=$3
here=$(cd "$(dirname "$0")" && pwd)

"$here/setup.sh" "$node_dir"
rm -rf "$work" && mkdir -p "$work" && cd "$work"

# fail MESSAGE: one line naming the test, exit 1.
fail() {
  echo "$test_name: $*" >&2
  exit 1
}
