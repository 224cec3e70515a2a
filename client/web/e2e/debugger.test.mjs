// The planner debugger in a real browser (docs/protocol.md, "The planner debugger"): a room with
// a simulated hider, paused at once and played one step at a time until the seeker has made a
// decision; the decision selected on the timeline (by a click, and by the keys), its tree opened
// three levels below a first action and a node found by its actions, "Baseline 2 here", the
// decision exported as a case, and a breakpoint that pauses the room.

import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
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

const ACTION = /^(stay|E|NE|N|NW|W|SW|S|SE)$/;
const stepNumber = async (page) => Number((await page.textContent("#step-label")).match(/step (\d+)/)?.[1] ?? -1);
const ended = (page) => page.evaluate(() => Boolean(document.body.dataset.outcome));
const timeline = (page, key) => page.$eval("#timeline", (svg, k) => svg.dataset[k] ?? "", key);
const decisions = async (page) => (await timeline(page, "plans")).split(" ").filter(Boolean).map(Number);
// The debugger's error line: empty unless a question was refused or an answer could not be read.
const debuggerError = (page) => page.$eval("#dbg-error", (p) => (p.hidden ? "" : p.textContent));

async function stepOnce(page) {
  const at = await stepNumber(page);
  await page.click("#btn-step");
  await page.waitForFunction(
    (s) => Number(document.getElementById("step-label").textContent.match(/step (\d+)/)?.[1]) > s || document.body.dataset.outcome,
    at,
  );
}

// The tree panel shows the decision of `step`, its answer in (the belief beside it).
const decisionShown = (page, step) =>
  page.waitForFunction((k) => {
    const tree = document.getElementById("tree");
    return tree.dataset.view === "decision" && tree.dataset.step === String(k) && Number(tree.dataset.nodes) > 1 &&
      !document.getElementById("tree-belief").hidden;
  }, step);

// A node at `depth` to open, below `prefix` (a path, or null for any): the chosen one if it can
// be opened, else the first that can.
const nodeToOpen = (page, depth, prefix) =>
  page.evaluate(({ depth, prefix }) => {
    const nodes = [...document.querySelectorAll(`#tree .node[data-depth="${depth}"]`)]
      .filter((g) => prefix === null || g.dataset.path.startsWith(`${prefix} `))
      .filter((g) => g.dataset.state === "unopened");
    return (nodes.find((g) => g.classList.contains("chosen")) ?? nodes[0])?.dataset.path ?? null;
  }, { depth, prefix });

// Opened: the node's children of the literal tree are all shown under it.
const opened = (page, path) =>
  page.waitForFunction((p) => {
    const g = [...document.querySelectorAll("#tree .node")].find((n) => n.dataset.path === p);
    return g && g.dataset.state === "open" && Number(g.dataset.children) > 0 && g.dataset.shown === g.dataset.children;
  }, path);

const nodeCircle = (path) => `#tree .node[data-path="${path}"] circle`;

test("the planner debugger: a decision's tree, Baseline 2 here, a case, a breakpoint", async () => {
  const room = await createRoom(server.url, {
    // The inspector test's game: the seeker first sees the hider, and plans, at step 17.
    map: "large-sparse-room", method: "cdp", hider: "simulated", strategy: "1", step_period_ms: 300, seed: 2, step_limit: 100,
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 1400 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(`${server.url}inspect/?room=${room.code}&token=${TOKEN}`);
  await page.waitForSelector("#belief .belief-row");
  // Paused at once and stepped: a game that runs on its own could end while the debugger asks.
  await page.click("#btn-pause");
  await page.waitForFunction(() => /paused/.test(document.getElementById("step-label").textContent));
  for (let i = 0; i < 100 && (await decisions(page)).length === 0 && !(await ended(page)); i++) await stepOnce(page);
  const planned = await decisions(page);
  assert.ok(planned.length > 0, "the seeker made a decision before the game ended");
  assert.ok(!(await ended(page)), "the game is still on");
  const k = planned.at(-1);
  const at = await stepNumber(page);
  assert.equal(Number(await timeline(page, "steps")), at + 1, "one mark per step played, the start among them");
  assert.equal(await timeline(page, "selected"), "live");

  // A step before any decision has none to show.
  await page.click('#timeline .mark[data-step="0"]');
  await page.waitForFunction(() => /^step 0: no decision yet/.test(document.getElementById("tree-caption").textContent));

  // The decision, by a click on its mark; the keys move off it and back.
  await page.click(`#timeline .mark[data-step="${k}"]`);
  assert.equal(await timeline(page, "selected"), String(k));
  await decisionShown(page, k);
  assert.match(await page.textContent("#tl-readout"), new RegExp(`^step ${k} · plan · decided in [\\d.]+ ms`));
  await page.focus("#timeline");
  await page.keyboard.press("ArrowLeft");
  assert.equal(await timeline(page, "selected"), String(k - 1));
  await page.keyboard.press("ArrowRight");
  assert.equal(await timeline(page, "selected"), String(k));
  await decisionShown(page, k);
  assert.equal(await debuggerError(page), "");
  await page.screenshot({ path: join(screenshots, "web-debugger-timeline.png"), fullPage: true });

  // Three levels opened below a first action of the root, one after the other.
  let prefix = null;
  for (const depth of [1, 2, 3]) {
    const path = await nodeToOpen(page, depth, prefix);
    assert.ok(path, `a node to open at depth ${depth}${prefix ? ` below ${prefix}` : ""}`);
    await page.click(nodeCircle(path));
    await opened(page, path);
    prefix = path;
  }
  const deepest = await page.$$eval("#tree .node", (gs, p) => gs.filter((g) => g.dataset.path.startsWith(`${p} `) && g.dataset.depth === "4").length, prefix);
  assert.ok(deepest > 0, `the nodes three levels below ${prefix.split(" ")[0]} are drawn (${deepest})`);
  assert.match(await page.textContent("#subtree-stats"), new RegExp(`^opened ${prefix}: \\d+ nodes · \\d+ expanded · [\\d.]+ ms`));
  // A node of the literal tree tells each strategy's prediction and best branch.
  await page.hover(nodeCircle(prefix));
  const tip = await page.textContent("#tooltip");
  assert.match(tip, /^path \S+ \S+ \S+ · depth 3/);
  assert.match(tip, /per strategy: predicted hider, best branch through here:\n/);
  assert.match(tip, /hider \(\d+,\d+\) \w+( · caught here)? · cost [\d.]+ · next (stay|E|NE|N|NW|W|SW|S|SE|-)\n/);
  assert.match(tip, /cdp distance \d+ {2}task \d+ {2}cone steps \d+/);
  // Clicked again, the node closes, and opens again without asking.
  await page.click(nodeCircle(prefix));
  await page.waitForFunction((p) => [...document.querySelectorAll("#tree .node")].find((n) => n.dataset.path === p)?.dataset.state === "collapsed", prefix);
  await page.click(nodeCircle(prefix));
  await opened(page, prefix);

  // A node found by its actions: another first action's, two stays below it, opened on the way.
  const other = await page.$$eval('#tree .node[data-depth="1"]', (gs, first) => gs.map((g) => g.dataset.path).find((p) => p !== first), prefix.split(" ")[0]);
  assert.ok(other, "another first action");
  const target = `${other} stay stay`;
  await page.fill("#tree-search", target.toLowerCase());
  await page.press("#tree-search", "Enter");
  await page.waitForFunction((t) => document.getElementById("tree-search-status").textContent === `found ${t}`, target);
  assert.equal(await page.locator("#tree .node.found").getAttribute("data-path"), target);
  assert.equal(await debuggerError(page), "");
  await page.locator(".tree-card").screenshot({ path: join(screenshots, "web-debugger-tree.png") });

  // Baseline 2 at this decision, beside the room's cdp seeker.
  await page.click("#wi-baseline2");
  await page.waitForFunction((s) => document.getElementById("wi-result").dataset.step === String(s) && !document.getElementById("wi-result").hidden, k);
  assert.match(await page.getAttribute("#wi-choice-what-if", "data-action"), ACTION, "the distance plan's action");
  assert.match(await page.getAttribute("#wi-choice-room", "data-action"), ACTION, "the room's action");
  assert.match(
    await page.textContent("#wi-sentence"),
    /^Baseline 2 would (also )?have gone (stay|E|NE|N|NW|W|SW|S|SE): its best branch under \S+ costs [\d.]+/,
  );
  assert.ok((await page.locator("#wi-compare tr").count()) >= 3, "the comparison's heading and each settings' lines");
  assert.equal(await debuggerError(page), "");
  await page.locator(".debugger-card").screenshot({ path: join(screenshots, "web-debugger-what-if.png") });

  // The decision as a case file.
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#dbg-export")]);
  assert.equal(download.suggestedFilename(), `decision-${room.code}-step${k}.json`);
  const decisionCase = JSON.parse(readFileSync(await download.path(), "utf8"));
  assert.equal(decisionCase.format, "cdp-decision-case");
  assert.equal(typeof decisionCase.version, "number");

  // A breakpoint that holds at once: no belief over the map's strategies has an entropy of 3
  // nats (that needs over 20 strategies); with it, a decision of over 1 ms.
  await page.check("#bp-entropy");
  await page.fill("#bp-nats", "3");
  await page.check("#bp-budget");
  await page.fill("#bp-ms", "1");
  await page.click("#bp-set");
  await page.waitForFunction(() => /entropy falls below 3 nats; or a decision takes over 1 ms/.test(document.getElementById("bp-echo").textContent));
  await page.click("#btn-resume");
  await page.waitForFunction(() => !document.getElementById("break-banner").hidden || document.body.dataset.outcome, null, { timeout: 20000 });
  assert.ok(!(await ended(page)), "a breakpoint paused the room before the game ended");
  assert.match(await page.textContent("#break-text"), /^Paused by a breakpoint after step \d+: \S/);
  await page.waitForFunction(() => /paused/.test(document.getElementById("step-label").textContent));
  const brokeAt = Number(await page.getAttribute("#break-banner", "data-step"));
  assert.ok(brokeAt > k, `the break is after the decision inspected (${brokeAt})`);
  await page.screenshot({ path: join(screenshots, "web-debugger-break.png"), fullPage: true });
  await page.click("#break-show");
  assert.equal(await timeline(page, "selected"), String(brokeAt));
  // The breakpoints cleared, for whoever inspects the room next.
  await page.click("#bp-clear");
  await page.waitForFunction(() => document.getElementById("bp-echo").textContent === "the room's breakpoints: none");

  // Live again: the tree follows the latest plan.
  await page.click("#tl-live");
  assert.equal(await timeline(page, "selected"), "live");
  assert.equal(await page.getAttribute("#tree", "data-view"), "live");
  assert.equal(await debuggerError(page), "");
  assert.deepEqual(errors, []);
  await page.close();
});
