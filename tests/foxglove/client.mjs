// The live view's test client (tests/live.rs): the real Foxglove WebSocket client
// library (@foxglove/ws-protocol) over `ws`, decoding every CDR channel with
// @foxglove/rosmsg + @foxglove/rosmsg2-serialization, as Foxglove's ROS 2 parser does.
//
// node client.mjs --url ws://127.0.0.1:PORT --out FILE [--timeout-ms N] --client SPEC...
// SPEC: `full` (subscribes to every channel, reads everything until the server
// closes), `leave:N` (leaves after N messages), `stall` (subscribes, then stops
// reading its socket), `late:MS` (connects MS ms after the others, then as `full`).
// FILE gets one JSON document: per client, the advertised channels, every message
// (topic, log time in ns as a string, payload in hex) and the decoding results.
import { writeFileSync } from "node:fs";
import wsProtocol from "@foxglove/ws-protocol";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import WebSocket from "ws";

// A CommonJS package: its named exports are on the default one.
const { FoxgloveClient } = wsProtocol;

const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : dflt;
};
const url = opt("--url");
const out = opt("--out");
const timeoutMs = Number(opt("--timeout-ms", "120000"));
const specs = args.flatMap((a, i) => (a === "--client" ? [args[i + 1]] : []));

// The SDK's server speaks the spec's v1 protocol under the subprotocol name
// foxglove.sdk.v1; the library's own name is offered too.
const SUBPROTOCOLS = [FoxgloveClient.SUPPORTED_SUBPROTOCOL, "foxglove.sdk.v1"];

const hex = (data) => Buffer.from(data.buffer, data.byteOffset, data.byteLength).toString("hex");

function run(spec) {
  const [kind, n] = spec.split(":");
  const record = {
    spec,
    subprotocol: null,
    channels: [],
    messages: [],
    decoded: 0,
    jsonDecoded: 0,
    otherDecoded: 0,
    errors: [],
    closed: false,
  };
  return new Promise((resolve) => {
    const start = () => {
      const ws = new WebSocket(url, SUBPROTOCOLS);
      const client = new FoxgloveClient({ ws });
      const bySub = new Map();
      let done = false;
      const finish = () => {
        if (!done) {
          done = true;
          resolve(record);
        }
      };
      ws.on("open", () => {
        record.subprotocol = ws.protocol;
      });
      client.on("error", (e) => record.errors.push(`client: ${e?.message ?? e}`));
      client.on("close", () => {
        record.closed = true;
        finish();
      });
      client.on("advertise", (channels) => {
        for (const ch of channels) {
          record.channels.push({
            id: ch.id,
            topic: ch.topic,
            encoding: ch.encoding,
            schemaName: ch.schemaName,
            schemaEncoding: ch.schemaEncoding,
          });
          let decode;
          try {
            if (ch.encoding === "cdr" && ch.schemaEncoding === "ros2msg") {
              const reader = new MessageReader(parse(ch.schema, { ros2: true }));
              decode = (data) => {
                reader.readMessage(data);
                record.decoded += 1;
              };
            } else if (ch.encoding === "json") {
              JSON.parse(ch.schema);
              decode = (data) => {
                JSON.parse(new TextDecoder().decode(data));
                record.jsonDecoded += 1;
              };
            } else {
              decode = () => {
                record.otherDecoded += 1;
              };
            }
          } catch (e) {
            record.errors.push(`schema of ${ch.topic}: ${e.message}`);
            continue;
          }
          const sub = client.subscribe(ch.id);
          bySub.set(sub, { topic: ch.topic, decode, cdr: ch.encoding === "cdr" });
        }
        if (kind === "stall") {
          // Subscribed; now it stops reading: the server's queue for it fills.
          // Its record ends here; the paused connection stays open until exit.
          setTimeout(() => {
            ws._socket?.pause();
            finish();
          }, 50);
        }
      });
      client.on("message", ({ subscriptionId, timestamp, data }) => {
        const s = bySub.get(subscriptionId);
        if (!s) return;
        try {
          s.decode(data);
        } catch (e) {
          record.errors.push(`decoding ${s.topic}: ${e.message}`);
        }
        record.messages.push({ topic: s.topic, t: timestamp.toString(), hex: s.cdr ? hex(data) : "" });
        if (kind === "leave" && record.messages.length >= Number(n)) {
          client.close();
          finish();
        }
      });
      setTimeout(() => {
        record.errors.push("timeout");
        try {
          client.close();
        } catch {}
        finish();
      }, timeoutMs);
    };
    if (kind === "late") setTimeout(start, Number(n));
    else start();
  });
}

const records = await Promise.all(specs.map(run));
writeFileSync(out, JSON.stringify({ clients: records }));
process.exit(0);
