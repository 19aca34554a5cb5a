// Checks a Foxglove layout (config/foxglove/*.json) against a run's MCAP file: every topic a
// panel names is a channel of the file, and every message path a plot or state panel names
// ("/lv/state.speed_mps") is a property of that channel's JSON schema. A layout that names a
// topic or field the file lacks shows empty panels in Foxglove, which no one notices until a
// run matters.
//
//   node tests/viewers/layout_check.mjs LAYOUT.json FILE.mcap
// Exit status 1 with every mismatch on stderr, 2 for a usage error.

import { open, readFile } from "node:fs/promises";

import { McapIndexedReader } from "@mcap/core";
import { decompress } from "fzstd";

const [layoutPath, mcapPath] = process.argv.slice(2);
if (!layoutPath || !mcapPath || process.argv.length > 4) {
  console.error("usage: node tests/viewers/layout_check.mjs LAYOUT.json FILE.mcap");
  process.exit(2);
}

const layout = JSON.parse(await readFile(layoutPath, "utf8"));
const handle = await open(mcapPath, "r");
const size = BigInt((await handle.stat()).size);
const reader = await McapIndexedReader.Initialize({
  readable: {
    size: async () => size,
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      await handle.read(buffer, 0, buffer.length, Number(offset));
      return buffer;
    },
  },
  decompressHandlers: { zstd: (buffer, n) => decompress(buffer, new Uint8Array(Number(n))) },
});

const schemaOf = new Map();
for (const channel of reader.channelsById.values()) {
  const schema = reader.schemasById.get(channel.schemaId);
  schemaOf.set(channel.topic, schema ? JSON.parse(new TextDecoder().decode(schema.data)) : null);
}

const failures = [];
const referenced = [];
function topic(panel, name) {
  referenced.push(name);
  if (!schemaOf.has(name)) failures.push(`${panel}: topic ${name} is not in ${mcapPath}`);
}
function path(panel, value) {
  const dot = value.indexOf(".");
  const name = dot < 0 ? value : value.slice(0, dot);
  topic(panel, name);
  const schema = schemaOf.get(name);
  if (dot < 0 || !schema) return;
  let node = schema;
  for (const field of value.slice(dot + 1).split(".")) {
    node = node?.properties?.[field];
    if (node === undefined) {
      failures.push(`${panel}: ${value}: ${name}'s schema has no field ${field}`);
      return;
    }
  }
}

for (const [id, config] of Object.entries(layout.configById ?? {})) {
  if (config.imageMode?.imageTopic) topic(id, config.imageMode.imageTopic);
  for (const name of Object.keys(config.topics ?? {})) topic(id, name);
  for (const p of config.paths ?? []) path(id, p.value);
  if (config.topicPath) path(id, config.topicPath);
}
// Every panel the layout arranges is configured, and every configured panel arranged.
const placed = new Set();
(function walk(node) {
  if (typeof node === "string") placed.add(node);
  else if (node) { walk(node.first); walk(node.second); }
})(layout.layout);
for (const id of Object.keys(layout.configById ?? {})) {
  if (!placed.has(id)) failures.push(`panel ${id} is configured but not in the layout`);
}
for (const id of placed) {
  if (!(id in (layout.configById ?? {}))) failures.push(`panel ${id} is placed but not configured`);
}
await handle.close();
if (failures.length > 0) {
  for (const f of failures) console.error(`layout_check: ${f}`);
  process.exit(1);
}
console.log(`layout_check: ${layoutPath}: ${placed.size} panels, ${referenced.length} topic and ` +
            `field references, all in ${mcapPath}`);
