// dump_schemas.mjs BAG OUT.json: every schema of an MCAP file as the official reader (@mcap/core's indexed
// reader) gives it, written as JSON [{name, encoding, data}] with data as text, for checkers in other
// languages (rosidl_check.py: Debian's ROS 2 IDL parser).
import { writeFileSync } from "node:fs";
import { McapIndexedReader } from "@mcap/core";
import { Failure, decompressHandlers, fileReadable, main, parseArgs } from "./common.mjs";

const USAGE = "dump_schemas.mjs BAG OUT.json";

main("dump_schemas", async () => {
  const { BAG: bag, "OUT.json": out } = parseArgs(process.argv.slice(2), USAGE, ["BAG", "OUT.json"], {});
  const readable = await fileReadable(bag);
  try {
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: await decompressHandlers() });
    const schemas = [...reader.schemasById.values()].map((s) => ({
      name: s.name, encoding: s.encoding, data: new TextDecoder().decode(s.data),
    }));
    if (schemas.length === 0) throw new Failure(`${bag}: no schema`);
    writeFileSync(out, JSON.stringify(schemas, null, 1));
    return `dump_schemas: ${schemas.length} schemas of ${bag} -> ${out}`;
  } finally {
    await readable.handle.close();
  }
});
