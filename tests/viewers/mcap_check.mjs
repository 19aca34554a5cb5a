// Checks an MCAP file with an independent reader (@mcap/core's McapIndexedReader, the library
// Foxglove's own tools use) against what the file should hold:
//
//   node tests/viewers/mcap_check.mjs FILE.mcap EXPECTED.json
//   node tests/viewers/mcap_check.mjs --list FILE.mcap   (the file's own channels and counts)
//
// EXPECTED.json:
//   {"channels": [{"topic": "/lv/state", "schema_name": "cyclops.TruckState",
//                  "schema_encoding": "jsonschema", "message_encoding": "json", "messages": 300}],
//    "start_ns": 0, "end_ns": 29900000000}
// or a simulated run's summary.json, whose "viewer" object is that expectation (cyclops-sim run
// --mcap writes it from what the run gave its viewer, counted apart from the file's writer).
// start_ns and end_ns (the first and last log time) are optional; as numbers they must be exact
// (at most 2^53 - 1), larger ones are written as decimal strings ("1718000000000000000").
//
// Checked: every channel's topic, schema name and encodings and its message count, both ways
// (no channel missing, none extra), the counts against the file's own Statistics; every JSON
// message parses, and has its jsonschema's top-level required properties; a schema named
// foxglove.* has only properties Foxglove's own schema (@foxglove/schemas) has, with compatible
// types; a seek to the middle of the time range returns the first message at or after it and
// reads fewer chunks than the file has. Prints the time to open the file (read its summary) and
// the seek's as `BENCH mcap_open_ms <v> ms` and `BENCH mcap_seek_ms <v> ms`. Exit status 1 with
// every mismatch on stderr, 2 for a usage error.

import { open, readFile } from "node:fs/promises";
import { performance } from "node:perf_hooks";

import * as foxgloveJsonSchemas from "@foxglove/schemas/jsonschema.js";
import { McapIndexedReader } from "@mcap/core";
import { decompress } from "fzstd";

const MAX_ERRORS_PER_CHANNEL = 5;

class Failures {
  constructor(file) {
    this.file = file;
    this.list = [];
  }
  add(message) {
    this.list.push(message);
  }
  fatal(message) {
    this.add(message);
    this.exit();
  }
  exit() {
    if (this.list.length > 0) {
      for (const message of this.list) {
        console.error(`mcap_check: ${this.file}: ${message}`);
      }
      process.exit(1);
    }
  }
}

// @mcap/core's IReadable on a file handle; remembers its reads so that the seek's can be counted.
class FileReadable {
  constructor(handle, sizeBytes) {
    this.handle = handle;
    this.sizeBytes = sizeBytes;
    this.reads = [];
  }
  async size() {
    return this.sizeBytes;
  }
  async read(offset, length) {
    if (offset < 0n || length < 0n || offset + length > this.sizeBytes) {
      throw new Error(`read of ${length} bytes at ${offset} is outside the ${this.sizeBytes}-byte file`);
    }
    this.reads.push([offset, length]);
    const buffer = new Uint8Array(Number(length));
    let done = 0;
    while (done < buffer.length) {
      const { bytesRead } = await this.handle.read(buffer, done, buffer.length - done,
                                                   Number(offset) + done);
      if (bytesRead === 0) {
        throw new Error(`short read at ${Number(offset) + done}`);
      }
      done += bytesRead;
    }
    return buffer;
  }
}

function usage() {
  console.error("usage: node tests/viewers/mcap_check.mjs FILE.mcap EXPECTED.json\n" +
                "       node tests/viewers/mcap_check.mjs --list FILE.mcap");
  process.exit(2);
}

function parseTime(value, key, failures) {
  if (value === undefined) {
    return undefined;
  }
  if (typeof value === "string" && /^[0-9]+$/.test(value)) {
    return BigInt(value);
  }
  if (Number.isSafeInteger(value) && value >= 0) {
    return BigInt(value);
  }
  failures.fatal(`expectation's ${key} must be a non-negative integer (a decimal string when ` +
                 `above 2^53 - 1), not ${JSON.stringify(value)}`);
  return undefined;
}

async function readExpectation(path, failures) {
  let expected;
  try {
    expected = JSON.parse(await readFile(path, "utf8"));
  } catch (error) {
    failures.fatal(`cannot read the expectation ${path}: ${error.message}`);
  }
  if (expected?.viewer !== undefined && expected?.channels === undefined) {
    expected = expected.viewer;  // a run's summary.json
  }
  if (!Array.isArray(expected?.channels)) {
    failures.fatal(`expectation ${path} has no "channels" array`);
  }
  const byTopic = new Map();
  for (const [i, channel] of expected.channels.entries()) {
    for (const key of ["topic", "schema_name", "schema_encoding", "message_encoding"]) {
      if (typeof channel[key] !== "string") {
        failures.fatal(`expectation's channels[${i}].${key} must be a string`);
      }
    }
    if (!Number.isSafeInteger(channel.messages) || channel.messages < 0) {
      failures.fatal(`expectation's channels[${i}].messages must be a non-negative integer`);
    }
    if (byTopic.has(channel.topic)) {
      failures.fatal(`expectation lists topic ${channel.topic} twice`);
    }
    byTopic.set(channel.topic, channel);
  }
  return {
    byTopic,
    startNs: parseTime(expected.start_ns, "start_ns", failures),
    endNs: parseTime(expected.end_ns, "end_ns", failures),
  };
}

function foxgloveSchemaNamed(name) {
  for (const schema of Object.values(foxgloveJsonSchemas)) {
    if (schema && typeof schema === "object" && schema.title === name) {
      return schema;
    }
  }
  return undefined;
}

function typesOf(schema) {
  if (schema.type === undefined) {
    return undefined;
  }
  return Array.isArray(schema.type) ? schema.type : [schema.type];
}

// Ours may leave out Foxglove's properties but not add any; an integer fits where Foxglove has
// a number, not the other way round.
function compareWithFoxglove(ours, theirs, path, problems) {
  const ourTypes = typesOf(ours);
  const theirTypes = typesOf(theirs);
  if (ourTypes && theirTypes) {
    for (const type of ourTypes) {
      if (!theirTypes.includes(type) && !(type === "integer" && theirTypes.includes("number"))) {
        problems.push(`${path} is ${type} where Foxglove's is ${theirTypes.join("|")}`);
      }
    }
  }
  if (ours.properties) {
    if (!theirs.properties) {
      problems.push(`${path} has properties where Foxglove's has none`);
    } else {
      for (const [key, sub] of Object.entries(ours.properties)) {
        if (!(key in theirs.properties)) {
          problems.push(`${path}.${key} is not in Foxglove's schema`);
        } else {
          compareWithFoxglove(sub, theirs.properties[key], `${path}.${key}`, problems);
        }
      }
    }
  }
  if (ours.items) {
    if (!theirs.items) {
      problems.push(`${path} has items where Foxglove's has none`);
    } else {
      compareWithFoxglove(ours.items, theirs.items, `${path}[]`, problems);
    }
  }
}

// `--list FILE`: no expectation; the file's own channels and Statistics stand for it (so the
// counts read must still equal the file's statistics), and each channel is printed as
// "TOPIC SCHEMA MESSAGES".
function expectationFromFile(reader) {
  const byTopic = new Map();
  for (const channel of reader.channelsById.values()) {
    const schema = reader.schemasById.get(channel.schemaId);
    byTopic.set(channel.topic, {
      topic: channel.topic,
      schema_name: schema ? schema.name : "",
      schema_encoding: schema ? schema.encoding : "",
      message_encoding: channel.messageEncoding,
      messages: Number(reader.statistics?.channelMessageCounts.get(channel.id) ?? 0n),
    });
  }
  return { byTopic, startNs: undefined, endNs: undefined };
}

async function main() {
  const listing = process.argv[2] === "--list";
  const [filePath, expectedPath] = listing ? [process.argv[3], undefined] : process.argv.slice(2);
  if (!filePath || (!listing && !expectedPath) || process.argv.length > 4) {
    usage();
  }
  const failures = new Failures(filePath);
  let expected = listing ? undefined : await readExpectation(expectedPath, failures);

  const openStart = performance.now();
  let handle;
  try {
    handle = await open(filePath, "r");
  } catch (error) {
    failures.fatal(`cannot open: ${error.message}`);
  }
  const readable = new FileReadable(handle, BigInt((await handle.stat()).size));
  let reader;
  try {
    reader = await McapIndexedReader.Initialize({
      readable,
      decompressHandlers: {
        zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))),
      },
    });
  } catch (error) {
    failures.fatal(`@mcap/core cannot read the summary: ${error.message}`);
  }
  const openMs = performance.now() - openStart;

  const statistics = reader.statistics;
  if (!statistics) {
    failures.fatal("no Statistics record in the summary");
  }
  if (listing) {
    expected = expectationFromFile(reader);
    for (const c of expected.byTopic.values()) {
      console.log(`${c.topic} ${c.schema_name} ${c.messages}`);
    }
  }

  // Channels, both ways.
  const channelsByTopic = new Map();
  for (const channel of reader.channelsById.values()) {
    if (channelsByTopic.has(channel.topic)) {
      failures.add(`topic ${channel.topic} is on two channels (${channelsByTopic.get(channel.topic).id} ` +
                   `and ${channel.id})`);
    }
    channelsByTopic.set(channel.topic, channel);
    if (!expected.byTopic.has(channel.topic)) {
      failures.add(`channel ${channel.topic} is not in the expectation`);
    }
  }
  const schemaOf = new Map();  // channel id -> {name, encoding, parsed jsonschema or undefined}
  for (const channel of reader.channelsById.values()) {
    const schema = channel.schemaId === 0 ? undefined : reader.schemasById.get(channel.schemaId);
    if (channel.schemaId !== 0 && !schema) {
      failures.add(`channel ${channel.topic} names schema ${channel.schemaId}, which the summary lacks`);
    }
    const entry = { name: schema?.name ?? "", encoding: schema?.encoding ?? "", json: undefined };
    if (schema && schema.encoding === "jsonschema") {
      try {
        entry.json = JSON.parse(new TextDecoder().decode(schema.data));
      } catch (error) {
        failures.add(`schema ${schema.name} of ${channel.topic} is not JSON: ${error.message}`);
      }
    }
    schemaOf.set(channel.id, entry);
  }
  for (const [topic, want] of expected.byTopic) {
    const channel = channelsByTopic.get(topic);
    if (!channel) {
      failures.add(`channel ${topic} is missing`);
      continue;
    }
    const schema = schemaOf.get(channel.id);
    const have = {
      schema_name: schema.name,
      schema_encoding: schema.encoding,
      message_encoding: channel.messageEncoding,
    };
    for (const key of Object.keys(have)) {
      if (have[key] !== want[key]) {
        failures.add(`channel ${topic}: ${key} is "${have[key]}", expected "${want[key]}"`);
      }
    }
  }

  // Foxglove's schemas against ours.
  const comparedSchemas = new Set();
  for (const [id, schema] of schemaOf) {
    if (!schema.name.startsWith("foxglove.") || !schema.json || comparedSchemas.has(schema.name)) {
      continue;
    }
    comparedSchemas.add(schema.name);
    const theirs = foxgloveSchemaNamed(schema.name);
    if (!theirs) {
      failures.add(`schema ${schema.name} (channel ${reader.channelsById.get(id).topic}) is not ` +
                   "one of @foxglove/schemas'");
      continue;
    }
    const problems = [];
    compareWithFoxglove(schema.json, theirs, schema.name, problems);
    for (const problem of problems) {
      failures.add(`schema ${problem}`);
    }
  }

  // Every message, in log time order.
  const startNs = expected.startNs ?? statistics.messageStartTime;
  const endNs = expected.endNs ?? statistics.messageEndTime;
  const middleNs = startNs + (endNs - startNs) / 2n;
  const counts = new Map();
  const errorsPerChannel = new Map();
  const messageError = (channel, message) => {
    const n = (errorsPerChannel.get(channel.id) ?? 0) + 1;
    errorsPerChannel.set(channel.id, n);
    if (n <= MAX_ERRORS_PER_CHANNEL) {
      failures.add(`${channel.topic}: ${message}`);
    } else if (n === MAX_ERRORS_PER_CHANNEL + 1) {
      failures.add(`${channel.topic}: more message errors left out`);
    }
  };
  const decoder = new TextDecoder("utf-8", { fatal: true });
  let total = 0n;
  let firstNs;
  let lastNs;
  let previousNs;
  let afterMiddle = 0n;
  let firstAfterMiddle;
  try {
    for await (const message of reader.readMessages()) {
      total += 1n;
      counts.set(message.channelId, (counts.get(message.channelId) ?? 0n) + 1n);
      const t = message.logTime;
      firstNs = firstNs === undefined || t < firstNs ? t : firstNs;
      lastNs = lastNs === undefined || t > lastNs ? t : lastNs;
      if (previousNs !== undefined && t < previousNs) {
        failures.add(`readMessages returned log time ${t} after ${previousNs}`);
      }
      previousNs = t;
      if (t >= middleNs) {
        afterMiddle += 1n;
        firstAfterMiddle ??= message;
      }
      const channel = reader.channelsById.get(message.channelId);
      if (!channel) {
        failures.add(`a message on channel ${message.channelId}, which the summary lacks`);
        continue;
      }
      if (channel.messageEncoding !== "json") {
        continue;
      }
      let value;
      try {
        value = JSON.parse(decoder.decode(message.data));
      } catch (error) {
        messageError(channel, `message at ${t} is not JSON: ${error.message}`);
        continue;
      }
      const schema = schemaOf.get(channel.id)?.json;
      if (schema?.type === "object" && (typeof value !== "object" || value === null ||
                                        Array.isArray(value))) {
        messageError(channel, `message at ${t} is not a JSON object`);
        continue;
      }
      for (const key of schema?.required ?? []) {
        if (!(key in value)) {
          messageError(channel, `message at ${t} lacks required property "${key}"`);
        }
      }
    }
  } catch (error) {
    failures.fatal(`@mcap/core cannot read the messages: ${error.message}`);
  }

  // Counts: the expectation, the messages read, and the file's Statistics agree.
  for (const [topic, want] of expected.byTopic) {
    const channel = channelsByTopic.get(topic);
    if (!channel) {
      continue;
    }
    const read = counts.get(channel.id) ?? 0n;
    const stated = statistics.channelMessageCounts.get(channel.id) ?? 0n;
    if (read !== BigInt(want.messages)) {
      failures.add(`channel ${topic}: ${read} messages, expected ${want.messages}`);
    }
    if (stated !== read) {
      failures.add(`channel ${topic}: Statistics says ${stated} messages, ${read} read`);
    }
  }
  if (statistics.messageCount !== total) {
    failures.add(`Statistics says ${statistics.messageCount} messages, ${total} read`);
  }
  if (total > 0n) {
    if (statistics.messageStartTime !== firstNs || statistics.messageEndTime !== lastNs) {
      failures.add(`Statistics' time range [${statistics.messageStartTime}, ` +
                   `${statistics.messageEndTime}] is not the messages' [${firstNs}, ${lastNs}]`);
    }
    if (expected.startNs !== undefined && expected.startNs !== firstNs) {
      failures.add(`first log time ${firstNs}, expected ${expected.startNs}`);
    }
    if (expected.endNs !== undefined && expected.endNs !== lastNs) {
      failures.add(`last log time ${lastNs}, expected ${expected.endNs}`);
    }
  }

  // A seek to the middle: the right first message, and only the chunks it needs.
  readable.reads = [];
  const chunkStarts = new Map(reader.chunkIndexes.map((index) => [index.chunkStartOffset,
                                                                  index.chunkLength]));
  const seekStart = performance.now();
  const seek = reader.readMessages({ startTime: middleNs });
  const first = await seek.next();
  const seekMs = performance.now() - seekStart;
  const chunksRead = readable.reads.filter(([offset, length]) => chunkStarts.get(offset) === length)
    .length;
  if (total > 0n) {
    if (first.done) {
      failures.add(`a seek to ${middleNs} returned no message`);
    } else {
      if (first.value.logTime < middleNs) {
        failures.add(`a seek to ${middleNs} returned a message at ${first.value.logTime}`);
      }
      if (first.value.logTime !== firstAfterMiddle?.logTime ||
          first.value.channelId !== firstAfterMiddle?.channelId) {
        failures.add(`a seek to ${middleNs} returned the message at ${first.value.logTime} on ` +
                     `channel ${first.value.channelId}, not the one at ${firstAfterMiddle?.logTime}`);
      }
      if (reader.chunkIndexes.length > 1 && chunksRead >= reader.chunkIndexes.length) {
        failures.add(`a seek to ${middleNs} read ${chunksRead} of ${reader.chunkIndexes.length} ` +
                     "chunks for its first message");
      }
      let rest = 1n;
      while (!(await seek.next()).done) {
        rest += 1n;
      }
      if (rest !== afterMiddle) {
        failures.add(`a seek to ${middleNs} returned ${rest} messages, ${afterMiddle} expected`);
      }
    }
  }
  await handle.close();

  console.log(`BENCH mcap_open_ms ${openMs.toFixed(3)} ms`);
  console.log(`BENCH mcap_seek_ms ${seekMs.toFixed(3)} ms`);
  failures.exit();
  console.log(`mcap_check: ${filePath}: ${reader.channelsById.size} channels, ${total} messages, ` +
              `${reader.chunkIndexes.length} chunks (the seek read ${chunksRead}), ` +
              `${comparedSchemas.size} Foxglove schemas compared: as expected`);
}

await main();
