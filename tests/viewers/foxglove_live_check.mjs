// Connects to a live Foxglove WebSocket server with Foxglove's own client
// (@foxglove/ws-protocol's FoxgloveClient over `ws`) and checks what a viewer would see: the
// topics advertised with their schemas, JSON messages arriving on each, fields that change,
// and optionally a service call's answer. Prints what it saw; exits 1 naming the first thing
// that is wrong, 2 on a bad command line.
//
//   node tests/viewers/foxglove_live_check.mjs ws://HOST:PORT
//     [--topic TOPIC]...               required topics (advertised, and messages arrive)
//     [--schema TOPIC=SCHEMA_NAME]...  the topic's expected schema name (implies --topic)
//     [--changes TOPIC:FIELD]...       FIELD (a.b.c for nested) takes >= 2 values (implies --topic)
//     [--call SERVICE=JSON_REQUEST]... calls the service and prints its response
//     [--min-messages N]               messages needed per topic (default 1)
//     [--timeout SECONDS]              for all of it (default 10)

import foxglove from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = foxglove;

function usage(why) {
  console.error(`foxglove_live_check: ${why}`);
  console.error(
    "usage: node foxglove_live_check.mjs ws://HOST:PORT [--topic T]... [--schema T=NAME]... " +
      "[--changes T:FIELD]... [--call SERVICE=JSON]... [--min-messages N] [--timeout S]",
  );
  process.exit(2);
}

function parseArgs(argv) {
  const options = {
    url: undefined,
    topics: new Set(),
    schemas: new Map(),
    changes: [],
    calls: [],
    minMessages: 1,
    timeoutS: 10,
  };
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    if (!arg.startsWith("--")) {
      if (options.url !== undefined) usage(`a second URL '${arg}'`);
      options.url = arg;
      continue;
    }
    const value = argv[++i];
    if (value === undefined) usage(`missing value after ${arg}`);
    const split = (sep, what) => {
      const at = value.indexOf(sep);
      if (at <= 0 || at === value.length - 1) usage(`${arg} takes ${what}, not '${value}'`);
      return [value.slice(0, at), value.slice(at + 1)];
    };
    switch (arg) {
      case "--topic":
        options.topics.add(value);
        break;
      case "--schema": {
        const [topic, name] = split("=", "TOPIC=SCHEMA_NAME");
        options.schemas.set(topic, name);
        options.topics.add(topic);
        break;
      }
      case "--changes": {
        // The topic itself may hold ':' only before the last one.
        const at = value.lastIndexOf(":");
        if (at <= 0 || at === value.length - 1) usage(`--changes takes TOPIC:FIELD, not '${value}'`);
        const topic = value.slice(0, at);
        options.changes.push({ topic, field: value.slice(at + 1), values: new Set() });
        options.topics.add(topic);
        break;
      }
      case "--call": {
        const [service, request] = split("=", "SERVICE=JSON_REQUEST");
        try {
          JSON.parse(request);
        } catch (error) {
          usage(`--call ${service}: the request is not JSON (${error.message})`);
        }
        options.calls.push({ service, request });
        break;
      }
      case "--min-messages":
        options.minMessages = Number(value);
        if (!Number.isInteger(options.minMessages) || options.minMessages < 1) {
          usage(`--min-messages takes a whole number >= 1, not '${value}'`);
        }
        break;
      case "--timeout":
        options.timeoutS = Number(value);
        if (!(options.timeoutS > 0)) usage(`--timeout takes seconds > 0, not '${value}'`);
        break;
      default:
        usage(`unknown option ${arg}`);
    }
  }
  if (options.url === undefined) usage("no URL");
  if (!/^wss?:\/\//.test(options.url)) usage(`the URL must be ws:// or wss://, not '${options.url}'`);
  return options;
}

function fieldOf(message, path) {
  let value = message;
  for (const key of path.split(".")) {
    if (value === null || typeof value !== "object" || !(key in value)) return undefined;
    value = value[key];
  }
  return value;
}

function shorten(text, max = 160) {
  return text.length > max ? `${text.slice(0, max)}...` : text;
}

const options = parseArgs(process.argv.slice(2));
const decoder = new TextDecoder();
const channelsByTopic = new Map();
const servicesByName = new Map();
const seen = new Map(); // topic -> { count, last }
const pendingCalls = new Map(); // callId -> { service, request }
let serverInfo;
let subscribed = false;
let callsSent = false;
let finished = false;

const client = new FoxgloveClient({
  ws: new WebSocket(options.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
});

function report() {
  if (serverInfo) {
    console.log(
      `server: ${serverInfo.name}, capabilities [${serverInfo.capabilities.join(", ")}], ` +
        `session ${serverInfo.sessionId ?? "-"}`,
    );
  }
  for (const [topic, channel] of channelsByTopic) {
    console.log(`advertised: ${topic} (${channel.encoding}, schema ${channel.schemaName})`);
  }
  for (const name of servicesByName.keys()) console.log(`service: ${name}`);
  for (const [topic, { count, last }] of seen) {
    console.log(`messages: ${topic}: ${count}, last ${shorten(last)}`);
  }
  for (const { topic, field, values } of options.changes) {
    console.log(`changes: ${topic} ${field}: ${values.size} values [${shorten([...values].join(", "))}]`);
  }
}

function finish(code, message) {
  if (finished) return;
  finished = true;
  report();
  if (code === 0) console.log(`PASS: ${message}`);
  else console.error(`FAIL: ${message}`);
  client.close();
  process.exit(code);
}

function missing() {
  const absent = [...options.topics].filter((t) => !channelsByTopic.has(t));
  if (absent.length > 0) return `not advertised: ${absent.join(", ")}`;
  const absentServices = options.calls.filter((c) => !servicesByName.has(c.service));
  if (absentServices.length > 0) {
    return `services not advertised: ${absentServices.map((c) => c.service).join(", ")}`;
  }
  const quiet = [...options.topics].filter((t) => (seen.get(t)?.count ?? 0) < options.minMessages);
  if (quiet.length > 0) {
    return `fewer than ${options.minMessages} message(s) on: ${quiet.join(", ")}`;
  }
  const still = options.changes.filter((c) => c.values.size < 2);
  if (still.length > 0) {
    return `never changed: ${still.map((c) => `${c.topic}:${c.field} (${[...c.values].join(", ") || "no value"})`).join(", ")}`;
  }
  if (pendingCalls.size > 0 || (options.calls.length > 0 && !callsSent)) {
    return `no answer from: ${[...pendingCalls.values()].map((c) => c.service).join(", ")}`;
  }
  return undefined;
}

function checkDone() {
  if (missing() === undefined) {
    finish(0, `${options.topics.size} topic(s), ${options.changes.length} changing field(s), ` +
      `${options.calls.length} service call(s)`);
  }
}

function startOnce() {
  if (!subscribed && [...options.topics].every((t) => channelsByTopic.has(t))) {
    for (const [topic, name] of options.schemas) {
      const actual = channelsByTopic.get(topic).schemaName;
      if (actual !== name) finish(1, `${topic} has schema '${actual}', expected '${name}'`);
    }
    const byChannel = new Map();
    for (const topic of options.topics) {
      const channel = channelsByTopic.get(topic);
      byChannel.set(client.subscribe(channel.id), topic);
      seen.set(topic, { count: 0, last: "" });
    }
    client.on("message", ({ subscriptionId, data }) => {
      const topic = byChannel.get(subscriptionId);
      if (topic === undefined) return finish(1, `a message for unknown subscription ${subscriptionId}`);
      const text = decoder.decode(data);
      let message;
      try {
        message = JSON.parse(text);
      } catch (error) {
        return finish(1, `a message on ${topic} is not JSON (${error.message}): ${shorten(text)}`);
      }
      const entry = seen.get(topic);
      entry.count++;
      entry.last = text;
      for (const change of options.changes) {
        if (change.topic !== topic) continue;
        const value = fieldOf(message, change.field);
        if (value === undefined) {
          return finish(1, `a message on ${topic} has no field ${change.field}: ${shorten(text)}`);
        }
        change.values.add(JSON.stringify(value));
      }
      checkDone();
    });
    subscribed = true;
  }
  if (!callsSent && options.calls.every((c) => servicesByName.has(c.service))) {
    callsSent = true;
    options.calls.forEach((call, callId) => {
      pendingCalls.set(callId, call);
      client.sendServiceCallRequest({
        serviceId: servicesByName.get(call.service).id,
        callId,
        encoding: "json",
        data: new TextEncoder().encode(call.request),
      });
    });
  }
  checkDone();
}

client.on("error", (error) => finish(1, `connection to ${options.url}: ${error.message ?? error}`));
client.on("close", (event) =>
  finish(1, `the server closed the connection (code ${event?.code ?? "?"}) before the checks passed: ${missing()}`),
);
client.on("serverInfo", (info) => {
  serverInfo = info;
});
client.on("status", (status) => console.log(`status (level ${status.level}): ${status.message}`));
client.on("advertise", (channels) => {
  for (const channel of channels) {
    channelsByTopic.set(channel.topic, channel);
    if (channel.encoding !== "json" && options.topics.has(channel.topic)) {
      finish(1, `${channel.topic} is encoded '${channel.encoding}', this check reads JSON`);
    }
  }
  startOnce();
});
client.on("advertiseServices", (services) => {
  for (const service of services) servicesByName.set(service.name, service);
  startOnce();
});
client.on("serviceCallResponse", ({ callId, encoding, data }) => {
  const call = pendingCalls.get(callId);
  if (!call) return finish(1, `a service response for unknown call ${callId}`);
  const text = decoder.decode(data);
  console.log(`call ${call.service} ${call.request} -> (${encoding}) ${text}`);
  pendingCalls.delete(callId);
  checkDone();
});
client.on("serviceCallFailure", ({ callId, message }) => {
  const call = pendingCalls.get(callId);
  finish(1, `service call ${call?.service ?? callId} ${call?.request ?? ""} failed: ${message}`);
});

setTimeout(() => finish(1, `after ${options.timeoutS} s: ${missing() ?? "?"}`), options.timeoutS * 1000);
