// A whole participant run of a study in a real browser (docs/study.md): from the participant's
// link through consent, instructions, a practice game, the comprehension check (failed once),
// the two trials, the questionnaire and the debrief to the completion code; a reload in a game
// and on a stage lands the participant where they were; a held key steps at its pace; nothing the
// browser is sent names a condition or a seeker's method; two participants get the two
// counterbalanced orders; the export has a row per trial with its condition and outcome.
//
//   CDP_STUDY_FILE  the study (default: tests/web/study-two-conditions.yaml)

import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { execFile } from "node:child_process";
import { existsSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { TOKEN, holdKey, launchBrowser, screenshots, startServer, stepsForHold } from "./harness.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, "../../..");
const studyFile = resolve(process.env.CDP_STUDY_FILE ?? join(repo, "tests/web/study-two-conditions.yaml"));
const bin = process.env.CDP_SERVER ?? join(repo, "build/bin/cdp-server");
const STUDY = "e2e-two-conditions";
const CONDITIONS = ["seeker-a", "seeker-b"];
const METHOD_OF = { "seeker-a": "cdp", "seeker-b": "distance", practice: "random" };
const STEP_LIMIT = 12;
const P1 = "P-e2e-1";
const P2 = "P-e2e-2";

// What must never reach a participant: the conditions' names and the seekers' methods. The
// pages' text holds none of the words at all; the JSON the browser is sent holds no method
// field and no method as a value (map names such as small-dense-room and words such as
// "distances" do not match).
const PAGE_SECRETS = /seeker-a|seeker-b|\bdistance\b|\bcdp\b|cdp-watch|"method"/i;
const WIRE_SECRETS = /seeker-a|seeker-b|"method"|\bdistance\b|cdp-watch|"cdp"|"condition"|"condition_order"/;

// The binary may be rebuilt while the tests run: wait for it to be back.
async function waitForBinary() {
  for (let i = 0; i < 120 && !existsSync(bin); i++) await new Promise((ok) => setTimeout(ok, 500));
}

let server;
let browser;
before(async () => {
  await waitForBinary();
  server = await startServer({ args: ["--study", studyFile, "--maps", join(repo, "maps")] });
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

const studyLink = (pid) => `${server.url}study/?participant=${encodeURIComponent(pid)}`;

// Everything a participant's browser gets: each page's text at each stage, each /api/ answer,
// each WebSocket frame. The answers are read on their way in (a route), not from the "response"
// event: a body the page navigates away from at once (Ready's answer, which opens the game) is
// dropped before that event's text() can read it.
async function recorder(page) {
  const seen = { pages: [], api: [], apiResponses: [], frames: [], errors: [] };
  page.on("pageerror", (e) => seen.errors.push(e.message));
  await page.route("**/api/**", async (route) => {
    let response;
    try {
      response = await route.fetch();
    } catch {
      return; // the page went away meanwhile: nothing reached it
    }
    const body = await response.text();
    seen.api.push({ url: route.request().url(), body });
    await route.fulfill({ response, body }).catch(() => {});
  });
  page.on("response", (res) => {
    if (new URL(res.url()).pathname.startsWith("/api/")) seen.apiResponses.push(res.url());
  });
  page.on("websocket", (ws) => ws.on("framereceived", ({ payload }) => seen.frames.push(String(payload))));
  seen.snap = async (where) => {
    const text = await page.evaluate(() => `${document.title}\n${document.body.innerText}`);
    seen.pages.push({ where, text });
    return text;
  };
  seen.check = async () => {
    assert.ok(seen.apiResponses.length > 0);
    assert.ok(seen.api.length >= seen.apiResponses.length, "every /api/ answer the page got was read");
    for (const { where, text } of seen.pages)
      assert.doesNotMatch(text, PAGE_SECRETS, `the page at ${where} names a condition or method`);
    for (const { url, body } of seen.api) assert.doesNotMatch(body, WIRE_SECRETS, `${url} answered ${body}`);
    for (const frame of seen.frames) assert.doesNotMatch(frame, WIRE_SECRETS, `a WebSocket frame: ${frame}`);
    assert.deepEqual(seen.errors, [], "no script errors");
  };
  return seen;
}

// The study page at a stage: its text recorded, and its screenshot when named.
async function atStage(page, seen, stage, shot) {
  await page.waitForSelector(`main#study[data-stage="${stage}"]`, { timeout: 15000 });
  await page.waitForLoadState("networkidle");
  const text = await seen.snap(`study:${stage}`);
  if (shot) await page.screenshot({ path: join(screenshots, `study-${shot}.png`), fullPage: true });
  return text;
}

const viewOf = (page) =>
  page.$eval("#view", (v) => ({
    step: Number(v.dataset.step),
    status: v.dataset.status,
    outcome: v.dataset.outcome,
    sent: Number(v.dataset.actionsSent ?? 0),
    errors: Number(v.dataset.errors ?? 0),
  }));

// Presses a key and waits for the server's answer: the next step, the end, or a refusal (an
// illegal move). True when the game moved on. (As play.test.mjs.)
async function pressAndWait(page, key) {
  const before = await viewOf(page);
  await page.keyboard.press(key);
  await page.waitForFunction(
    (b) => {
      const v = document.getElementById("view");
      return Number(v.dataset.step) > b.step || v.dataset.status === "ended" || Number(v.dataset.errors ?? 0) > b.errors;
    },
    before,
    { timeout: 10000 },
  );
  const now = await viewOf(page);
  return now.step > before.step || now.status === "ended";
}

// A person who walks about: forward while they can, else turns; illegal moves are refused and
// the next key is tried. The game is lock-step, so it ends within its step limit.
async function playToEnd(page, seen, where, shot) {
  const keys = ["KeyW", "KeyW", "KeyQ", "KeyW", "KeyE", "KeyA", "KeyW", "KeyD", "KeyS", "Space"];
  let pressed = 0;
  for (let guard = 0; guard < 200; guard++) {
    const v = await viewOf(page);
    if (v.status === "ended") break;
    await pressAndWait(page, keys[pressed++ % keys.length]);
    if (pressed === 3) {
      await seen.snap(`${where}:playing`);
      if (shot) await page.screenshot({ path: join(screenshots, `study-${shot}.png`) });
    }
  }
  await page.waitForSelector("#end:not([hidden])", { timeout: 10000 });
  const v = await viewOf(page);
  assert.ok(v.outcome === "caught" || v.outcome === "escaped", `${where}: outcome ${v.outcome}`);
  assert.ok(v.step >= 1 && v.step <= STEP_LIMIT, `${where}: ended at step ${v.step}`);
  if (v.outcome === "escaped") assert.equal(v.step, STEP_LIMIT, `${where}: an escape is at the step limit`);
  return v;
}

// The play page opened from a gate, in study mode: the way out is Continue, back to the study.
async function openedGame(page, seen, pid, step = 0) {
  await page.waitForURL(/\/play\/\?/, { timeout: 15000 });
  await page.waitForSelector(`#view[data-step="${step}"]`, { timeout: 15000 });
  const url = new URL(page.url());
  assert.equal(url.searchParams.get("study"), "1");
  assert.equal(url.searchParams.get("participant"), pid);
  assert.ok(url.searchParams.get("room"), "the play page is on the trial's room");
  assert.equal(await page.isHidden("#home-link"), true, "no way to the lobby in a study");
  await seen.snap("play:start");
  return url.searchParams.get("room");
}

async function continueFromEnd(page, seen, pid, where) {
  await seen.snap(`${where}:end`);
  assert.equal((await page.textContent("#end-link")).trim(), "Continue");
  const href = new URL(await page.$eval("#end-link", (a) => a.href));
  assert.equal(href.pathname, "/study/");
  assert.equal(href.searchParams.get("participant"), pid);
  await page.click("#end-link");
  await page.waitForURL(/\/study\/\?/, { timeout: 15000 });
}

async function operatorStatus() {
  const res = await fetch(new URL("/api/study/status", server.url), { headers: { Authorization: `Bearer ${TOKEN}` } });
  assert.equal(res.status, 200);
  return res.json();
}

// RFC 4180 CSV, as the export writes it: CRLF rows, quoted fields where needed.
function parseCsv(text) {
  const rows = [];
  let row = [];
  let field = "";
  let quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') field += text[i++];
      else if (c === '"') quoted = false;
      else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ",") (row.push(field), (field = ""));
    else if (c === "\n") (row.push(field.replace(/\r$/, "")), rows.push(row), (row = []), (field = ""));
    else field += c;
  }
  if (field !== "" || row.length) (row.push(field), rows.push(row));
  const [header, ...body] = rows;
  return body.map((r) => Object.fromEntries(header.map((h, i) => [h, r[i] ?? ""])));
}

function exportTrials(db) {
  return new Promise((ok, fail) =>
    execFile(
      bin,
      ["export", "--db", db, "--study", STUDY, "--table", "trials", "--format", "csv"],
      { timeout: 20000 },
      (err, stdout, stderr) => (err ? fail(new Error(`export: ${err.message}\n${stderr}`)) : ok(stdout)),
    ),
  );
}

test("a participant's whole run, from the link to the completion code", async () => {
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 } });
  const page = await context.newPage();
  const seen = await recorder(page);

  // Consent.
  await page.goto(studyLink(P1));
  let text = await atStage(page, seen, "consent", "consent");
  assert.match(text, /This is a short test of the study pages/);
  assert.match(await page.textContent("#study-title"), /Hide and seek with a robot/);
  assert.equal(await page.isVisible("#consent-decline"), true);
  await page.click("#consent-agree");

  // Instructions, with the keys, and no notice yet.
  text = await atStage(page, seen, "instructions", "instructions");
  assert.match(text, /You are the hider/);
  assert.equal(await page.$("#check-notice"), null);
  assert.equal(await page.isVisible(".study-keys"), true);
  await page.click("#instructions-continue");

  // The practice's gate; a reload shows the same stage.
  text = await atStage(page, seen, "practice");
  assert.match(await page.textContent(".study-trial-label"), /^Practice trial 1 of 1$/);
  await page.reload();
  text = await atStage(page, seen, "practice", "practice");
  assert.match(await page.textContent(".study-trial-label"), /^Practice trial 1 of 1$/);
  assert.equal(await page.isVisible("#trial-ready"), true);
  await page.click("#trial-ready");

  // The practice game, played to its end.
  await openedGame(page, seen, P1);
  assert.match(await page.textContent("#room-label"), /crossroad/);
  await playToEnd(page, seen, "practice", "play");
  await page.screenshot({ path: join(screenshots, "study-play-end.png") });
  await continueFromEnd(page, seen, P1, "practice");

  // The check, answered wrong: back to the instructions, with the notice.
  text = await atStage(page, seen, "check", "check");
  assert.match(text, /What does one key press do\?/);
  assert.equal(await page.isDisabled("#check-submit"), true, "nothing chosen: no submit");
  await page.click('label[for="check-0-1"]');
  assert.equal(await page.isEnabled("#check-submit"), true);
  await page.click("#check-submit");
  text = await atStage(page, seen, "instructions", "check-notice");
  assert.equal(
    (await page.textContent("#check-notice")).trim(),
    "Some answers were not right; please read the instructions again.",
  );
  assert.match(text, /You are the hider/);
  await page.click("#instructions-continue");

  // The check again, answered right.
  await atStage(page, seen, "check");
  assert.equal(await page.$("#check-notice"), null);
  await page.click('label[for="check-0-0"]');
  await page.click("#check-submit");

  // Trial 1 of 2: its gate, then the game, where a held key steps at its pace.
  text = await atStage(page, seen, "trial", "trial");
  assert.match(await page.textContent(".study-trial-label"), /^Trial 1 of 2$/);
  await page.click("#trial-ready");
  const room1 = await openedGame(page, seen, P1);
  assert.match(await page.textContent("#room-label"), /small-dense-room/);
  // Space (stay) is always legal: a tap of 20 or 150 ms is one step, a 400 ms hold two (the
  // press, and one repeat after 300 ms).
  for (const [ms, steps] of [
    [20, 1],
    [150, 1],
    [400, 2],
  ]) {
    const before = await viewOf(page);
    assert.equal(before.status, "running", `the game runs before the ${ms} ms hold`);
    const held = await holdKey(page, "Space", ms);
    const allowed = stepsForHold(held);
    if (held < ms + 50) assert.ok(allowed.has(steps), `a ${ms} ms hold should play ${steps}`);
    await page.waitForFunction(
      (b) => {
        const v = document.getElementById("view");
        return Number(v.dataset.step) >= b || v.dataset.status === "ended";
      },
      before.step + Math.min(...allowed),
      { timeout: 10000 },
    );
    await page.waitForTimeout(700); // longer than a repeat's interval: nothing more may come
    const after = await viewOf(page);
    assert.notEqual(after.status, "ended", `the game ended during the ${ms} ms hold (step ${after.step})`);
    const what = `a ${ms} ms hold of Space (${held.toFixed(0)} ms as the page saw it)`;
    assert.ok(allowed.has(after.step - before.step), `${what} played ${after.step - before.step} step(s), not ${[...allowed]}`);
    assert.equal(after.sent - before.sent, after.step - before.step, `${what}: a step per action sent`);
  }
  await playToEnd(page, seen, "trial 1");
  await continueFromEnd(page, seen, P1, "trial 1");

  // Trial 2 of 2: a reload in the middle of the game rejoins it at the same step.
  await atStage(page, seen, "trial");
  assert.match(await page.textContent(".study-trial-label"), /^Trial 2 of 2$/);
  await page.click("#trial-ready");
  const room2 = await openedGame(page, seen, P1);
  assert.notEqual(room2, room1, "each trial has its own room");
  for (let i = 0; i < 3; i++) assert.ok(await pressAndWait(page, "Space"), "Space plays a step");
  const mid = await viewOf(page);
  assert.equal(mid.step, 3);
  assert.equal(mid.status, "running", "the game is still on after 3 steps");
  const label = await page.textContent("#room-label");
  await page.reload();
  await page.waitForFunction(() => Number(document.getElementById("view").dataset.step) >= 0, null, { timeout: 15000 });
  const resumed = await viewOf(page);
  assert.equal(resumed.step, mid.step, "the reloaded page is at the same step");
  assert.equal(resumed.status, "running");
  assert.equal(new URL(page.url()).searchParams.get("room"), room2);
  assert.equal(await page.textContent("#room-label"), label);
  await seen.snap("trial 2:resumed");
  // The participant opens their link again mid-game: the gate offers the game they left, which
  // goes on at the same step.
  await page.goto(studyLink(P1));
  await atStage(page, seen, "trial");
  assert.match(await page.textContent(".study-trial-label"), /^Trial 2 of 2$/);
  assert.equal(await page.$("#trial-ready"), null, "no new game while this one is on");
  await page.click("#trial-continue");
  assert.equal(await openedGame(page, seen, P1, mid.step), room2);
  assert.ok(await pressAndWait(page, "Space"), "the resumed game takes the next step");
  assert.equal((await viewOf(page)).step, mid.step + 1);
  await playToEnd(page, seen, "trial 2");
  await continueFromEnd(page, seen, P1, "trial 2");

  // The questionnaire: the required items first, the text one optional.
  text = await atStage(page, seen, "questionnaire", "questionnaire");
  assert.match(text, /How hard did you try/);
  assert.match(text, /\(optional\)/);
  assert.equal(await page.isDisabled("#questionnaire-submit"), true);
  assert.match(await page.textContent("#questionnaire-missing"), /Please answer question 1/);
  await page.click('label[for="item-0-4"]');
  assert.match(await page.textContent("#questionnaire-missing"), /Please answer question 2/);
  await page.click('label[for="item-1-1"]');
  assert.equal(await page.textContent("#questionnaire-missing"), "");
  assert.equal(await page.isEnabled("#questionnaire-submit"), true, "the optional item may stay blank");
  await page.click("#questionnaire-submit");

  // Debrief, then the code; a reload of the last page shows it again.
  text = await atStage(page, seen, "debrief", "debrief");
  assert.match(text, /Thank you for taking part in this test run/);
  await page.click("#debrief-finish");
  text = await atStage(page, seen, "done", "done");
  assert.equal((await page.textContent("#completion-code")).trim(), "E2E-DONE");
  await page.reload();
  await atStage(page, seen, "done");
  assert.equal((await page.textContent("#completion-code")).trim(), "E2E-DONE");

  await seen.check();
  assert.ok(seen.frames.some((f) => f.includes('"welcome"')), "the WebSocket frames were recorded");
  assert.ok(seen.api.some((a) => a.url.includes("/api/study/participants/")), "the API answers were recorded");
  await context.close();
});

test("two participants get the two counterbalanced orders", async () => {
  const context = await browser.newContext();
  const page = await context.newPage();
  const seen = await recorder(page);
  await page.goto(studyLink(P2));
  await atStage(page, seen, "consent");
  await seen.check();
  await context.close();

  const status = await operatorStatus();
  assert.equal(status.study, STUDY);
  const byId = Object.fromEntries(status.participants.map((p) => [p.participant, p]));
  assert.ok(byId[P1] && byId[P2], `both participants are registered: ${JSON.stringify(status.participants)}`);
  assert.equal(byId[P1].stage, "done");
  assert.equal(byId[P2].stage, "consent");
  for (const pid of [P1, P2]) assert.deepEqual([...byId[pid].condition_order].sort(), CONDITIONS);
  assert.notDeepEqual(byId[P1].condition_order, byId[P2].condition_order, "the two orders differ");
  // The patterns the pages are checked with do find what only the operator may see.
  assert.match(JSON.stringify(status), WIRE_SECRETS);
  const rooms = await fetch(new URL("/api/rooms", server.url), { headers: { Authorization: `Bearer ${TOKEN}` } });
  assert.match(await rooms.text(), WIRE_SECRETS);
  // Without the token the status is not given.
  assert.equal((await fetch(new URL("/api/study/status", server.url))).status, 401);
});

test("the export has one row per trial, with its condition and outcome", async () => {
  const status = await operatorStatus();
  const orderOf = Object.fromEntries(status.participants.map((p) => [p.participant, p.condition_order]));
  const rows = parseCsv(await exportTrials(server.db));
  for (const r of rows) assert.equal(r.study, STUDY);

  const p1 = rows.filter((r) => r.participant === P1).sort((a, b) => Number(a.trial) - Number(b.trial));
  assert.equal(p1.length, 3, `P1's rows: ${JSON.stringify(p1)}`);
  const expected = ["practice", ...orderOf[P1]];
  p1.forEach((r, i) => {
    assert.equal(Number(r.trial), i);
    assert.equal(r.practice, i === 0 ? "true" : "false", `trial ${i}'s practice`);
    assert.equal(r.condition, expected[i], `trial ${i}'s condition`);
    assert.equal(r.method, METHOD_OF[expected[i]], `trial ${i}'s method`);
    assert.equal(r.map, i === 0 ? "crossroad" : "small-dense-room");
    assert.ok(r.outcome === "caught" || r.outcome === "escaped", `trial ${i}'s outcome: ${r.outcome}`);
    assert.equal(r.caught, String(r.outcome === "caught"));
    assert.equal(r.attempts, "1", `trial ${i} was played once (the reload is the same attempt)`);
    const steps = Number(r.steps);
    assert.ok(steps >= 1 && steps <= STEP_LIMIT, `trial ${i}'s steps: ${r.steps}`);
  });

  const p2 = rows.filter((r) => r.participant === P2).sort((a, b) => Number(a.trial) - Number(b.trial));
  assert.equal(p2.length, 3, `P2's rows: ${JSON.stringify(p2)}`);
  const expected2 = ["practice", ...orderOf[P2]];
  p2.forEach((r, i) => {
    assert.equal(r.condition, expected2[i]);
    assert.equal(r.practice, i === 0 ? "true" : "false");
    assert.equal(r.outcome, "", "not played");
    assert.equal(r.attempts, "0");
  });
});
