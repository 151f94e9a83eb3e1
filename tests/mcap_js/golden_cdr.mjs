// Prints, one line each, the CDR bytes (hex) that @foxglove/rosmsg2-serialization's MessageWriter gives
// for the fixed messages below, serialized from the ros2msg definitions read as JSON on stdin
// ({"<schema name>": "<definition>", ...}: uwbsim's io::ros2 *Definition() texts). The hex is embedded in
// tests/io/ros2_messages_test.cc, which asserts that io::ros2::Encode gives exactly these bytes.
import { readFileSync } from "node:fs";
import { parse } from "@foxglove/rosmsg";
import { MessageWriter } from "@foxglove/rosmsg2-serialization";

const header = (sec, nanosec, frame_id) => ({ stamp: { sec, nanosec }, frame_id });

// The same values as the golden tests in tests/io/ros2_messages_test.cc.
const messages = {
  "nlink_parser_ros2_interfaces/msg/LinktrackNodeframe2": {
    role: 2, id: 7, local_time: 123456, system_time: 4000000001, voltage: 4.75,
    pos_3d: [1.5, -2.25, 0.8], eop_3d: [0.01, 0.02, 0.04], vel_3d: [0.5, 0, -0.125],
    angle_3d: [0, 0, 90], quaternion: [0.5, 0.5, 0.5, 0.5],
    imu_gyro_3d: [0.1, 0.2, 0.3], imu_acc_3d: [0, 0, 9.81],
    nodes: [
      { role: 1, id: 3, dis: 4.25, fp_rssi: -81.5, rx_rssi: -78 },
      { role: 1, id: 250, dis: 12.125, fp_rssi: -95.25, rx_rssi: -88.5 },
    ],
  },
  "geometry_msgs/msg/PoseStamped": {
    header: header(1700000000, 250000000, "map"),
    pose: { position: { x: 1.25, y: -3.5, z: 0.8 }, orientation: { x: 0, y: 0, z: 0.3826834323650898, w: 0.9238795325112867 } },
  },
  "uwbsim_msgs/msg/RangeLabels": {
    header: header(12, 20000000, "map"),
    labels: [
      { anchor_id: 0, los: true, condition: 1, range_m: 3.217, true_range_m: 3.2 },
      { anchor_id: 9, los: false, condition: 3, range_m: 7.5, true_range_m: 6.875 },
    ],
  },
  "tf2_msgs/msg/TFMessage": {
    transforms: [
      { header: header(0, 0, "map"), child_frame_id: "anchor_0",
        transform: { translation: { x: 0, y: 0, z: 2.5 }, rotation: { x: 0, y: 0, z: 0, w: 1 } } },
      { header: header(0, 0, "map"), child_frame_id: "anchor_12",
        transform: { translation: { x: 10.5, y: -4, z: 2.25 }, rotation: { x: 0, y: 0, z: 0, w: 1 } } },
    ],
  },
};

const definitions = JSON.parse(readFileSync(0, "utf8"));
for (const [name, message] of Object.entries(messages)) {
  if (!(name in definitions)) throw new Error(`no definition given for ${name}`);
  const writer = new MessageWriter(parse(definitions[name], { ros2: true }));
  console.log(`${name} ${Buffer.from(writer.writeMessage(message)).toString("hex")}`);
}
