// check_bag.mjs BAG CSV [--package NAME] [--epoch-ns N]
//
// Reads a ROS 2 bag the way an independent client does (@mcap/core's indexed reader, so the summary, chunk
// indexes and CRCs are exercised; @foxglove/rosmsg + @foxglove/rosmsg2-serialization decode every message
// from the schema the bag embeds) and checks it against uwbsim's measurement CSV of the same run:
//   - the header's profile is "ros2"; every schema is ros2msg, every channel cdr;
//   - /nlink_linktrack_nodeframe2 (<package>/msg/LinktrackNodeframe2): one message per tick with rows, at
//     the tick's time; each node's dis is range_m within 1 mm, fp_rssi / rx_rssi within 0.5 dB;
//     messages without nodes (ticks where no anchor was heard) are allowed and counted;
//   - /uwb/ground_truth (geometry_msgs/msg/PoseStamped, frame map): tag_x/y/z within 1 mm, tag_yaw;
//   - /uwb/labels (uwbsim_msgs/msg/RangeLabels, frame map): per anchor los, condition, range_m and
//     true_range_m (1 mm);
//   - /tf_static (tf2_msgs/msg/TFMessage): one frame per anchor, map -> uwb_anchor_<id>, at the anchor's CSV
//     position within 1 mm;
//   - every message's log_time == publish_time == its header stamp, and a tick's time is
//     epoch + round(t_s * 1e9) ns within 1 us (the CSV prints t_s with few decimals).
// Prints one summary line; exits 1 naming the first mismatch.
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { McapIndexedReader } from "@mcap/core";
import {
  BASE_FRAME, CONDITION_CODES, DEFAULT_PACKAGE, Failure, TF_TOPIC, TOPICS, WORLD_FRAME, decompressHandlers, fileReadable, main, parseArgs,
  parseEpochNs, readTicks, tickTimeNs,
} from "./common.mjs";

const USAGE = "check_bag.mjs BAG CSV [--package NAME] [--epoch-ns N]";
const RANGE_TOLERANCE_M = 0.001;
const RSSI_TOLERANCE_DB = 0.5;
const YAW_TOLERANCE_RAD = 0.001;
const TIME_TOLERANCE_NS = 1000n;

function expect(condition, message) {
  if (!condition) throw new Failure(message);
}

function expectNear(what, got, want, tolerance) {
  expect(Math.abs(got - want) <= tolerance, `${what}: ${got}, expected ${want} within ${tolerance}`);
}

const stampNs = (stamp) => BigInt(stamp.sec) * 1000000000n + BigInt(stamp.nanosec);
const absBig = (x) => (x < 0n ? -x : x);

// Every message of the bag, decoded, grouped by topic: {topic: [{logTime, publishTime, message}]}.
async function readBag(path, expectedSchemas) {
  const readable = await fileReadable(path);
  try {
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: await decompressHandlers() });
    expect(reader.header.profile === "ros2", `header profile "${reader.header.profile}", expected "ros2"`);
    expect(reader.chunkIndexes.length > 0, "no chunk index in the summary");
    const decoders = new Map();
    for (const [id, channel] of reader.channelsById) {
      const schema = reader.schemasById.get(channel.schemaId);
      expect(schema !== undefined, `channel ${channel.topic}: no schema ${channel.schemaId}`);
      expect(schema.encoding === "ros2msg", `${channel.topic}: schema encoding "${schema.encoding}", expected "ros2msg"`);
      expect(channel.messageEncoding === "cdr", `${channel.topic}: message encoding "${channel.messageEncoding}", expected "cdr"`);
      const want = expectedSchemas[channel.topic];
      expect(want === undefined || schema.name === want, `${channel.topic}: schema ${schema.name}, expected ${want}`);
      const definition = new TextDecoder().decode(schema.data);
      decoders.set(id, { topic: channel.topic, reader: new MessageReader(parse(definition, { ros2: true })) });
    }
    const byTopic = {};
    let count = 0n;
    for await (const record of reader.readMessages()) {
      const { topic, reader: decoder } = decoders.get(record.channelId);
      (byTopic[topic] ??= []).push({ logTime: record.logTime, publishTime: record.publishTime,
                                     message: decoder.readMessage(record.data) });
      ++count;
    }
    if (reader.statistics !== undefined) {
      expect(reader.statistics.messageCount === count,
             `statistics say ${reader.statistics.messageCount} messages, read ${count}`);
    }
    for (const topic of Object.values(TOPICS)) expect(byTopic[topic]?.length > 0, `no ${topic} message`);
    return { byTopic, count, compression: [...new Set(reader.chunkIndexes.map((c) => c.compression || "none"))] };
  } finally {
    await readable.handle.close();
  }
}

function checkTimes(topic, messages, stamped) {
  messages.forEach((m, i) => {
    const what = `${topic} message ${i}`;
    expect(m.logTime === m.publishTime, `${what}: log_time ${m.logTime} != publish_time ${m.publishTime}`);
    for (const s of stamped(m.message)) {
      expect(stampNs(s) === m.logTime, `${what}: header stamp ${stampNs(s)} != log_time ${m.logTime}`);
    }
  });
}

// The messages of `topic` that belong to ticks, paired with the CSV's ticks in time order.
function pairWithTicks(topic, messages, ticks, epochNs) {
  expect(messages.length === ticks.length, `${topic}: ${messages.length} messages, expected ${ticks.length} (one per tick with rows)`);
  return ticks.map((tick, i) => {
    const m = messages[i];
    const want = tickTimeNs(epochNs, tick.t_s);
    expect(absBig(m.logTime - want) <= TIME_TOLERANCE_NS,
           `${topic} message ${i}: log_time ${m.logTime}, expected ${want} (t_s ${tick.t_s}) within 1 us`);
    return [tick, m.message, `${topic} t_s ${tick.t_s}`];
  });
}

// Each CSV row's element of `items` by anchor id; every id exactly once.
function byAnchor(what, items, idOf, rows) {
  const ids = items.map(idOf);
  expect(new Set(ids).size === ids.length, `${what}: anchor ids ${ids.join(" ")} repeat`);
  expect(items.length === rows.length, `${what}: ${items.length} anchors, expected ${rows.length}`);
  return rows.map((row) => {
    const item = items.find((x) => idOf(x) === row.anchor_id);
    expect(item !== undefined, `${what}: no anchor ${row.anchor_id} (CSV line ${row.line})`);
    return [row, item, `${what} anchor ${row.anchor_id}`];
  });
}

function checkNodeFrames(frames, ticks, epochNs) {
  checkTimes(TOPICS.nodeFrame2, frames, () => []);
  const heard = frames.filter((f) => f.message.nodes.length > 0);
  for (const [tick, frame, what] of pairWithTicks(TOPICS.nodeFrame2, heard, ticks, epochNs)) {
    for (const [row, node, where] of byAnchor(what, frame.nodes, (n) => n.id, tick.rows)) {
      expectNear(`${where} dis`, node.dis, row.range_m, RANGE_TOLERANCE_M);
      expectNear(`${where} fp_rssi`, node.fp_rssi, row.fp_rssi_dbm, RSSI_TOLERANCE_DB);
      expectNear(`${where} rx_rssi`, node.rx_rssi, row.rx_rssi_dbm, RSSI_TOLERANCE_DB);
    }
  }
  return { heard: heard.length, empty: frames.length - heard.length };
}

const wrapAngle = (a) => Math.atan2(Math.sin(a), Math.cos(a));

function checkGroundTruth(poses, ticks, epochNs) {
  checkTimes(TOPICS.groundTruth, poses, (m) => [m.header.stamp]);
  for (const [tick, pose, what] of pairWithTicks(TOPICS.groundTruth, poses, ticks, epochNs)) {
    const row = tick.rows[0];
    expect(pose.header.frame_id === WORLD_FRAME, `${what}: frame_id "${pose.header.frame_id}", expected "${WORLD_FRAME}"`);
    expectNear(`${what} x`, pose.pose.position.x, row.tag_x, RANGE_TOLERANCE_M);
    expectNear(`${what} y`, pose.pose.position.y, row.tag_y, RANGE_TOLERANCE_M);
    expectNear(`${what} z`, pose.pose.position.z, row.tag_z, RANGE_TOLERANCE_M);
    const q = pose.pose.orientation;
    const yaw = Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
    expectNear(`${what} yaw`, wrapAngle(yaw - row.tag_yaw), 0, YAW_TOLERANCE_RAD);
  }
}

function checkLabels(labelSets, ticks, epochNs) {
  checkTimes(TOPICS.labels, labelSets, (m) => [m.header.stamp]);
  let count = 0;
  for (const [tick, set, what] of pairWithTicks(TOPICS.labels, labelSets, ticks, epochNs)) {
    expect(set.header.frame_id === WORLD_FRAME, `${what}: frame_id "${set.header.frame_id}", expected "${WORLD_FRAME}"`);
    for (const [row, label, where] of byAnchor(what, set.labels, (l) => l.anchor_id, tick.rows)) {
      expect(label.los === (row.los === 1), `${where}: los ${label.los}, expected ${row.los === 1}`);
      const condition = CONDITION_CODES[row.condition];
      expect(label.condition === condition, `${where}: condition ${label.condition}, expected ${condition} (${row.condition})`);
      expectNear(`${where} range_m`, label.range_m, row.range_m, RANGE_TOLERANCE_M);
      expectNear(`${where} true_range_m`, label.true_range_m, row.true_range_m, RANGE_TOLERANCE_M);
      ++count;
    }
  }
  return count;
}

function checkTfStatic(messages, ticks) {
  checkTimes(TOPICS.tfStatic, messages, (m) => m.transforms.map((t) => t.header.stamp));
  const frames = new Map();
  for (const t of messages.flatMap((m) => m.message.transforms)) {
    const what = `${TOPICS.tfStatic} frame ${t.child_frame_id}`;
    const match = /^uwb_anchor_(\d+)$/.exec(t.child_frame_id);
    expect(match !== null, `${what}: expected child_frame_id uwb_anchor_<id>`);
    expect(t.header.frame_id === WORLD_FRAME, `${what}: parent "${t.header.frame_id}", expected "${WORLD_FRAME}"`);
    expect(!frames.has(Number(match[1])), `${what}: listed twice`);
    frames.set(Number(match[1]), t.transform.translation);
  }
  for (const row of ticks.flatMap((tick) => tick.rows)) {
    const p = frames.get(row.anchor_id);
    const what = `${TOPICS.tfStatic} anchor_${row.anchor_id}`;
    expect(p !== undefined, `${what}: missing (anchor heard at CSV line ${row.line})`);
    expectNear(`${what} x`, p.x, row.anchor_x, RANGE_TOLERANCE_M);
    expectNear(`${what} y`, p.y, row.anchor_y, RANGE_TOLERANCE_M);
    expectNear(`${what} z`, p.z, row.anchor_z, RANGE_TOLERANCE_M);
  }
  return frames.size;
}

// /tf, when the bag has it (uwbsim's do): one message per tick, map -> base_link -> the tag frame, composing
// to the CSV's tag position; the tag frame named the same throughout. Returns the tag frame ("" without /tf).
function checkTf(messages, ticks, epochNs) {
  if (messages === undefined) return "";
  checkTimes(TF_TOPIC, messages, (m) => m.transforms.map((t) => t.header.stamp));
  let tagFrame;
  for (const [tick, tf, what] of pairWithTicks(TF_TOPIC, messages, ticks, epochNs)) {
    expect(tf.transforms.length === 2, `${what}: ${tf.transforms.length} transforms, expected 2`);
    const [base, tag] = tf.transforms;
    expect(base.header.frame_id === WORLD_FRAME && base.child_frame_id === BASE_FRAME,
           `${what}: first transform ${base.header.frame_id} -> ${base.child_frame_id}, expected ${WORLD_FRAME} -> ${BASE_FRAME}`);
    expect(tag.header.frame_id === BASE_FRAME, `${what}: second transform's parent ${tag.header.frame_id}, expected ${BASE_FRAME}`);
    tagFrame ??= tag.child_frame_id;
    expect(tag.child_frame_id === tagFrame, `${what}: tag frame ${tag.child_frame_id}, expected ${tagFrame} as before`);
    // p_WT = t_WB + R(q_WB) p_BT, with R(q) v = v + 2 w (u x v) + 2 u x (u x v) for q = (u, w).
    const q = base.transform.rotation, t = base.transform.translation, v = tag.transform.translation;
    const cross = (a, b) => ({ x: a.y * b.z - a.z * b.y, y: a.z * b.x - a.x * b.z, z: a.x * b.y - a.y * b.x });
    const uv = cross(q, v), uuv = cross(q, uv);
    const p = { x: t.x + v.x + 2 * (q.w * uv.x + uuv.x), y: t.y + v.y + 2 * (q.w * uv.y + uuv.y),
                z: t.z + v.z + 2 * (q.w * uv.z + uuv.z) };
    const row = tick.rows[0];
    expectNear(`${what} tag x`, p.x, row.tag_x, RANGE_TOLERANCE_M);
    expectNear(`${what} tag y`, p.y, row.tag_y, RANGE_TOLERANCE_M);
    expectNear(`${what} tag z`, p.z, row.tag_z, RANGE_TOLERANCE_M);
  }
  return tagFrame;
}

await main("check_bag", async () => {
  const args = parseArgs(process.argv.slice(2), USAGE, ["bag", "csv"], { package: DEFAULT_PACKAGE, "epoch-ns": "0" });
  const epochNs = parseEpochNs(args["epoch-ns"]);
  const ticks = readTicks(args.csv);
  const expectedSchemas = {
    [TOPICS.nodeFrame2]: `${args.package}/msg/LinktrackNodeframe2`,
    [TOPICS.groundTruth]: "geometry_msgs/msg/PoseStamped",
    [TOPICS.labels]: "uwbsim_msgs/msg/RangeLabels",
    [TOPICS.tfStatic]: "tf2_msgs/msg/TFMessage",
    [TF_TOPIC]: "tf2_msgs/msg/TFMessage",
  };
  try {
    const { byTopic, count, compression } = await readBag(args.bag, expectedSchemas);
    const frames = checkNodeFrames(byTopic[TOPICS.nodeFrame2], ticks, epochNs);
    checkGroundTruth(byTopic[TOPICS.groundTruth], ticks, epochNs);
    const labels = checkLabels(byTopic[TOPICS.labels], ticks, epochNs);
    const anchors = checkTfStatic(byTopic[TOPICS.tfStatic], ticks);
    const tagFrame = checkTf(byTopic[TF_TOPIC], ticks, epochNs);
    const tf = tagFrame ? `, ${ticks.length} ${TF_TOPIC} ${WORLD_FRAME} -> ${BASE_FRAME} -> ${tagFrame}` : `, no ${TF_TOPIC}`;
    return `check_bag: OK ${args.bag}: ${count} messages (chunks ${compression.join("+")}): ${frames.heard} NodeFrame2 ` +
           `with nodes (+${frames.empty} empty), ${ticks.length} poses, ${labels} labels, ${anchors} anchors in ` +
           `${TOPICS.tfStatic}${tf}; all match ${args.csv}`;
  } catch (error) {
    throw new Failure(`FAIL ${args.bag}: ${error.message}`);
  }
});
