#!/bin/sh
# rosidl_test.sh UWBSIM NODE_DIR WORK_DIR: the message definitions a uwbsim bag embeds, read by ROS 2's own
# IDL parser (Debian 12's python3-rosidl; no machine here has ROS 2 itself). The schemas come out of the bag
# through the official MCAP reader (dump_schemas.mjs); rosidl_check.py parses every definition and
# dependency, checks each field type is defined in its schema, and that io/ros2/uwbsim_msgs/msg/*.msg are
# the definitions the bag embeds. A schema with a dependency removed must be refused.
set -eu
test_name=rosidl_test
. "$(cd "$(dirname "$0")" && pwd)/prologue.sh"
msg_dir="$here/../../io/ros2/uwbsim_msgs/msg"
/usr/bin/python3 -c "import rosidl_adapter.parser" 2> /dev/null ||
  fail "Debian's python3-rosidl (ROS 2's IDL parser) is not installed: scripts/setup.sh installs it"
"$uwbsim" generate --scene office --duration 2 --seed 3 --quiet --format mcap --out run.mcap > gen.log 2>&1 ||
  fail "generate --format mcap failed: $(cat gen.log)"
node "$node_dir/dump_schemas.mjs" run.mcap schemas.json > dump.log 2>&1 || fail "$(cat dump.log)"
/usr/bin/python3 "$here/rosidl_check.py" schemas.json "$msg_dir" > check.log 2>&1 || fail "$(cat check.log)"
cat check.log
# The checker can fail: RangeLabels without its std_msgs/Header section, and a field of an unknown type.
/usr/bin/python3 - schemas.json <<'PY'
import json, sys
schemas = json.load(open(sys.argv[1]))
cut = [dict(s) for s in schemas]
for s in cut:
    if s["name"].endswith("RangeLabels"):
        parts = s["data"].split("\n" + "=" * 80 + "\n")
        s["data"] = "\n".join([parts[0]]) + "".join("\n" + "=" * 80 + "\n" + p for p in parts[1:] if "std_msgs/Header" not in p.split("\n")[0])
json.dump(cut, open("no_header.json", "w"))
bad = [dict(s) for s in schemas]
bad[0]["data"] = bad[0]["data"].replace("float", "flaot", 1)
json.dump(bad, open("bad_type.json", "w"))
PY
for broken in no_header bad_type; do
  if /usr/bin/python3 "$here/rosidl_check.py" "$broken.json" "$msg_dir" > "$broken.log" 2>&1; then
    fail "rosidl_check accepted $broken.json: $(cat "$broken.log")"
  fi
  echo "rosidl_test: $broken refused: $(cat "$broken.log")"
done
