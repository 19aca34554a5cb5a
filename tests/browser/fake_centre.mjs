// A stand-in for cyclops-center, kept as a development and test aid for the dashboard
// (jetson/apps/cyclops-center/dashboard/index.html): it serves the page from the source file,
// uPlot, the HTTP API, and a Foxglove WebSocket server with the channels and JSON fields the
// centre's own serves (/track latched, /trucks, /<name>/state, /events, /center/status,
// /<name>/camera/lane), fed by three made-up trucks driving round the K-Track oval. It is not
// the platoon: the trucks are a few lines of kinematics, so that the page can be built and
// tested (tests/apps/dashboard_browser_fake.sh) without DDS, the simulator or the trucks. The
// camera pictures (camera/*.jpg) are the lane detector's overlays of simulated frames.
//
//   node tests/browser/fake_centre.mjs [--port N] [--speed MPS] [--gap M] [--cameras LV,FV1]
// prints "fake_centre: http://127.0.0.1:PORT foxglove ws://127.0.0.1:WSPORT" once it listens.
// --cameras: the trucks that send /<name>/camera/lane (the rest have perception off).
// Beyond the centre's API, for the test: POST /fake/drop_viewer {"for_s": S} cuts every viewer
// connection and refuses new ones for S seconds, as a centre that went away and came back.

import { readFileSync } from "node:fs";
import http from "node:http";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { parseArgs } from "node:util";

import wsProtocol from "@foxglove/ws-protocol";
import foxgloveSchemas from "@foxglove/schemas/jsonschema.js";
import { WebSocketServer } from "ws";

const { FoxgloveServer } = wsProtocol;
const here = dirname(fileURLToPath(import.meta.url));
const root = join(here, "..", "..");
const pagePath = join(root, "jetson/apps/cyclops-center/dashboard/index.html");
const uplotDist = join(root, "node_modules/uplot/dist");

const { values: args } = parseArgs({
  options: {
    port: { type: "string", default: "0" },
    speed: { type: "string", default: "0.6" },
    gap: { type: "string", default: "1.2" },
    cameras: { type: "string", default: "LV,FV1,FV2" },
  },
});

// The centre's limits (CenterConfig, PlatoonLimits).
const kMaxSpeedMps = 1.5;
const kMinGapM = 0.2;
const kMaxGapM = 5.0;

// The K-Track oval (config/tracks/k_track_oval.yaml): two 7.70 m straights and two R 5.25 m
// semicircles round the centre divider, driven counter-clockwise from (6.00, 0.75) heading east.
const kStraightM = 7.7;
const kRadiusM = 5.25;
const kArcM = Math.PI * kRadiusM;
const kLapM = 2 * kStraightM + 2 * kArcM;
const kLaneM = 0.175; // the inner lane's centre, left of the divider

// The reference line at arc length s, moved `left_m` to its left: {x, y, heading, curvature}.
function pathAt(s, left_m = 0) {
  s = ((s % kLapM) + kLapM) % kLapM;
  let x, y, heading, curvature;
  if (s < kStraightM) {
    [x, y, heading, curvature] = [6.0 + s, 0.75, 0, 0];
  } else if (s < kStraightM + kArcM) {
    const a = -Math.PI / 2 + (s - kStraightM) / kRadiusM;
    [x, y, heading, curvature] = [13.7 + kRadiusM * Math.cos(a), 6.0 + kRadiusM * Math.sin(a),
      a + Math.PI / 2, 1 / kRadiusM];
  } else if (s < 2 * kStraightM + kArcM) {
    [x, y, heading, curvature] = [13.7 - (s - kStraightM - kArcM), 11.25, Math.PI, 0];
  } else {
    const a = Math.PI / 2 + (s - 2 * kStraightM - kArcM) / kRadiusM;
    [x, y, heading, curvature] = [6.0 + kRadiusM * Math.cos(a), 6.0 + kRadiusM * Math.sin(a),
      a + Math.PI / 2, 1 / kRadiusM];
  }
  return { x: x - left_m * Math.sin(heading), y: y + left_m * Math.cos(heading), heading,
    curvature: curvature && curvature / (1 - left_m * curvature) };
}

// The truck's body along the path, from its tandem centre (TruckGeometry's defaults).
const kTractor = { ahead_m: 0.155, length_m: 0.51, width_m: 0.179, height_m: 0.15 };
const kTrailer = { ahead_m: -0.365, length_m: 0.89, width_m: 0.174, height_m: 0.185 };
const kFrontAheadM = 0.41; // front bumper
const kTrailerRearM = -0.81; // trailer's rear face

const wallNow = () => Date.now() / 1000;
const stamp = (t) => ({ sec: Math.floor(t), nsec: Math.round((t % 1) * 1e9) % 1e9 });
const nanos = (t) => BigInt(Math.round(t * 1000)) * 1000000n;

const centre = { speed_mps: Number(args.speed), gap_m: Number(args.gap), estop: false };
const events = [];
const cameraTrucks = new Set(args.cameras.split(",").filter(Boolean));
const trucks = ["LV", "FV1", "FV2"].map((name, id) => ({
  name, id, topic: name.toLowerCase(), s: 4.0 - id * (kFrontAheadM - kTrailerRearM + centre.gap_m),
  speed_mps: 0, reference_mps: 0, gap_m: null, mode: "NORMAL", faults: [], cause: [],
  sequence: 0, last_sent: 0,
}));

// ---- the Foxglove server ------------------------------------------------------------------
const server = new FoxgloveServer({ name: "fake cyclops-center" });
const objectSchema = (title) => JSON.stringify({ title, type: "object" });
const channel = (topic, schemaName, schema) => server.addChannel({
  topic, encoding: "json", schemaName, schemaEncoding: "jsonschema", schema,
});
const sceneSchema = JSON.stringify(foxgloveSchemas.SceneUpdate);
const imageSchema = JSON.stringify(foxgloveSchemas.CompressedImage);
const channels = {
  track: channel("/track", "foxglove.SceneUpdate", sceneSchema),
  trucks: channel("/trucks", "foxglove.SceneUpdate", sceneSchema),
  events: channel("/events", "cyclops.PlatoonEvent", objectSchema("cyclops.PlatoonEvent")),
  status: channel("/center/status", "cyclops.CenterStatus", objectSchema("cyclops.CenterStatus")),
};
for (const t of trucks) {
  t.stateChannel = channel(`/${t.topic}/state`, "cyclops.TruckState",
    objectSchema("cyclops.TruckState"));
  if (cameraTrucks.has(t.name)) {
    t.cameraChannel = channel(`/${t.topic}/camera/lane`, "foxglove.CompressedImage", imageSchema);
    t.jpeg = readFileSync(join(here, "camera", `${t.topic}.jpg`)).toString("base64");
  }
}
const publish = (id, message, t = wallNow()) =>
  server.sendMessage(id, nanos(t), Buffer.from(JSON.stringify(message)));

function trackMessage() {
  const lines = [0.35, 0.0, -0.35].map((left_m) => {
    const points = [];
    for (let s = 0; s < kLapM; s += 0.1) {
      const p = pathAt(s, left_m);
      points.push({ x: p.x, y: p.y, z: 0 });
    }
    points.push(points[0]);
    return {
      type: 0, pose: { position: { x: 0, y: 0, z: 0 }, orientation: { x: 0, y: 0, z: 0, w: 1 } },
      thickness: 0.02, scale_invariant: false, points, color: { r: 1, g: 1, b: 1, a: 1 },
      colors: [], indices: [],
    };
  });
  return { deletions: [], entities: [{ timestamp: stamp(wallNow()), frame_id: "world", id: "track",
    lifetime: { sec: 0, nsec: 0 }, frame_locked: false, metadata: [], lines }] };
}

// /track is latched: each new subscriber gets it at once, on its own subscription.
function sendLatchedTrack(connection, subscriptionId) {
  const payload = Buffer.from(JSON.stringify(trackMessage()));
  const frame = Buffer.alloc(13 + payload.length);
  frame.writeUInt8(0x01, 0);
  frame.writeUInt32LE(subscriptionId, 1);
  frame.writeBigUInt64LE(nanos(wallNow()), 5);
  payload.copy(frame, 13);
  connection.send(frame);
}

const wss = new WebSocketServer({
  host: "127.0.0.1", port: 0,
  handleProtocols: (protocols) => server.handleProtocols(protocols),
});
let refuseViewersUntil = 0;
wss.on("connection", (connection, request) => {
  if (wallNow() < refuseViewersUntil) {
    connection.close(1013, "the fake centre is away");
    return;
  }
  server.handleConnection(connection, `${request.socket.remoteAddress}:${request.socket.remotePort}`);
  connection.on("message", (data, isBinary) => {
    if (isBinary) return;
    let message;
    try {
      message = JSON.parse(data.toString());
    } catch {
      return; // FoxgloveServer reports it
    }
    if (message.op !== "subscribe") return;
    for (const { id, channelId } of message.subscriptions ?? []) {
      if (channelId === channels.track) setImmediate(() => sendLatchedTrack(connection, id));
    }
  });
});
server.on("error", (error) => console.error("fake_centre: foxglove:", error.message));

// ---- the trucks -----------------------------------------------------------------------------
const kModeColours = {
  NORMAL: { r: 0.13, g: 0.77, b: 0.37, a: 1 }, DEGRADED: { r: 0.92, g: 0.7, b: 0.03, a: 1 },
  SAFE_STOP: { r: 0.98, g: 0.45, b: 0.09, a: 1 }, EMERGENCY_STOP: { r: 0.94, g: 0.27, b: 0.27, a: 1 },
};

function addEvent(truck, previous, t) {
  const text = previous === truck.mode ? `${truck.name} in ${truck.mode}`
    : `${truck.name} ${previous} -> ${truck.mode}` +
      (truck.cause.length ? ` (${truck.cause.join("|")})` : "");
  const event = { timestamp: stamp(t), truck: truck.name, truck_id: truck.id, mode: truck.mode,
    previous_mode: previous, faults: truck.faults, cause: truck.cause, text };
  events.push(event);
  if (events.length > 100) events.shift();
  publish(channels.events, event, t);
}

function setMode(mode, fault) {
  const t = wallNow();
  for (const truck of trucks) {
    const previous = truck.mode;
    truck.mode = mode;
    truck.faults = fault ? [fault] : [];
    truck.cause = truck.faults;
    if (mode === "EMERGENCY_STOP") truck.speed_mps = truck.reference_mps = 0;
    if (previous !== mode) addEvent(truck, previous, t);
  }
}

const kTickS = 0.05;
const kLagS = 0.6; // the speed loop's response
const kGapGainPerS = 0.8;
let tick = 0;

function step() {
  const t = wallNow();
  trucks.forEach((truck, i) => {
    const ahead = trucks[i - 1];
    if (ahead) {
      const gap = ((ahead.s + kTrailerRearM - (truck.s + kFrontAheadM)) % kLapM + kLapM) % kLapM;
      truck.gap_m = gap;
    }
    if (centre.estop) {
      truck.reference_mps = truck.speed_mps = 0;
    } else {
      const wanted = ahead ? ahead.reference_mps + kGapGainPerS * (truck.gap_m - centre.gap_m)
        : centre.speed_mps;
      truck.reference_mps = Math.min(Math.max(wanted, 0), kMaxSpeedMps);
      truck.speed_mps += (truck.reference_mps - truck.speed_mps) * kTickS / kLagS;
    }
    truck.s += truck.speed_mps * kTickS;
    const path = pathAt(truck.s, kLaneM);
    // Within a couple of centimetres of the lane, while the law's error e = e_L - L·tanθ is
    // much larger in the curves: the page must tell the two apart.
    truck.lane_offset_m = 0.012 * Math.sin(0.7 * t + i) + 0.004 * Math.sin(2.3 * t + 2 * i);
    truck.lane_keeping_error_m = 0.7 * path.curvature + 0.01 * Math.sin(1.1 * t + i);
    truck.curvature = path.curvature;
    truck.sequence += 1;
    truck.last_sent = t;
    publish(truck.stateChannel, {
      timestamp: stamp(t), truck: truck.name, truck_id: truck.id, sequence: truck.sequence,
      mode: truck.mode, faults: truck.faults, cause: truck.cause,
      speed_mps: truck.speed_mps, reference_mps: truck.reference_mps,
      gap_m: ahead ? truck.gap_m : null, gap_reference_m: ahead ? centre.gap_m : null,
      lane_offset_m: truck.lane_offset_m, lane_keeping_error_m: truck.lane_keeping_error_m,
      target_speed_mps: centre.speed_mps, target_gap_m: centre.gap_m,
      path_curvature_per_m: truck.curvature, stop_platoon: centre.estop,
    }, t);
  });
  if (tick % 2 === 0) publish(channels.trucks, trucksMessage(t), t);
  if (tick % 10 === 0) {
    for (const truck of trucks.filter((k) => k.jpeg)) {
      publish(truck.cameraChannel, { timestamp: stamp(t), frame_id: `${truck.topic}/camera`,
        format: "jpeg", data: truck.jpeg }, t);
    }
  }
  tick += 1;
}

function cube(truck, body, t) {
  const p = pathAt(truck.s + body.ahead_m, kLaneM + truck.lane_offset_m);
  return {
    pose: { position: { x: p.x, y: p.y, z: body.height_m / 2 },
      orientation: { x: 0, y: 0, z: Math.sin(p.heading / 2), w: Math.cos(p.heading / 2) } },
    size: { x: body.length_m, y: body.width_m, z: body.height_m },
    color: kModeColours[truck.mode],
    timestamp: stamp(t),
  };
}

function trucksMessage(t) {
  return { deletions: [], entities: trucks.map((truck) => ({
    timestamp: stamp(t), frame_id: "world", id: truck.name, lifetime: { sec: 0, nsec: 0 },
    frame_locked: false, metadata: [{ key: "mode", value: truck.mode }, { key: "truck", value: truck.name }],
    cubes: [cube(truck, kTractor, t), cube(truck, kTrailer, t)], texts: [],
  })) };
}

function statusMessage(t) {
  return {
    timestamp: stamp(t), targets: { speed_mps: centre.speed_mps, gap_m: centre.gap_m },
    emergency_stop: centre.estop, authenticated: false, unauthenticated_states: 0,
    trucks: trucks.map((truck) => ({ truck: truck.name, truck_id: truck.id,
      age_s: t - truck.last_sent, stale: false, latency_ms: 4.0, samples: truck.sequence,
      missing: 0 })),
  };
}

// ---- the HTTP API -----------------------------------------------------------------------------
function reply(res, status, body) {
  res.writeHead(status, { "Content-Type": "application/json" });
  res.end(JSON.stringify(body));
}

function setTargets(body) {
  let { speed_mps, gap_m } = centre;
  for (const [key, value] of Object.entries(body)) {
    if (key !== "speed_mps" && key !== "gap_m") return `${key}: unknown; speed_mps or gap_m`;
    if (typeof value !== "number") return `${key}: not a number`;
    if (key === "speed_mps") speed_mps = value; else gap_m = value;
  }
  if (!(speed_mps >= 0 && speed_mps <= kMaxSpeedMps)) {
    return `speed_mps: ${speed_mps} is outside 0..${kMaxSpeedMps}`;
  }
  if (!(gap_m >= kMinGapM && gap_m <= kMaxGapM)) {
    return `gap_m: ${gap_m} is outside ${kMinGapM}..${kMaxGapM}`;
  }
  Object.assign(centre, { speed_mps, gap_m });
  return null;
}

const files = {
  "/": () => [readFileSync(pagePath), "text/html; charset=utf-8"],
  "/uplot.js": () => [readFileSync(join(uplotDist, "uPlot.iife.min.js")), "text/javascript; charset=utf-8"],
  "/uplot.css": () => [readFileSync(join(uplotDist, "uPlot.min.css")), "text/css; charset=utf-8"],
};

const httpServer = http.createServer((req, res) => {
  const path = new URL(req.url, "http://x").pathname;
  if (req.method === "GET" && files[path]) {
    const [body, type] = files[path]();
    res.writeHead(200, { "Content-Type": type });
    res.end(body);
  } else if (req.method === "GET" && path === "/api/viewer") {
    reply(res, 200, { foxglove_url: `ws://127.0.0.1:${wss.address().port}` });
  } else if (req.method === "GET" && path === "/api/status") {
    const t = wallNow();
    reply(res, 200, { targets: { speed_mps: centre.speed_mps, gap_m: centre.gap_m },
      emergency_stop: centre.estop, events, trucks: trucks.map((k) => ({ name: k.name,
        truck_id: k.id, mode: k.mode, speed_mps: k.speed_mps, age_s: t - k.last_sent, stale: false })) });
  } else if (req.method === "POST" &&
             ["/api/targets", "/api/estop", "/api/clear", "/fake/drop_viewer"].includes(path)) {
    let text = "";
    req.on("data", (chunk) => { text += chunk; });
    req.on("end", () => {
      if (path === "/api/estop") {
        centre.estop = true;
        setMode("EMERGENCY_STOP", "emergency_stop");
        return reply(res, 200, { emergency_stop: true });
      }
      if (path === "/api/clear") {
        centre.estop = false;
        setMode("NORMAL", null);
        return reply(res, 200, { emergency_stop: false });
      }
      let body;
      try {
        body = JSON.parse(text);
      } catch {
        body = null;
      }
      if (body === null || typeof body !== "object" || Array.isArray(body)) {
        return reply(res, 400, { error: "the body is not a JSON object" });
      }
      if (path === "/fake/drop_viewer") {
        if (!(typeof body.for_s === "number" && body.for_s >= 0)) {
          return reply(res, 400, { error: "for_s: a number of seconds, at least 0" });
        }
        refuseViewersUntil = wallNow() + body.for_s;
        const dropped = wss.clients.size;
        for (const client of wss.clients) client.terminate();
        return reply(res, 200, { dropped });
      }
      const error = setTargets(body);
      return error ? reply(res, 400, { error })
        : reply(res, 200, { speed_mps: centre.speed_mps, gap_m: centre.gap_m });
    });
  } else {
    reply(res, 404, { error: `${req.method} ${path}: not found` });
  }
});

wss.on("listening", () => {
  httpServer.listen(Number(args.port), "127.0.0.1", () => {
    const t = wallNow();
    for (const truck of trucks) addEvent(truck, truck.mode, t); // where each starts
    setInterval(step, kTickS * 1000);
    // On its own clock, as the centre's, so that the ages it reports vary as they do there.
    setInterval(() => publish(channels.status, statusMessage(wallNow())), 200);
    console.log(`fake_centre: http://127.0.0.1:${httpServer.address().port} ` +
      `foxglove ws://127.0.0.1:${wss.address().port}`);
  });
});
