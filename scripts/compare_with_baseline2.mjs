// The half of scripts/compare-with-baseline2 that speaks to the server: makes the games, waits
// for their ends, and asks Baseline 2's what-if of every planning decision.
import { writeFileSync } from "node:fs";

const [url, token, mapList, seedCount, out] = process.argv.slice(2);
const ws_url = url.replace(/^http/, "ws") + "ws";
const headers = { Authorization: `Bearer ${token}`, "Content-Type": "application/json" };

async function mapsAndStrategies() {
  const maps = await (await fetch(url + "api/maps")).json();
  const wanted = mapList.split(",");
  return maps.filter((m) => wanted.includes(m.name));
}

async function makeRoom(map, strategy, seed) {
  const body = { map, method: "cdp", hider: "simulated", strategy, seed, step_period_ms: 0 };
  const r = await fetch(url + "api/rooms", { method: "POST", headers, body: JSON.stringify(body) });
  if (!r.ok) throw new Error(`POST /api/rooms: ${r.status} ${await r.text()}`);
  return (await r.json()).code;
}

// Every planning decision of an ended room, with Baseline 2's what-if.
function questionRoom(room) {
  return new Promise((done, fail) => {
    const ws = new WebSocket(ws_url);
    const answers = [];
    let planned = null;
    ws.onopen = () => ws.send(JSON.stringify({ type: "hello", version: 1, role: "inspector", room, token }));
    ws.onerror = () => fail(new Error(`room ${room}: the connection failed`));
    ws.onmessage = (e) => {
      const m = JSON.parse(e.data);
      if (m.type === "welcome") {
        if (m.status !== "ended") return setTimeout(() => { ws.close(); questionRoom(room).then(done, fail); }, 200);
        planned = m.history.filter((h) => h.mode === "plan").map((h) => h.step);
        if (planned.length === 0) { ws.close(); done([]); }
        for (const step of planned) ws.send(JSON.stringify({ type: "what_if", id: step, step, method: "distance" }));
      } else if (m.type === "what_if") {
        answers.push(m);
        if (answers.length === planned.length) { ws.close(); done(answers); }
      } else if (m.type === "error") {
        ws.close();
        fail(new Error(`room ${room}: ${m.code}: ${m.message}`));
      }
    };
  });
}

const lines = [];
const summary = [];
for (const map of await mapsAndStrategies()) {
  let decisions = 0, differ = 0;
  for (const strategy of map.strategies) {
    for (let seed = 1; seed <= Number(seedCount); seed++) {
      const room = await makeRoom(map.name, strategy, seed);
      for (const a of await questionRoom(room)) {
        const cdp = a.compare[0].action;
        const b2 = a.plan.action;
        decisions++;
        differ += cdp !== b2;
        lines.push(JSON.stringify({ map: map.name, strategy, seed, room, step: a.step, cdp, baseline2: b2, compare: a.compare }));
      }
    }
  }
  summary.push({ map: map.name, games: map.strategies.length * Number(seedCount), decisions, differ });
  process.stderr.write(`${map.name}: ${differ} of ${decisions} decisions would be Baseline 2's otherwise\n`);
}
writeFileSync(`${out}/decisions.jsonl`, lines.join("\n") + "\n");
const rows = summary.map((s) => `| ${s.map} | ${s.games} | ${s.decisions} | ${s.differ} | ${(100 * s.differ / Math.max(1, s.decisions)).toFixed(1)}% |`);
writeFileSync(`${out}/summary.md`, [
  "# The cdp seeker's planning decisions against Baseline 2's on the same state",
  "",
  `Command: \`scripts/compare-with-baseline2 ${mapList} ${seedCount}\`. Games of the cdp seeker against simulated hiders (every strategy, seeds 1..${seedCount}); for each planning decision, the action Baseline 2's planner takes on the same state, belief and horizon.`,
  "",
  "| map | games | planning decisions | Baseline 2 acts otherwise | share |",
  "| --- | --: | --: | --: | --: |",
  ...rows,
  "",
].join("\n"));
