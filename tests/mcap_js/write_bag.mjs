// write_bag.mjs CSV ANCHORS_YAML OUT [--compression zstd|lz4|none] [--package NAME] [--epoch-ns N] [--topics all|driver]
// --topics driver: only the NodeFrame2 topic, as a robot recording its LinkTrack driver (no truth, no /tf_static).
//
// Writes, with @mcap/core's McapWriter and @foxglove/rosmsg2-serialization's MessageWriter, the ROS 2 bag
// that a recorder of the same run would: the topics and types of `uwbsim generate --format mcap`, from
// uwbsim's measurement CSV (one tick per distinct t_s) and the LinkTrack anchor sidecar YAML
// (io/linktrack_log.h). Its definitions are its own comment-less texts, not uwbsim's: a reader of real bags
// must not depend on comments. Prints one summary line; exits 1 with one line on bad input.
import { closeSync, openSync, readFileSync, renameSync, rmSync, writeSync } from "node:fs";
import { parse } from "@foxglove/rosmsg";
import { MessageWriter } from "@foxglove/rosmsg2-serialization";
import { McapWriter } from "@mcap/core";
import {
  CONDITION_CODES, DEFAULT_PACKAGE, Failure, TOPICS, WORLD_FRAME, chunkCompressor, main, parseArgs,
  parseEpochNs, readTicks, tickTimeNs,
} from "./common.mjs";

const USAGE = "write_bag.mjs CSV ANCHORS_YAML OUT [--compression zstd|lz4|none] [--package NAME] [--epoch-ns N] [--topics all|driver]";
const DELIMITER = "=".repeat(80);
// A complete ros2msg definition: the top type's fields, then each dependency after the delimiter lines.
const complete = (top, dependencies) =>
  [top, ...Object.entries(dependencies).map(([type, text]) => `${DELIMITER}\nMSG: ${type}\n${text}`)].join("\n");

const TIME = "int32 sec\nuint32 nanosec\n";
const HEADER = "builtin_interfaces/Time stamp\nstring frame_id\n";
const QUATERNION = "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";
const XYZ = "float64 x\nfloat64 y\nfloat64 z\n";
const STAMPED = { "std_msgs/Header": HEADER, "builtin_interfaces/Time": TIME };

// Each topic's schema name and complete definition.
function topicSchemas(pkg) {
  return {
    [TOPICS.nodeFrame2]: [`${pkg}/msg/LinktrackNodeframe2`, complete(
      "uint8 role\nuint8 id\nuint32 local_time\nuint32 system_time\nfloat32 voltage\nfloat32[3] pos_3d\n" +
        "float32[3] eop_3d\nfloat32[3] vel_3d\nfloat32[3] angle_3d\nfloat32[4] quaternion\n" +
        "float32[3] imu_gyro_3d\nfloat32[3] imu_acc_3d\nLinktrackNode2[] nodes\n",
      { [`${pkg}/LinktrackNode2`]: "uint8 role\nuint8 id\nfloat32 dis\nfloat32 fp_rssi\nfloat32 rx_rssi\n" })],
    [TOPICS.groundTruth]: ["geometry_msgs/msg/PoseStamped", complete("std_msgs/Header header\ngeometry_msgs/Pose pose\n", {
      ...STAMPED,
      "geometry_msgs/Pose": "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
      "geometry_msgs/Point": XYZ,
      "geometry_msgs/Quaternion": QUATERNION,
    })],
    [TOPICS.labels]: ["uwbsim_msgs/msg/RangeLabels", complete("std_msgs/Header header\nuwbsim_msgs/RangeLabel[] labels\n", {
      ...STAMPED,
      "uwbsim_msgs/RangeLabel":
        "uint8 anchor_id\nbool los\nuint8 condition\nfloat64 range_m\nfloat64 true_range_m\n",
    })],
    [TOPICS.tfStatic]: ["tf2_msgs/msg/TFMessage", complete("geometry_msgs/TransformStamped[] transforms\n", {
      "geometry_msgs/TransformStamped":
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
      ...STAMPED,
      "geometry_msgs/Transform": "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
      "geometry_msgs/Vector3": XYZ,
      "geometry_msgs/Quaternion": QUATERNION,
    })],
  };
}

// The sidecar's anchors: [{id, p_WA: [x, y, z]}], from its flow-style lines "- {id: 0, p_WA: [x, y, z]}".
function readAnchors(yamlPath) {
  const text = readFileSync(yamlPath, "utf8");
  if (!/^format: uwbsim-linktrack-anchors$/m.test(text)) {
    throw new Failure(`${yamlPath}: not a uwbsim-linktrack-anchors sidecar`);
  }
  const number = "(-?[0-9.eE+-]+)";
  const line = new RegExp(`- \\{id: (\\d+), p_WA: \\[${number}, ${number}, ${number}\\]\\}`, "g");
  const anchors = [...text.matchAll(line)].map((m) => ({ id: Number(m[1]), p_WA: m.slice(2, 5).map(Number) }));
  if (anchors.length === 0) throw new Failure(`${yamlPath}: no anchors`);
  return anchors;
}

const stamp = (ns) => ({ sec: Number(ns / 1000000000n), nanosec: Number(ns % 1000000000n) });
const header = (ns) => ({ stamp: stamp(ns), frame_id: WORLD_FRAME });

function nodeFrame2(tick) {
  const ms = Math.round(Number(tick.t_s) * 1000) % 2 ** 32;
  const zeros = (n) => new Array(n).fill(0);
  return {
    role: 2, id: 0, local_time: ms, system_time: ms, voltage: 5.0,  // role 2: tag (core::LinkTrackRole)
    pos_3d: zeros(3), eop_3d: zeros(3), vel_3d: zeros(3), angle_3d: zeros(3), quaternion: zeros(4),
    imu_gyro_3d: zeros(3), imu_acc_3d: zeros(3),
    nodes: tick.rows.map((r) => ({ role: 1, id: r.anchor_id, dis: r.range_m, fp_rssi: r.fp_rssi_dbm, rx_rssi: r.rx_rssi_dbm })),
  };
}

function groundTruth(tick, ns) {
  const r = tick.rows[0];
  return {
    header: header(ns),
    pose: { position: { x: r.tag_x, y: r.tag_y, z: r.tag_z },
            orientation: { x: 0, y: 0, z: Math.sin(r.tag_yaw / 2), w: Math.cos(r.tag_yaw / 2) } },
  };
}

function labels(tick, ns) {
  return {
    header: header(ns),
    labels: tick.rows.map((r) => ({ anchor_id: r.anchor_id, los: r.los === 1, condition: CONDITION_CODES[r.condition] ?? 0,
                                    range_m: r.range_m, true_range_m: r.true_range_m })),
  };
}

function tfStatic(anchors, ns) {
  return {
    transforms: anchors.map((a) => ({
      header: header(ns), child_frame_id: `uwb_anchor_${a.id}`,
      transform: { translation: { x: a.p_WA[0], y: a.p_WA[1], z: a.p_WA[2] }, rotation: { x: 0, y: 0, z: 0, w: 1 } },
    })),
  };
}

// An IWritable over a file descriptor.
function fileWritable(fd) {
  let position = 0n;
  return {
    position: () => position,
    write: async (buffer) => {
      writeSync(fd, buffer);
      position += BigInt(buffer.byteLength);
    },
  };
}

// The whole bag: /tf_static at the first tick, then each tick's NodeFrame2, ground truth and labels.
async function writeBag(writable, compressChunk, pkg, ticks, anchors, epochNs, driverOnly) {
  const writer = new McapWriter({
    writable, useStatistics: true, useSummaryOffsets: true, useChunks: true, useChunkIndex: true,
    useMessageIndex: true, repeatSchemas: true, repeatChannels: true, chunkSize: 64 * 1024,
    compressChunk,
  });
  await writer.start({ profile: "ros2", library: "uwbsim tests/mcap_js/write_bag.mjs (@mcap/core)" });

  const channels = {};
  for (const [topic, [name, text]] of Object.entries(topicSchemas(pkg))) {
    if (driverOnly && topic !== TOPICS.nodeFrame2) continue;
    const schemaId = await writer.registerSchema({ name, encoding: "ros2msg", data: new TextEncoder().encode(text) });
    const id = await writer.registerChannel({ topic, schemaId, messageEncoding: "cdr", metadata: new Map() });
    channels[topic] = { id, writer: new MessageWriter(parse(text, { ros2: true })), sequence: 0 };
  }
  const add = async (topic, ns, message) => {
    const channel = channels[topic];
    await writer.addMessage({ channelId: channel.id, sequence: channel.sequence++, logTime: ns, publishTime: ns,
                              data: channel.writer.writeMessage(message) });
  };

  const firstNs = tickTimeNs(epochNs, ticks[0].t_s);
  if (!driverOnly) await add(TOPICS.tfStatic, firstNs, tfStatic(anchors, firstNs));
  for (const tick of ticks) {
    const ns = tickTimeNs(epochNs, tick.t_s);
    await add(TOPICS.nodeFrame2, ns, nodeFrame2(tick));
    if (driverOnly) continue;
    await add(TOPICS.groundTruth, ns, groundTruth(tick, ns));
    await add(TOPICS.labels, ns, labels(tick, ns));
  }
  await writer.end();
}

await main("write_bag", async () => {
  const args = parseArgs(process.argv.slice(2), USAGE, ["csv", "anchors", "out"],
                         { compression: "zstd", package: DEFAULT_PACKAGE, "epoch-ns": "0", topics: "all" });
  if (args.topics !== "all" && args.topics !== "driver") throw new Failure(`--topics ${args.topics}: expected all or driver`);
  const epochNs = parseEpochNs(args["epoch-ns"]);
  const ticks = readTicks(args.csv);
  const anchors = readAnchors(args.anchors);
  const compressChunk = await chunkCompressor(args.compression);
  // Written under a temporary name, renamed into place only when complete.
  const temp = `${args.out}.tmp`;
  const fd = openSync(temp, "w");
  let complete = false;
  try {
    await writeBag(fileWritable(fd), compressChunk, args.package, ticks, anchors, epochNs, args.topics === "driver");
    complete = true;
  } finally {
    closeSync(fd);
    if (!complete) rmSync(temp, { force: true });
  }
  renameSync(temp, args.out);
  const rows = ticks.reduce((n, t) => n + t.rows.length, 0);
  return `write_bag: wrote ${args.out}: ${ticks.length} ticks, ${rows} ranges, ${anchors.length} anchors, ` +
         `chunks ${args.compression}`;
});
