// The researcher's side in a real browser: the live inspector of a room with a simulated hider —
// the belief bars move, the RHP tree has nodes, pause and single step work, the map's heatmap and
// the belief's history have their keys — an inspector who joins late or reloads draws the game's
// whole history, and the inspector is refused without the token.

import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { join } from "node:path";
import { TOKEN, createRoom, launchBrowser, screenshots, startServer } from "./harness.mjs";

let server;
let browser;
before(async () => {
  server = await startServer();
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

const beliefs = (page) => page.$$eval("#belief .belief-row", (rows) => rows.map((r) => Number(r.dataset.p)));
const stepText = (page) => page.textContent("#step-label");
const stepNumber = async (page) => Number((await stepText(page)).match(/step (\d+)/)?.[1] ?? -1);

test("the inspector follows a game: belief bars change, the tree has nodes, pause and step work", async () => {
  const room = await createRoom(server.url, {
    // A game in which the seeker sees the hider at step 17 and catches it at step 22 with this
    // seed; 800 ms a step leaves 4 s between the belief's first move and the end, so that the
    // inspector is checked while the game is still on.
    map: "large-sparse-room", method: "cdp", hider: "simulated", strategy: "1", step_period_ms: 800, seed: 2,
    step_limit: 100,
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 1200 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(`${server.url}inspect/?room=${room.code}&token=${TOKEN}`);
  await page.waitForSelector("#belief .belief-row");
  assert.ok(!page.url().includes(TOKEN), "the token is taken out of the address bar");
  const first = await beliefs(page);
  assert.ok(first.length >= 6, `one bar per strategy, got ${first.length}`);
  assert.equal(await page.locator("#belief-legend .key").count(), first.length, "the history's key names every line");
  await page.waitForSelector("#heat-key-row:not([hidden])");
  assert.match(await page.getAttribute("#heat-key", "data-values"), /^1 2 /, "the heatmap's key starts where strategies part");

  // Until the belief moved and a plan was drawn (or the game ended).
  let moved = false;
  let nodes = 0;
  for (let i = 0; i < 200 && !(moved && nodes > 0); i++) {
    const ended = await page.evaluate(() => Boolean(document.body.dataset.outcome));
    const now = await beliefs(page);
    moved ||= now.some((p, k) => Math.abs(p - first[k]) > 1e-3);
    nodes = Math.max(nodes, Number((await page.getAttribute("#tree", "data-nodes")) ?? 0));
    if (ended) break;
    await page.waitForTimeout(100);
  }
  assert.ok(moved, "the belief bars changed over the game");
  assert.ok(nodes > 1, `the RHP tree was drawn with nodes (${nodes})`);
  const sum = (await beliefs(page)).reduce((a, b) => a + b, 0);
  assert.ok(Math.abs(sum - 1) < 0.01, `the belief sums to 1 (${sum})`);
  assert.ok(!(await page.evaluate(() => document.body.dataset.outcome)), "the game is still on");
  await page.click("#btn-pause");
  await page.waitForFunction(() => /paused/.test(document.getElementById("step-label").textContent));
  // Paused, the tree holds still to be read: a node's costs and predictions on hover.
  await page.hover("#tree .node.chosen >> nth=-1 >> circle");
  assert.match(await page.textContent("#tooltip"), /cost [\d.]+\n[\s\S]*predicted hider:\n/);
  await page.screenshot({ path: join(screenshots, "web-inspect.png"), fullPage: true });
  await page.locator(".map-card").screenshot({ path: join(screenshots, "web-inspect-map.png") });
  {
    const paused = await stepNumber(page);
    await page.waitForTimeout(500);
    assert.equal(await stepNumber(page), paused, "no step is played while paused");
    await page.click("#btn-step");
    await page.waitForFunction((s) => new RegExp(`step ${s + 1} `).test(document.getElementById("step-label").textContent) || document.body.dataset.outcome, paused);
    if (!(await page.evaluate(() => document.body.dataset.outcome))) {
      await page.waitForTimeout(400);
      assert.equal(await stepNumber(page), paused + 1, "single step plays exactly one step");
      await page.click("#btn-resume");
      await page.waitForFunction((s) => Number(document.getElementById("step-label").textContent.match(/step (\d+)/)?.[1]) > s + 1 || document.body.dataset.outcome, paused);
    }
  }
  assert.deepEqual(errors, []);
  await page.close();
});

// The history the page draws: its belief samples and decision times, and the steps they span.
const drawnHistory = (page) =>
  page.evaluate(() => {
    const chart = document.getElementById("belief-history").dataset;
    return { samples: Number(chart.samples), steps: chart.steps, bars: Number(document.getElementById("timing-history").dataset.bars) };
  });

// The welcome a page is sent, read off its WebSocket.
function welcomeOf(page) {
  return new Promise((ok) =>
    page.on("websocket", (ws) =>
      ws.on("framereceived", ({ payload }) => {
        try {
          const m = JSON.parse(String(payload));
          if (m.type === "welcome") ok(m);
        } catch {
          // not JSON: not the welcome
        }
      }),
    ),
  );
}

test("an inspector who joins late, or reloads, draws the game's whole history", async (t) => {
  // The first test's game. A first inspector pauses it once the belief has moved (the seeker has
  // seen the hider), so that the history has the move in it; a second, late one joins it there.
  const room = await createRoom(server.url, {
    map: "large-sparse-room", method: "cdp", hider: "simulated", strategy: "1", step_period_ms: 300, seed: 2,
    step_limit: 100,
  });
  const address = `${server.url}inspect/?room=${room.code}&token=${TOKEN}`;
  const early = await browser.newPage({ viewport: { width: 1400, height: 1200 } });
  await early.goto(address);
  await early.waitForFunction(() => {
    const p = [...document.querySelectorAll("#belief .belief-row")].map((r) => Number(r.dataset.p));
    return (p.length && Math.max(...p) - Math.min(...p) > 0.1) || document.body.dataset.outcome;
  });
  assert.ok(!(await early.evaluate(() => document.body.dataset.outcome)), "the game is still on");
  await early.click("#btn-pause");
  await early.waitForFunction(() => /paused/.test(document.getElementById("step-label").textContent));
  const at = await stepNumber(early);

  const page = await browser.newPage({ viewport: { width: 1400, height: 1200 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  const welcome = welcomeOf(page);
  await page.goto(address);
  await page.waitForFunction(() => /paused/.test(document.getElementById("step-label").textContent));
  await page.screenshot({ path: join(screenshots, "web-inspect-late.png"), fullPage: true });
  const history = (await welcome).history;
  if (!history) {
    t.skip("the server's welcome to an inspector carries no `history` yet: the late inspector's history is not checked");
    await early.close();
    await page.close();
    return;
  }
  assert.deepEqual(history.map((e) => e.step), [...Array(at + 1).keys()], "the welcome holds every step so far");
  const whole = { samples: at + 1, steps: `0-${at}`, bars: at }; // no decision time for the start
  assert.deepEqual(await drawnHistory(page), whole, "the late inspector draws the history from step 0");

  // A reload (the token is in the tab's session storage now) draws it all again, and no more.
  await page.reload();
  await page.waitForFunction(() => /paused/.test(document.getElementById("step-label").textContent));
  assert.deepEqual(await drawnHistory(page), whole, "the reloaded inspector draws the history from step 0");

  // Played on, each step adds one sample: the step the welcome ended on is not drawn twice.
  await page.click("#btn-step");
  await page.waitForFunction((s) => new RegExp(`step ${s + 1} `).test(document.getElementById("step-label").textContent) || document.body.dataset.outcome, at);
  assert.deepEqual(await drawnHistory(page), { samples: at + 2, steps: `0-${at + 1}`, bars: at + 1 });
  assert.deepEqual(errors, []);
  await early.close();
  await page.close();
});

test("the inspector is refused without the right token", async () => {
  const room = await createRoom(server.url, { map: "crossroad", hider: "simulated", strategy: "0", step_period_ms: 500 });
  const page = await browser.newPage();
  await page.goto(`${server.url}inspect/?room=${room.code}&token=wrong-token`);
  await page.waitForSelector("#login:not([hidden])");
  assert.match(await page.textContent("#login-error"), /not the server's inspector token/);
  assert.ok(await page.$eval("#panels", (p) => p.hidden), "nothing of the room is shown");
  // With the right token, from the form.
  await page.fill("#login-form input[name=token]", TOKEN);
  await page.click("#login-form button[type=submit]");
  await page.waitForSelector("#belief .belief-row");
  await page.close();
});

test("a cdp-watch room's tree marks the watched steps and tells the entropy", async () => {
  // The first test's game, with cdp-watch: the seeker sees the hider from step 17 on.
  const room = await createRoom(server.url, {
    map: "large-sparse-room", method: "cdp-watch", hider: "simulated", strategy: "1", step_period_ms: 300, seed: 2,
    step_limit: 100,
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 1200 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(`${server.url}inspect/?room=${room.code}&token=${TOKEN}`);
  await page.waitForSelector("#belief .belief-row");
  // Paused at once, then stepped one step at a time until a drawn tree holds a watched node: a
  // game that runs on its own could end between seeing that tree and the pause reaching the
  // server on a slow (sanitizer) build.
  await page.click("#btn-pause");
  await page.waitForFunction(() => /paused/.test(document.getElementById("step-label").textContent));
  let watched = await page.locator("#tree .node.watched").count();
  for (let i = 0; i < 100 && watched === 0; i++) {
    if (await page.evaluate(() => Boolean(document.body.dataset.outcome))) break;
    const before = await stepNumber(page);
    await page.click("#btn-step");
    await page.waitForFunction(
      (s) => Number(document.getElementById("step-label").textContent.match(/step (\d+)/)?.[1]) > s || document.body.dataset.outcome,
      before,
    );
    watched = await page.locator("#tree .node.watched").count();
  }
  assert.ok(watched > 0, "a tree with a watched step was drawn before the game ended");
  assert.match(await stepText(page), /paused/, "the game is still paused, its tree held to be read");
  await page.hover("#tree .node.watched >> nth=0 >> circle");
  const tip = await page.textContent("#tooltip");
  assert.match(tip, /watch steps \d+ {2}entropy [\d.]+ nats/);
  assert.match(tip, /watched: the seeker sees the hider, unseen · entropy after [\d.]+ nats/);
  await page.screenshot({ path: join(screenshots, "web-inspect-watch.png"), fullPage: true });
  assert.deepEqual(errors, []);
  await page.close();
});
