// What check_bag.mjs and write_bag.mjs share: flags, uwbsim's measurement CSV grouped into ticks, the
// tick-time rule, the bag's topics, and the decompressors/compressors of MCAP chunks.
import { readFileSync } from "node:fs";
import { open } from "node:fs/promises";
import zstd from "@foxglove/wasm-zstd";
import lz4 from "lz4js";

export const TOPICS = {
  nodeFrame2: "/nlink_linktrack_nodeframe2",
  groundTruth: "/uwb/ground_truth",
  labels: "/uwb/labels",
  tfStatic: "/tf_static",
};
// Written by uwbsim (not by every recorder): the robot's frames per tick, map -> base_link -> the tag frame.
export const TF_TOPIC = "/tf";
export const BASE_FRAME = "base_link";
export const DEFAULT_PACKAGE = "nlink_parser_ros2_interfaces";
export const WORLD_FRAME = "map";
// core::Condition's values, by the names the CSV's condition column uses ("" is unknown).
export const CONDITION_CODES = { "": 0, los: 1, nlos_soft: 2, nlos_hard: 3 };

// Thrown for every bad input or mismatch: main() prints its message as the one line of a failure.
export class Failure extends Error {}

// Positional arguments and --name value flags; a flag not in `defaults` is refused. --help prints `usage`.
export function parseArgs(argv, usage, positionalNames, defaults) {
  const flags = { ...defaults };
  const positional = [];
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === "--help") {
      console.log(`usage: ${usage}`);
      process.exit(0);
    }
    if (argv[i].startsWith("--")) {
      const name = argv[i].slice(2);
      if (!(name in defaults)) throw new Failure(`unknown flag --${name} (usage: ${usage})`);
      if (i + 1 >= argv.length) throw new Failure(`--${name} needs a value`);
      flags[name] = argv[++i];
    } else {
      positional.push(argv[i]);
    }
  }
  if (positional.length !== positionalNames.length) {
    throw new Failure(`expected ${positionalNames.length} arguments, got ${positional.length} (usage: ${usage})`);
  }
  positionalNames.forEach((name, i) => (flags[name] = positional[i]));
  return flags;
}

export function parseEpochNs(text) {
  if (!/^\d+$/.test(text)) throw new Failure(`--epoch-ns ${text}: expected an integer >= 0`);
  return BigInt(text);
}

// A decimal t_s ("12.340") in nanoseconds, exactly as printed (no float rounding).
export function secondsTextToNs(text) {
  const match = /^(\d+)(?:\.(\d{1,9})\d*)?$/.exec(text);
  if (!match) throw new Failure(`t_s ${text}: expected a decimal number of seconds >= 0`);
  return BigInt(match[1]) * 1000000000n + BigInt((match[2] ?? "").padEnd(9, "0"));
}

// The timing rule: the tick at t_s is at epoch + round(t_s * 1e9) ns, in every log time, publish time and
// header stamp.
export const tickTimeNs = (epochNs, tSecondsText) => epochNs + secondsTextToNs(tSecondsText);

const NUMERIC = ["anchor_id", "range_m", "rx_rssi_dbm", "fp_rssi_dbm", "los", "true_range_m", "anchor_x",
  "anchor_y", "anchor_z", "tag_x", "tag_y", "tag_z", "tag_yaw"];

// uwbsim's measurement CSV (core/measurement_csv.h) as ticks: [{t_s (its text), rows: [...]}] in file
// order, one per distinct t_s, each row with the numeric columns above parsed and condition as its text.
export function readTicks(csvPath) {
  const lines = readFileSync(csvPath, "utf8").split("\n").filter((line) => line.length > 0);
  const columns = lines[0].split(",");
  for (const name of ["t_s", "condition", ...NUMERIC]) {
    if (!columns.includes(name)) throw new Failure(`${csvPath}: no column ${name}`);
  }
  const ticks = [];
  lines.slice(1).forEach((line, i) => {
    const fields = line.split(",");
    const row = { line: i + 2 };
    columns.forEach((name, c) => (row[name] = NUMERIC.includes(name) ? Number(fields[c]) : fields[c]));
    if (ticks.length === 0 || ticks[ticks.length - 1].t_s !== row.t_s) ticks.push({ t_s: row.t_s, rows: [] });
    ticks[ticks.length - 1].rows.push(row);
  });
  if (ticks.length === 0) throw new Failure(`${csvPath}: no data rows`);
  return ticks;
}

// Chunk codecs: zstd through the zstd library compiled to WebAssembly, lz4 (frame format) in plain JS.
export async function decompressHandlers() {
  await zstd.isLoaded;
  return {
    zstd: (data, size) => zstd.decompress(data, Number(size)),
    lz4: (data, size) => Uint8Array.from(lz4.decompress(data, Number(size))),
  };
}

export async function chunkCompressor(name) {
  if (name === "none") return undefined;
  if (name === "zstd") {
    await zstd.isLoaded;
    return (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) });
  }
  if (name === "lz4") return (data) => ({ compression: "lz4", compressedData: Uint8Array.from(lz4.compress(data)) });
  throw new Failure(`--compression ${name}: expected zstd, lz4 or none`);
}

// Runs `body`, prints the line it returns, and turns any error (a Failure, or one of a library's, e.g.
// @mcap/core's on a CRC mismatch) into one line on stderr and exit status 1.
export async function main(program, body) {
  try {
    console.log(await body());
  } catch (error) {
    console.error(`${program}: ${String(error.message ?? error).replace(/\s*\n\s*/g, " ")}`);
    process.exit(1);
  }
}

// An IReadable over a file handle.
export async function fileReadable(path) {
  const handle = await open(path, "r");
  const { size } = await handle.stat();
  return {
    handle,
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      await handle.read(buffer, 0, buffer.length, Number(offset));
      return buffer;
    },
  };
}
