// run_onnx.mjs MODEL CSV FEATURE_NAMES [--min-rows N] [--tolerance T]
// Runs an ONNX model exported by `uwbsim export` with ONNX Runtime's Node.js binding on the rows of a CSV
// written by `uwbsim classify --with-features`: the input `features` [N, F] is built from the columns
// feature_<name>, in the order of FEATURE_NAMES (comma-separated, the model's metadata feature_names), and
// the output `p_los` is compared with the CSV's p_los column (uwbsim's own C++ model). Then the same rows
// with the feature columns in reverse order must give other P(LOS) (the comparison sees a wrong order).
// Prints one `run_onnx: OK ...` line with the runtime version, the row count and the max abs difference;
// exits 1 with one `run_onnx: FAIL ...` line otherwise.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import ort from "onnxruntime-node";

function fail(message) {
  console.error(`run_onnx: FAIL ${message}`);
  process.exit(1);
}

const args = process.argv.slice(2);
if (args.length < 3) fail("usage: run_onnx.mjs MODEL CSV FEATURE_NAMES [--min-rows N] [--tolerance T]");
const [modelPath, csvPath, featureList] = args;
let minRows = 1;
let tolerance = 1e-5;
for (let i = 3; i < args.length; i += 2) {
  if (args[i] === "--min-rows") minRows = Number(args[i + 1]);
  else if (args[i] === "--tolerance") tolerance = Number(args[i + 1]);
  else fail(`unknown flag ${args[i]}`);
}
const names = featureList.split(",");

// uwbsim's CSVs have no quoted fields.
const lines = readFileSync(csvPath, "utf8").split("\n").filter((line) => line.length > 0);
const header = lines[0].split(",");
const column = (name) => {
  const k = header.indexOf(name);
  if (k < 0) fail(`${csvPath}: no column ${name} (header: ${lines[0]})`);
  return k;
};
const featureColumns = names.map((name) => column(`feature_${name}`));
const pColumn = column("p_los");
const rows = lines.length - 1;
if (rows < minRows) fail(`${csvPath}: ${rows} rows, expected at least ${minRows}`);

const width = names.length;
const x = new Float32Array(rows * width);
const expected = new Float64Array(rows);
for (let i = 0; i < rows; ++i) {
  const fields = lines[i + 1].split(",");
  for (let j = 0; j < width; ++j) x[i * width + j] = Number(fields[featureColumns[j]]);
  expected[i] = Number(fields[pColumn]);
}

const session = await ort.InferenceSession.create(modelPath);
if (session.inputNames.join() !== "features" || session.outputNames.join() !== "p_los") {
  fail(`${modelPath}: inputs ${session.inputNames}, outputs ${session.outputNames}, expected features and p_los`);
}

async function maxAbsDiff(input) {
  const out = await session.run({ features: new ort.Tensor("float32", input, [rows, width]) });
  const p = out.p_los;
  if (p.dims.join() !== `${rows},1`) fail(`p_los has shape [${p.dims}], expected [${rows}, 1]`);
  let max = 0;
  for (let i = 0; i < rows; ++i) {
    const d = Math.abs(p.data[i] - expected[i]);
    if (!(d <= max)) max = d;  // NaN wins
  }
  return max;
}

const diff = await maxAbsDiff(x);
const version = createRequire(import.meta.url)("onnxruntime-node/package.json").version;
if (!(diff <= tolerance)) {
  fail(`onnxruntime-node ${version} vs uwbsim classify on ${rows} rows: max abs diff ${diff.toExponential(3)} > ${tolerance}`);
}
const reversed = new Float32Array(rows * width);
for (let i = 0; i < rows; ++i) {
  for (let j = 0; j < width; ++j) reversed[i * width + j] = x[i * width + (width - 1 - j)];
}
const reversedDiff = await maxAbsDiff(reversed);
if (!(reversedDiff > 100 * tolerance)) {
  fail(`the features in reverse order give the same P(LOS) (max abs diff ${reversedDiff}): the check cannot see the order`);
}
console.log(
  `run_onnx: OK onnxruntime-node ${version} ran ${modelPath} on ${rows} rows x ${width} features (${names}): ` +
    `max abs diff vs uwbsim classify ${diff.toExponential(3)} (<= ${tolerance}); reversed feature order: ${reversedDiff.toFixed(3)}`,
);
