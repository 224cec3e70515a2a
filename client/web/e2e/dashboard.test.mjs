// The operator's study dashboard in a real browser (docs/web-client.md): two participants
// registered and one of them in a game, driven through the study's API; their rows, the game's
// live card and its Watch link (the inspector opens in a new tab with the stored token); the
// trials' download; a dropped connection as an alert; aborting the game, after a confirm, leaves
// the trial to be played again. Without the token the page shows only its form; the lobby links
// to the page only when the server runs a study.
//
//   CDP_STUDY_FILE  the study (default: tests/web/study-two-conditions.yaml)

import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { existsSync, readFileSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { TOKEN, launchBrowser, screenshots, startServer } from "./harness.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, "../../..");
const studyFile = resolve(process.env.CDP_STUDY_FILE ?? join(repo, "tests/web/study-two-conditions.yaml"));
const bin = process.env.CDP_SERVER ?? join(repo, "build/bin/cdp-server");
const STUDY = "e2e-two-conditions";
const P1 = "P-dash-1";
const P2 = "P-dash-2";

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

// The participant's side of the study's API, as their study page calls it.
async function study(pid, action, body) {
  const path = `/api/study/participants/${encodeURIComponent(pid)}${action ? `/${action}` : ""}`;
  const post = { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) };
  const res = await fetch(new URL(path, server.url), body === undefined ? {} : post);
  const answer = await res.json();
  assert.equal(res.status, 200, `${path}: ${JSON.stringify(answer)}`);
  return answer;
}

// RFC 4180 CSV, as the export writes it (as study.test.mjs reads it).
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
  return { header, rows: body.map((r) => Object.fromEntries(header.map((h, i) => [h, r[i] ?? ""]))) };
}

// A download the page hands the browser: its file name and text.
async function download(page, button) {
  const [file] = await Promise.all([page.waitForEvent("download", { timeout: 10000 }), page.click(button)]);
  return { name: file.suggestedFilename(), text: readFileSync(await file.path(), "utf8") };
}

const row = (pid) => `#participants tr[data-participant="${pid}"]`;
const cell = (page, pid, cls) => page.textContent(`${row(pid)} td.${cls}`);

test("the dashboard follows the participants, watches, downloads and aborts a game", async () => {
  // Two participants; the first agrees, reads the instructions and starts the practice trial.
  for (const pid of [P1, P2]) assert.equal((await study(pid)).stage, "consent");
  await study(P1, "consent", { agree: true });
  await study(P1, "instructions", {});
  const started = await study(P1, "trial", {});
  assert.equal(started.stage, "practice");
  const room = started.trial.room;
  assert.ok(room, "the practice trial has a room");

  const context = await browser.newContext({ viewport: { width: 1400, height: 900 } });
  const page = await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(`${server.url}dashboard/?token=${TOKEN}`);
  await page.waitForSelector(row(P2));
  assert.equal(new URL(page.url()).search, "", "the token is taken out of the address bar");
  assert.equal(await page.textContent("#study-name"), `Study dashboard · ${STUDY}`);

  // The conditions: each first in one participant's order, no trial done yet.
  for (const c of ["seeker-a", "seeker-b"])
    assert.deepEqual(
      await page.$$eval(`#conditions tr[data-condition="${c}"] td`, (tds) => tds.map((td) => td.textContent)),
      [c, "1", "0"],
    );
  assert.match(await page.textContent("#summary"), /^2 participants \(consent 1, practice 1\); 1 game on\.$/);

  // The rows: P1 in the practice with its game waiting for them; P2 at the consent, no game.
  assert.equal(await cell(page, P1, "stage"), "practice");
  assert.equal(await cell(page, P1, "trial"), "practice");
  assert.equal(await cell(page, P1, "condition"), "practice");
  assert.equal(await cell(page, P1, "game"), "waiting for the participant to join");
  assert.equal(await cell(page, P2, "stage"), "consent");
  assert.equal(await cell(page, P2, "game"), "no game");
  assert.equal(await cell(page, P2, "condition"), "", "no condition before the practice");
  const orders = [await cell(page, P1, "order"), await cell(page, P2, "order")];
  assert.deepEqual(orders.sort(), ["seeker-a → seeker-b", "seeker-b → seeker-a"], "the two counterbalanced orders");
  assert.equal(await page.$(`${row(P2)} a.watch`), null, "no Watch without a game");
  assert.equal(await page.$(`${row(P2)} button.abort`), null, "no Abort without a game");
  const watch = await page.$(`${row(P1)} a.watch`);
  assert.equal(await watch.getAttribute("href"), `/inspect/?room=${room}`, "the Watch link, without the token");
  assert.equal(await watch.getAttribute("target"), "_blank");
  assert.equal(await page.isVisible(`${row(P1)} button.abort`), true);
  assert.equal(await page.getAttribute(`#live-rooms .room-card`, "data-room"), room);
  assert.equal(await page.isHidden("#alerts"), true, "no alert yet");

  // The participant joins the game and plays two steps: the dashboard shows it running.
  const player = await browser.newContext({ viewport: { width: 1000, height: 700 } });
  const play = await player.newPage();
  await play.goto(`${server.url}play/?room=${room}&study=1&participant=${encodeURIComponent(P1)}`);
  await play.waitForSelector('#view[data-status="running"]', { timeout: 15000 });
  for (const s of [1, 2]) {
    await play.keyboard.press("Space");
    await play.waitForSelector(`#view[data-step="${s}"]`, { timeout: 10000 });
  }
  await page.waitForFunction(
    (sel) => document.querySelector(sel)?.textContent === "running · step 2 / 12 · participant connected",
    `${row(P1)} td.game`,
    { timeout: 10000 },
  );
  assert.match(await page.textContent("#live-rooms .room-card"), /step 2 \/ 12/);
  await page.screenshot({ path: join(screenshots, "dashboard.png"), fullPage: true });

  // Watch: the inspector of the room in a new tab, which finds the token in its session storage.
  const [inspector] = await Promise.all([context.waitForEvent("page"), page.click(`${row(P1)} a.watch`)]);
  await inspector.waitForSelector("#panels:not([hidden])", { timeout: 15000 });
  await inspector.waitForFunction(
    (code) => document.getElementById("room-label").textContent.includes(`room ${code}`),
    room,
  );
  assert.equal(await inspector.isHidden("#login"), true, "the inspector did not ask for the token");
  assert.ok(!inspector.url().includes(TOKEN), "the token is not in the inspector's address");
  await inspector.close();

  // The trials' table: a header and a row per trial, the practice and two trials per participant.
  const trials = await download(page, "#download-trials-csv");
  assert.equal(trials.name, `${STUDY}-trials.csv`, "the server's file name");
  const csv = parseCsv(trials.text);
  assert.ok(csv.header.includes("participant") && csv.header.includes("condition"), `header: ${csv.header}`);
  for (const pid of [P1, P2])
    assert.equal(csv.rows.filter((r) => r.participant === pid).length, 3, `${pid}'s rows: ${trials.text}`);
  assert.equal(csv.rows.length, 6);

  // The participant's connection drops: an alert at the top and on their row.
  await player.close();
  const alert = `${P1}'s connection dropped at step 2; the game waits for them`;
  await page.waitForSelector(`${row(P1)}[data-game-status="hider_away"]`, { timeout: 10000 });
  assert.deepEqual(await page.$$eval("#alert-list li", (lis) => lis.map((li) => li.textContent)), [alert]);
  assert.equal(await page.textContent(`${row(P1)} td.alerts`), alert);
  assert.ok(await page.$eval(row(P1), (tr) => tr.classList.contains("has-alert")));
  assert.equal(await page.getAttribute("#live-rooms .room-card", "data-status"), "hider_away");
  await page.screenshot({ path: join(screenshots, "dashboard-alert.png"), fullPage: true });

  // Abort, dismissed: nothing happens. Then accepted: the game ends, the trial stays to be played.
  let asked = "";
  page.once("dialog", (d) => ((asked = d.message()), void d.dismiss()));
  await page.click(`${row(P1)} button.abort`);
  assert.match(asked, new RegExp(`End ${P1}'s game in room ${room}\\?`));
  await page.waitForTimeout(2500); // a poll later
  assert.equal(await page.getAttribute(row(P1), "data-game-status"), "hider_away", "a dismissed confirm ends nothing");
  page.once("dialog", (d) => void d.accept());
  await page.click(`${row(P1)} button.abort`);
  await page.waitForSelector(`${row(P1)}[data-game-status="none"]`, { timeout: 10000 });
  assert.equal(await cell(page, P1, "game"), "no game");
  assert.equal(await page.$(`${row(P1)} button.abort`), null);
  assert.equal(await page.isHidden("#alerts"), true, "the alert went with the game");
  assert.match(await page.textContent("#live-rooms"), /No game is on\./);
  const after = await study(P1);
  assert.equal(after.stage, "practice");
  assert.equal(after.trial.status, "ready", "the aborted trial is to be played again");
  assert.equal(after.trial.room, null);

  // The game's events: the participant left, then the operator ended it.
  const events = await download(page, "#download-events-jsonl");
  assert.equal(events.name, `${STUDY}-events.jsonl`);
  const lines = events.text.split("\n").filter((l) => l.trim() !== "");
  const kinds = lines.map((l) => JSON.parse(l)).filter((e) => e.participant === P1).map((e) => e.kind);
  assert.ok(kinds.includes("left") && kinds.includes("abandoned"), `P1's events: ${kinds}`);

  assert.equal(await page.textContent("#dashboard-error"), "");
  assert.deepEqual(errors, [], "no script errors");
  await context.close();
});

test("without the right token the dashboard shows only its form", async () => {
  const context = await browser.newContext();
  const page = await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(`${server.url}dashboard/`);
  await page.waitForSelector("#login:not([hidden])");
  assert.equal(await page.isHidden("#board"), true);
  assert.equal(await page.textContent("#login-error"), "");

  await page.fill("#login-form input[name=token]", "wrong-token");
  await page.click("#login-form button[type=submit]");
  await page.waitForFunction(() => document.getElementById("login-error").textContent !== "");
  assert.match(await page.textContent("#login-error"), /the operator token is wrong or missing/i);
  assert.equal(await page.isHidden("#board"), true, "nothing of the study is shown");
  assert.equal(await page.$("#participants tbody tr"), null);

  // A stale token in the address is refused the same way, and forgotten.
  await page.goto(`${server.url}dashboard/?token=stale`);
  await page.waitForFunction(() => document.getElementById("login-error").textContent !== "");
  assert.equal(await page.evaluate(() => sessionStorage.getItem("cdp-operator-token")), null);

  await page.fill("#login-form input[name=token]", TOKEN);
  await page.click("#login-form button[type=submit]");
  await page.waitForSelector(row(P1));
  assert.equal(await page.isHidden("#login"), true);
  assert.deepEqual(errors, []);
  await context.close();
});

test("the lobby links to the dashboard when the server runs a study", async () => {
  const context = await browser.newContext();
  const page = await context.newPage();
  await page.goto(`${server.url}?token=${TOKEN}`);
  await page.waitForSelector("#study-links:not([hidden])");
  assert.match(await page.textContent("#study-running"), new RegExp(STUDY));
  assert.equal(await page.getAttribute("#link-dashboard", "href"), "/dashboard/");
  // The lobby's token goes along in the tab's session storage.
  await page.click("#link-dashboard");
  await page.waitForSelector(row(P2));
  assert.equal(await page.isHidden("#login"), true);
  await context.close();

  // A server without a study: no link.
  const plain = await startServer();
  try {
    const lobby = await browser.newPage();
    const asked = lobby.waitForResponse((r) => new URL(r.url()).pathname === "/api/study");
    await lobby.goto(plain.url);
    assert.equal((await asked).status(), 404, "no study");
    await lobby.waitForSelector("#map option", { state: "attached" });
    assert.equal(await lobby.isHidden("#study-links"), true);
    await lobby.close();
  } finally {
    await plain.stop();
  }
});
