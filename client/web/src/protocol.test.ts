// protocol.ts is a hand-written mirror of the server's protocol (session/, protocol.hpp). The
// server's wire output is held to the golden files in tests/session/golden (wire_golden_test);
// this holds the mirror to the same files, so that neither can change without the other: every
// golden file must be an instance of the type the web client reads or writes it as.

import { readdirSync, readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { describe, expect, it } from "vitest";
import { checkJson, compileTypes } from "./testing/type_check";

const here = dirname(fileURLToPath(import.meta.url));
const GOLDEN_DIR = join(here, "../../../tests/session/golden");

// Each golden file by the start of its name: the type of protocol.ts it is, and for a WebSocket
// message the `type` it must carry (so that a welcome file cannot pass as another message).
const KINDS: { prefix: string; type: string; message?: string }[] = [
  { prefix: "welcome-", type: "ServerMessage", message: "welcome" },
  { prefix: "state-", type: "ServerMessage", message: "state" },
  { prefix: "inspect-", type: "ServerMessage", message: "inspect" },
  { prefix: "cdp-map-", type: "ServerMessage", message: "cdp_map" },
  { prefix: "end-", type: "ServerMessage", message: "end" },
  { prefix: "error-", type: "ServerMessage", message: "error" },
  { prefix: "pong", type: "ServerMessage", message: "pong" },
  { prefix: "hello-", type: "ClientMessage", message: "hello" },
  { prefix: "action", type: "ClientMessage", message: "action" },
  { prefix: "control-", type: "ClientMessage", message: "control" },
  { prefix: "ping", type: "ClientMessage", message: "ping" },
  { prefix: "ask-open", type: "ClientMessage", message: "open" }, // the planner debugger's questions
  { prefix: "ask-what-if", type: "ClientMessage", message: "what_if" },
  { prefix: "ask-breakpoints", type: "ClientMessage", message: "breakpoints" },
  { prefix: "answer-decision", type: "ServerMessage", message: "decision" }, // and the answers
  { prefix: "answer-subtree", type: "ServerMessage", message: "subtree" },
  { prefix: "answer-what-if", type: "ServerMessage", message: "what_if" },
  { prefix: "answer-case", type: "ServerMessage", message: "case" },
  { prefix: "answer-breakpoints", type: "ServerMessage", message: "breakpoints" },
  { prefix: "break-", type: "ServerMessage", message: "break" },
  { prefix: "maps", type: "MapSummary[]" }, // GET /api/maps
  { prefix: "room-request", type: "RoomRequest" }, // POST /api/rooms
  { prefix: "room-info", type: "RoomInfo" }, // its answer
  { prefix: "rooms", type: "RoomListing[]" }, // GET /api/rooms
];

// The types as TypeScript reads them: each entry's type, given a name to look it up by.
const aliases = [...new Set(KINDS.map((k) => k.type))];
const alias = (type: string) => `T${aliases.indexOf(type)}`;
const table = compileTypes(
  `import type * as P from "./protocol";\n` +
    aliases.map((t) => `export type ${alias(t)} = ${t.replace(/\b[A-Z]\w*/g, "P.$&")};`).join("\n"),
  here,
);

const files = readdirSync(GOLDEN_DIR)
  .filter((f) => f.endsWith(".json"))
  .sort();

describe("protocol.ts against the server's golden messages", () => {
  it("finds the golden files, and knows the type of each", () => {
    expect(files.length).toBeGreaterThan(0);
    const unclear = files.filter((f) => KINDS.filter((k) => f.startsWith(k.prefix)).length !== 1);
    expect(unclear, "golden files without exactly one entry in KINDS").toEqual([]);
  });

  for (const kind of KINDS) {
    const matching = files.filter((f) => f.startsWith(kind.prefix));
    it(`has a golden file for ${kind.prefix}*`, () => expect(matching).not.toEqual([]));
    for (const file of matching) {
      it(`${file} is a ${kind.type}${kind.message ? ` of type "${kind.message}"` : ""}`, () => {
        const value = JSON.parse(readFileSync(join(GOLDEN_DIR, file), "utf8"));
        if (kind.message) expect(value.type, `${file}: $.type`).toBe(kind.message);
        expect(checkJson(table, alias(kind.type), value).map((e) => `${file}: ${e}`)).toEqual([]);
      });
    }
  }
});
