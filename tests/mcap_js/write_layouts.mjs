// write_layouts.mjs OUT_DIR
//
// Writes the same small bag with @mcap/core's McapWriter under every combination of its layout options
// (statistics, summary offsets, chunks, chunk / message / metadata / attachment indexes, repeated schemas and
// channels: 512 combinations), one file per distinct byte layout, OUT_DIR/layout-NNN.mcap, and
// OUT_DIR/cut.mcap: a bag cut short after its schema and channel, before its first message. Each bag holds 6
// messages on one channel at nanosecond times a double cannot hold, two Metadata records between them (with
// a chunk size of 1 byte, every message is its own chunk, so the metadata lies between chunks) and one
// Attachment. Prints one line: the number of layouts and the expected facts, for bag_info_layouts_test.sh.
import { createHash } from "node:crypto";
import { writeFileSync } from "node:fs";
import { McapWriter } from "@mcap/core";
import { Failure, main } from "./common.mjs";

export const T0_NS = 1700000000123456789n;           // the first message
export const STEP_NS = 1000000001n;                  // between messages
export const ATTACHMENT = { name: "calib.yaml", mediaType: "application/yaml", logTime: 1700000002500000007n,
                            createTime: 1699999999999999999n, data: new TextEncoder().encode("tag_z_m: 0.8\n") };
const OPTIONS = ["useStatistics", "useSummaryOffsets", "useChunks", "useChunkIndex", "useMessageIndex",
                 "useMetadataIndex", "useAttachmentIndex", "repeatSchemas", "repeatChannels"];

// An IWritable collecting the bytes in memory.
function memoryWritable() {
  const parts = [];
  let position = 0n;
  return {
    parts,
    position: () => position,
    write: async (buffer) => {
      parts.push(Buffer.from(buffer));
      position += BigInt(buffer.byteLength);
    },
    bytes: () => Buffer.concat(parts),
  };
}

// The bag; `cutBeforeFirstMessage` returns the bytes written before the first message instead.
async function writeBag(options, cutBeforeFirstMessage) {
  const writable = memoryWritable();
  const writer = new McapWriter({ writable, ...options, chunkSize: 1 });
  await writer.start({ profile: "ros2", library: "tests/mcap_js/write_layouts.mjs (@mcap/core)" });
  const schemaId = await writer.registerSchema({ name: "std_msgs/msg/String", encoding: "ros2msg",
                                                 data: new TextEncoder().encode("string data\n") });
  const channelId = await writer.registerChannel({ topic: "/chatter", schemaId, messageEncoding: "cdr",
                                                   metadata: new Map() });
  const cdr = Uint8Array.from([0, 1, 0, 0, 3, 0, 0, 0, 104, 105, 0]);  // "hi"
  let sequence = 0;
  const message = async () => {
    const time = T0_NS + BigInt(sequence) * STEP_NS;
    await writer.addMessage({ channelId, sequence: sequence++, logTime: time, publishTime: time, data: cdr });
  };
  if (cutBeforeFirstMessage) {
    // A schema and a channel reach the file with the first message (chunked or not): write them loose.
    const loose = memoryWritable();
    const plain = new McapWriter({ writable: loose, useChunks: false });
    await plain.start({ profile: "ros2", library: "tests/mcap_js/write_layouts.mjs (@mcap/core)" });
    const id = await plain.registerSchema({ name: "std_msgs/msg/String", encoding: "ros2msg",
                                            data: new TextEncoder().encode("string data\n") });
    const ch = await plain.registerChannel({ topic: "/chatter", schemaId: id, messageEncoding: "cdr", metadata: new Map() });
    await plain.addMessage({ channelId: ch, sequence: 0, logTime: T0_NS, publishTime: T0_NS, data: cdr });
    await plain.end();
    const bytes = loose.bytes();
    // The Schema and Channel records precede the first Message record: cut at the Message's opcode (0x05).
    let cut = 8;  // after the magic
    while (cut < bytes.length && bytes[cut] !== 0x05) cut += 9 + Number(bytes.readBigUInt64LE(cut + 1));
    if (cut >= bytes.length) throw new Failure("no Message record found to cut before");
    return bytes.subarray(0, cut);
  }
  await message();
  await message();
  await writer.addMetadata({ name: "first", metadata: new Map([["scene", "office"], ["seed", "3"]]) });
  await message();
  await message();
  await writer.addAttachment(ATTACHMENT);
  await message();
  await writer.addMetadata({ name: "second", metadata: new Map([["epoch_ns", String(T0_NS)]]) });
  await message();
  await writer.end();
  return writable.bytes();
}

await main("write_layouts", async () => {
  if (process.argv.length !== 3) throw new Failure("usage: write_layouts.mjs OUT_DIR");
  const out = process.argv[2];
  const seen = new Set();
  for (let bits = 0; bits < 2 ** OPTIONS.length; ++bits) {
    const options = Object.fromEntries(OPTIONS.map((name, i) => [name, Boolean(bits & (1 << i))]));
    const bytes = await writeBag(options, false);
    const hash = createHash("sha256").update(bytes).digest("hex");
    if (seen.has(hash)) continue;
    seen.add(hash);
    const on = OPTIONS.filter((name) => options[name]).join(",") || "none";
    writeFileSync(`${out}/layout-${String(seen.size).padStart(3, "0")}.mcap`, bytes);
    writeFileSync(`${out}/layout-${String(seen.size).padStart(3, "0")}.options`, `${on}\n`);
  }
  writeFileSync(`${out}/cut.mcap`, await writeBag({}, true));
  return `write_layouts: wrote ${seen.size} layouts of ${2 ** OPTIONS.length} option sets and cut.mcap into ${out}`;
});
