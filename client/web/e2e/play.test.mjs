// The participant's side in a real browser: the lobby makes a room, the hider plays a whole game
// with the keyboard, and the hider's page never shows the seeker while it is out of view; and the
// cues of the look in assets/style.json (the plan's key, the spot reached, the robot in sight, a
// catch) at the moments they happen, in the screenshots web-hider-*.png.

import { after, before, test } from "node:test";
import assert from "node:assert/strict";
import { join } from "node:path";
import { TOKEN, createRoom, holdKey, launchBrowser, screenshots, startServer, stepsForHold } from "./harness.mjs";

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

const stepOf = (page) => page.$eval("#view", (v) => Number(v.dataset.step));

// Presses a key and waits for the server's answer: the next step, the end, or a refusal (an
// illegal move). True when the game moved on.
async function pressAndWait(page, key) {
  const before = await page.$eval("#view", (v) => ({ step: Number(v.dataset.step), errors: Number(v.dataset.errors ?? 0) }));
  await page.keyboard.press(key);
  await page.waitForFunction(
    (b) => {
      const v = document.getElementById("view");
      return Number(v.dataset.step) > b.step || v.dataset.status === "ended" || Number(v.dataset.errors ?? 0) > b.errors;
    },
    before,
    { timeout: 10000 },
  );
  return page.$eval("#view", (v, b) => Number(v.dataset.step) > b.step || v.dataset.status === "ended", before);
}

test("the lobby makes a room and a whole game is played with the keyboard", async () => {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  // The operator opens the lobby with the address cdp-server printed, the token in it.
  await page.goto(`${server.url}?token=${TOKEN}`);
  await page.waitForSelector("#map option", { state: "attached" });
  assert.equal(new URL(page.url()).search, "", "the token is taken out of the address bar");
  await page.screenshot({ path: join(screenshots, "web-lobby.png") });

  await page.selectOption("#map", "small-dense-room");
  await page.selectOption("select[name=method]", "cdp");
  await page.selectOption("#strategy", "behind-desk");
  await page.fill("input[name=participant]", "E2E-1");
  await page.fill("input[name=step_limit]", "30");
  await page.fill("input[name=seed]", "11");
  await page.click(".seeker-settings summary");
  await page.fill("input[name=horizon]", "4");
  await page.click("#room-form button[type=submit]");
  await page.waitForSelector("#created:not([hidden])");
  // The room runs with the horizon asked for, and the server's other settings.
  const seeker = await page.textContent("#created-seeker");
  assert.match(seeker, /\bhorizon 4\b/);
  assert.match(seeker, /\bcone_penalty 4\b/);
  assert.match(await page.textContent("#created-instructions"), /behind desk/);

  await page.click("#link-play");
  await page.waitForSelector('#view[data-step="0"]');
  assert.match(await page.textContent("#instructions"), /Reach the hiding spot "behind desk"/);

  // A person who walks about: forward while it can, else turns. Lock-step, so each key press
  // that is legal plays one step; an illegal one is answered with an error and nothing moves.
  const keys = ["KeyW", "KeyW", "KeyQ", "KeyW", "KeyE", "KeyA", "KeyW", "KeyD", "KeyS"];
  let pressed = 0;
  for (let guard = 0; guard < 400; guard++) {
    const status = await page.$eval("#view", (v) => v.dataset.status);
    if (status === "ended") break;
    await pressAndWait(page, keys[pressed++ % keys.length]); // an illegal move: the next key
    if (pressed === 8) await page.screenshot({ path: join(screenshots, "web-play.png") });
  }
  await page.waitForSelector("#end:not([hidden])");
  const outcome = await page.$eval("#view", (v) => v.dataset.outcome);
  assert.ok(outcome === "caught" || outcome === "escaped", `outcome ${outcome}`);
  const title = await page.textContent("#end-title");
  if (outcome === "escaped") assert.equal(title, "Escaped!");
  else assert.match(title, /^Caught at step \d+$/);
  assert.ok((await stepOf(page)) >= 1);
  await page.screenshot({ path: join(screenshots, "web-play-end.png") });
  assert.deepEqual(errors, []);
  await page.close();
});

test("the lobby makes no room without the operator token, and says why", async () => {
  const page = await browser.newPage();
  await page.goto(server.url);
  await page.waitForSelector("#map option", { state: "attached" });
  const before = (await (await fetch(new URL("/api/rooms", server.url))).json()).length;
  await page.fill("input[name=token]", "not-the-token");
  await page.click("#room-form button[type=submit]");
  await page.waitForFunction(() => document.querySelector("#form-error").textContent !== "");
  assert.match(await page.textContent("#form-error"), /refused the operator token/);
  assert.equal(await page.isHidden("#created"), true);
  const after = (await (await fetch(new URL("/api/rooms", server.url))).json()).length;
  assert.equal(after, before, "no room was made");
  await page.close();
});

test("the hider's page shows the seeker exactly while it is in the hider's view", async () => {
  const room = await createRoom(server.url, {
    map: "small-dense-room", method: "cdp", hider: "person", strategy: "behind-cabinet", seed: 5, step_limit: 60,
  });
  // The inspector's view of the same room is the ground truth: the server's engine says, each
  // step, whether the hider sees the seeker.
  const inspector = await browser.newPage();
  const truth = new Map(); // step -> {sees, seeker}
  inspector.on("websocket", (ws) =>
    ws.on("framereceived", ({ payload }) => {
      const m = JSON.parse(payload);
      if (m.type === "inspect") truth.set(m.step, { sees: m.hider_sees_seeker, seeker: m.seeker, hider: m.hider });
    }),
  );
  await inspector.goto(`${server.url}inspect/?room=${room.code}&token=${TOKEN}`);

  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const sent = []; // every state the hider's page was sent
  page.on("websocket", (ws) =>
    ws.on("framereceived", ({ payload }) => {
      const m = JSON.parse(payload);
      sent.push(m);
    }),
  );
  await page.goto(`${server.url}play/?room=${room.code}`);
  await page.waitForSelector('#view[data-step="0"]');
  await page.check("#compass");

  // A scripted person who walks towards the seeker (it knows where the seeker is from the
  // inspector, the test's god view), so that the seeker comes into view and the game ends.
  const shown = new Map(); // step -> what the page shows
  const keyFor = (dr, dc) =>
    ({ "-1,-1": "KeyQ", "-1,0": "KeyW", "-1,1": "KeyE", "0,-1": "KeyA", "0,1": "KeyD", "1,-1": "KeyZ", "1,0": "KeyS", "1,1": "KeyC" })[
      `${dr},${dc}`
    ];
  const fallbacks = ["KeyW", "KeyA", "KeyD", "KeyS", "KeyQ", "KeyE", "KeyZ", "KeyC"];
  let tries = 0;
  let shotTaken = false;
  for (let guard = 0; guard < 300; guard++) {
    const v = await page.$eval("#view", (el) => ({
      step: Number(el.dataset.step),
      visible: el.dataset.seekerVisible === "true",
      status: el.dataset.status,
      alert: !document.getElementById("seeker-alert").hidden,
    }));
    shown.set(v.step, v);
    if (v.status === "ended") break;
    if (v.visible && !shotTaken) {
      await page.screenshot({ path: join(screenshots, "web-play-seeker.png") });
      shotTaken = true;
    }
    for (let i = 0; i < 50 && !truth.has(v.step); i++) await page.waitForTimeout(10); // the inspector's frame
    const t = truth.get(v.step);
    let key = fallbacks[tries % fallbacks.length];
    if (t && tries === 0) key = keyFor(Math.sign(t.seeker.row - t.hider.row), Math.sign(t.seeker.col - t.hider.col)) ?? "Space";
    const moved = await pressAndWait(page, key);
    tries = moved ? 0 : tries + 1;
  }
  await page.waitForSelector("#end:not([hidden])");
  await inspector.waitForTimeout(300);

  const states = sent.filter((m) => m.type === "state");
  assert.ok(states.length >= 2, "the hider was sent states");
  let visibleSteps = 0;
  for (const s of states) {
    const t = truth.get(s.step);
    assert.ok(t, `the inspector saw step ${s.step}`);
    assert.equal("seeker" in s, t.sees, `step ${s.step}: the seeker's pose is sent iff the hider sees it`);
    if (t.sees) {
      visibleSteps += 1;
      assert.deepEqual(s.seeker, t.seeker);
    }
    const v = shown.get(s.step);
    if (v && v.status !== "ended") {
      assert.equal(v.visible, t.sees, `step ${s.step}: the page shows the seeker iff the hider sees it`);
      assert.equal(v.alert, t.sees, `step ${s.step}: the alert shows iff the hider sees it`);
    }
  }
  assert.ok(visibleSteps > 0, "the walk towards the seeker brought it into view");
  assert.ok(states.some((s) => !("seeker" in s)), "some steps had the seeker out of view");
  // Nothing of the seeker's mind ever reaches the hider.
  for (const m of sent) {
    for (const secret of ["belief", "plan", "cdp_map", "divergence", "strategies", "hider_strategy"])
      assert.ok(!(secret in m) && m.type !== secret, `a ${m.type} message to the hider carries ${secret}`);
  }
  await page.close();
  await inspector.close();
});

// A person's key presses as they come: a tap of 20 or 150 ms is one step, a key held for 400 ms
// is two (the press, then one repeat after 300 ms: controls.ts), and a relative key held across
// the turn its first step makes keeps the direction it meant when pressed.
test("one tap is one step; a held key repeats at its pace and keeps its direction", async () => {
  const room = await createRoom(server.url, {
    map: "small-dense-room",
    method: "random",
    hider: "person",
    step_period_ms: 0,
    step_limit: 100,
    seed: 5,
    show_map: true,
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const actions = []; // what the page sent
  const received = []; // what it was sent
  page.on("websocket", (ws) => {
    ws.on("framesent", ({ payload }) => {
      const m = JSON.parse(payload);
      if (m.type === "action") actions.push(m.action);
    });
    ws.on("framereceived", ({ payload }) => received.push(JSON.parse(payload)));
  });
  await page.goto(`${server.url}play/?room=${room.code}`);
  await page.waitForSelector('#view[data-step="0"]');
  const welcome = received.find((m) => m.type === "welcome");
  const lastState = () => received.filter((m) => m.type === "state").at(-1);

  // The game's rule (docs/game.md): onto floor, and no cutting corners.
  const free = (r, c) => welcome.map.grid[r]?.[c] === ".";
  const offsets = { E: [0, 1], NE: [-1, 1], N: [-1, 0], NW: [-1, -1], W: [0, -1], SW: [1, -1], S: [1, 0], SE: [1, 1] };
  const legal = (r, c, d) => {
    const [dr, dc] = offsets[d];
    return free(r + dr, c + dc) && (dr === 0 || dc === 0 || (free(r + dr, c) && free(r, c + dc)));
  };
  const order = ["E", "NE", "N", "NW", "W", "SW", "S", "SE"];
  const turnsOf = { KeyW: 0, KeyQ: 1, KeyA: 2, KeyZ: 3, KeyS: 4, KeyC: -3, KeyD: -2, KeyE: -1 };
  // A relative key whose move is legal `steps` times in a row from where the hider stands,
  // sideways or back first, so that the first step turns the hider.
  const pickKey = (steps) => {
    const { row, col, heading } = lastState().hider;
    for (const key of ["KeyD", "KeyA", "KeyS", "KeyE", "KeyQ", "KeyZ", "KeyC", "KeyW"]) {
      const d = order[(((order.indexOf(heading) + turnsOf[key]) % 8) + 8) % 8];
      let [r, c] = [row, col];
      let ok = true;
      for (let k = 0; k < steps && ok; k++) {
        ok = legal(r, c, d);
        [r, c] = [r + offsets[d][0], c + offsets[d][1]];
      }
      if (ok) return { key, direction: d };
    }
    return null;
  };

  for (const [ms, steps] of [
    [20, 1],
    [150, 1],
    [400, 2],
  ]) {
    // Room for one step more than asked, for a hold that overshoots on a loaded machine.
    const pick = pickKey(steps + 1) ?? pickKey(steps);
    assert.ok(pick, `a key with ${steps} legal steps from ${JSON.stringify(lastState().hider)}`);
    const sentBefore = actions.length;
    const stepBefore = lastState().step;
    const held = await holdKey(page, pick.key, ms);
    await page.waitForTimeout(800); // longer than a repeat: nothing more may come
    const sent = actions.slice(sentBefore);
    const allowed = stepsForHold(held);
    // The hold asked for is the one judged when the machine kept to it.
    if (held < ms + 50) assert.ok(allowed.has(steps), `a ${ms} ms hold should play ${steps}`);
    const what = `a ${ms} ms hold of ${pick.key} (${held.toFixed(0)} ms as the page saw it)`;
    assert.ok(allowed.has(sent.length), `${what} sent ${JSON.stringify(sent)}, not ${[...allowed]} action(s)`);
    assert.deepEqual(sent, Array(sent.length).fill(pick.direction), `${pick.key} held keeps its direction`);
    assert.equal(lastState().step, stepBefore + sent.length, `${what} played a step per action`);
  }
  await page.close();
});

test("a refused join says why, and a spectator's page speaks of the hider", async () => {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  await page.goto(`${server.url}play/?room=NOSUCH`);
  await page.waitForSelector('#view[data-status="unknown_room"]');
  assert.equal(await page.textContent("#step-label"), "No such game");
  assert.match(await page.textContent("#message"), /no game with the code NOSUCH/);
  await page.screenshot({ path: join(screenshots, "web-play-unknown-room.png") });

  const room = await createRoom(server.url, { map: "small-dense-room", hider: "person", seed: 3, strategy: "behind-desk" });
  const hider = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  await hider.goto(`${server.url}play/?room=${room.code}`);
  await hider.waitForSelector('#view[data-step="0"]');
  // A second hider page (another tab, no resume token): the role is taken, and it says so.
  const second = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  await second.goto(`${server.url}play/?room=${room.code}`);
  await second.waitForSelector('#view[data-status="role_taken"]');
  assert.equal(await second.textContent("#step-label"), "Someone is already playing");
  await second.screenshot({ path: join(screenshots, "web-play-role-taken.png") });

  await page.goto(`${server.url}play/?room=${room.code}&role=spectator`);
  await page.waitForSelector('#view[data-step="0"]');
  assert.match(await page.textContent("#instructions"), /You are watching the hider/);
  assert.match(await page.textContent("#heading-label"), /^The hider faces /);
  assert.equal(await page.isVisible(".keys"), false, "a spectator has no keys");
  await page.screenshot({ path: join(screenshots, "web-play-spectator.png") });
  await Promise.all([page.close(), hider.close(), second.close()]);
});

// The game's rule (docs/game.md): onto floor, and no cutting corners.
const OFFSETS = { E: [0, 1], NE: [-1, 1], N: [-1, 0], NW: [-1, -1], W: [0, -1], SW: [1, -1], S: [1, 0], SE: [1, 1] };
const COMPASS_KEYS = { N: "KeyW", NE: "KeyE", E: "KeyD", SE: "KeyC", S: "KeyS", SW: "KeyZ", W: "KeyA", NW: "KeyQ" };

function legalMove(grid, r, c, d) {
  const free = (rr, cc) => grid[rr]?.[cc] === ".";
  const [dr, dc] = OFFSETS[d];
  return free(r + dr, c + dc) && (dr === 0 || dc === 0 || (free(r + dr, c) && free(r, c + dc)));
}

// The first move of a shortest legal path from `from` to `to` (breadth first), or null there.
function firstMove(grid, from, to) {
  const key = ([r, c]) => `${r},${c}`;
  const first = new Map([[key(from), null]]);
  const queue = [from];
  while (queue.length > 0) {
    const [r, c] = queue.shift();
    if (r === to[0] && c === to[1]) return first.get(key([r, c]));
    for (const d of Object.keys(OFFSETS)) {
      if (!legalMove(grid, r, c, d)) continue;
      const next = [r + OFFSETS[d][0], c + OFFSETS[d][1]];
      if (first.has(key(next))) continue;
      first.set(key(next), first.get(key([r, c])) ?? d);
      queue.push(next);
    }
  }
  return null;
}

// A scripted person in a lock-step game, so that every moment waits for the test: first walks up
// to a wall (the view blocked, the hints of what lies left and right), then to the spot it was
// asked to reach, waits there a few steps, then walks up to the robot (which the test knows from
// the inspector, its god view) until caught. Each moment is photographed as the page shows it: the
// start, the wall, a step on the way, the spot reached, the robot in sight, the catch.
// Lock-step and seeded, the game is the same every run: with seed 1 the hider faces the wall at
// step 1, reaches its spot at step 12, sees the robot at 19 and is caught at 32.
test("the hider's cues: the plan's key, the spot reached, the robot in sight, the catch", async () => {
  const room = await createRoom(server.url, {
    map: "small-dense-room", method: "cdp", hider: "person", strategy: "behind-desk", seed: 1, step_limit: 100,
    show_map: true, step_period_ms: 0,
  });
  const inspector = await browser.newPage();
  const truth = new Map(); // step -> the seeker's pose
  inspector.on("websocket", (ws) =>
    ws.on("framereceived", ({ payload }) => {
      const m = JSON.parse(payload);
      if (m.type === "inspect") truth.set(m.step, m.seeker);
    }),
  );
  await inspector.goto(`${server.url}inspect/?room=${room.code}&token=${TOKEN}`);

  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  let welcome = null;
  const states = new Map(); // step -> the state the page was sent
  page.on("websocket", (ws) =>
    ws.on("framereceived", ({ payload }) => {
      const m = JSON.parse(payload);
      if (m.type === "welcome") welcome = m;
      if (m.type === "state") states.set(m.step, m);
    }),
  );
  await page.goto(`${server.url}play/?room=${room.code}`);
  await page.waitForSelector('#view[data-step="0"]');
  await page.check("#compass");
  const grid = welcome.map.grid;
  const spot = welcome.map.hiding_spots.find((h) => h.name === welcome.your_strategy).cell;

  // The plan's key: the kinds on this map by the style's names, the spot, you and the robot.
  const legend = await page.$$eval("#plan-legend li", (lis) => lis.map((li) => [li.dataset.kind, li.textContent]));
  assert.deepEqual(legend.slice(-3), [["spot", "your hiding spot: behind desk"], ["hider", "you"], ["seeker", "robot"]]);
  for (const name of ["desk", "coffee table", "bookshelf", "sofa"]) assert.ok(legend.some(([, t]) => t === name), `key has ${name}`);
  assert.equal(await page.isChecked("#sound"), true, "sound is on by default");

  const shown = () =>
    page.$eval("#view", (v) => ({
      step: Number(v.dataset.step), seen: v.dataset.seekerVisible === "true", atSpot: v.dataset.atSpot === "true",
      status: v.dataset.status, cues: v.dataset.cues ?? "",
    }));
  const shots = new Set();
  const shoot = async (name) => {
    shots.add(name);
    await page.screenshot({ path: join(screenshots, `web-hider-${name}.png`) });
  };
  await shoot("start");

  // Up to the wall next to the start: a move that ends facing a wall right in front.
  const start = states.get(0).hider;
  const toWall = Object.keys(OFFSETS).find(
    (d) => legalMove(grid, start.row, start.col, d) && grid[start.row + 2 * OFFSETS[d][0]]?.[start.col + 2 * OFFSETS[d][1]] === "#",
  );
  assert.ok(toWall, "a wall two cells from the start");
  await page.keyboard.press(COMPASS_KEYS[toWall]);
  await page.waitForSelector('#view[data-step="1"]');
  assert.equal(await page.$eval("#view", (v) => v.dataset.blocked), "true", "facing the wall blocks the view");
  await shoot("wall");

  let waited = 0;
  for (let guard = 0; guard < 120; guard++) {
    const v = await shown();
    if (v.status === "ended") break;
    for (let i = 0; i < 100 && !(truth.has(v.step) && states.has(v.step)); i++) await page.waitForTimeout(10);
    const seeker = truth.get(v.step);
    const me = states.get(v.step).hider;
    if (v.step === 4 && !shots.has("mid")) await shoot("mid");
    if (v.atSpot && !shots.has("spot")) {
      assert.equal(await page.isVisible("#spot-banner"), true, "the spot's banner shows on the spot");
      assert.match(await page.textContent("#spot-banner"), /You reached the hiding spot/);
      await shoot("spot");
    }
    if (v.seen && !shots.has("seen") && !(seeker.row === me.row && seeker.col === me.col)) {
      assert.equal(await page.isVisible("#seeker-alert"), true);
      await shoot("seen");
    }
    // To the spot, a few steps' wait there, then up to the robot; next to it, wait for it.
    let d = null;
    if (!shots.has("spot")) d = firstMove(grid, [me.row, me.col], spot);
    else if (waited++ >= 3 && Math.max(Math.abs(seeker.row - me.row), Math.abs(seeker.col - me.col)) > 1)
      d = firstMove(grid, [me.row, me.col], [seeker.row, seeker.col]);
    const before = v.step;
    await page.keyboard.press(d ? COMPASS_KEYS[d] : "Space");
    await page.waitForFunction((b) => {
      const el = document.getElementById("view");
      return Number(el.dataset.step) > b || el.dataset.status === "ended";
    }, before, { timeout: 10000 });
  }
  await page.waitForSelector("#end:not([hidden])");
  assert.equal(await page.$eval("#view", (v) => v.dataset.outcome), "caught", "the robot caught the hider");
  assert.match(await page.textContent("#end-title"), /^Caught at step \d+$/);
  assert.match(await page.textContent("#end-text"), /You were caught by the robot after \d+ steps\./);
  // The title and the text centred over the view, the title in the style's caught colour.
  const layout = await page.evaluate(() => {
    const centre = (r) => r.left + r.width / 2;
    const text = (id) => {
      const range = document.createRange();
      range.selectNodeContents(document.getElementById(id));
      return centre(range.getBoundingClientRect());
    };
    return {
      view: centre(document.getElementById("view").getBoundingClientRect()), title: text("end-title"), text: text("end-text"),
      colour: getComputedStyle(document.getElementById("end-title")).color,
    };
  });
  assert.ok(Math.abs(layout.title - layout.view) < 3, `the title is centred (${layout.title} vs ${layout.view})`);
  assert.ok(Math.abs(layout.text - layout.view) < 3, `the text is centred (${layout.text} vs ${layout.view})`);
  assert.equal(layout.colour, "rgb(255, 90, 78)", "the caught colour of style.json's marks.caught");
  await shoot("caught");
  for (const name of ["mid", "spot", "seen"]) assert.ok(shots.has(name), `a moment for web-hider-${name}.png came`);
  // The cues in the order they came, each once per arrival: the page's own record of them.
  const cues = (await shown()).cues.split(" ");
  assert.ok(cues.includes("spot_reached") && cues.includes("robot_seen"), `cues ${cues}`);
  assert.equal(cues.filter((c) => c === "spot_reached").length, 1, "the spot reached once");
  assert.equal(cues.at(-1), "caught");
  assert.deepEqual(errors, []);
  await Promise.all([page.close(), inspector.close()]);
});

// A spectator is not told the hider's strategy (docs/protocol.md), so its key has no spot.
test("the sound box is remembered, and a spectator's key names the hider", async () => {
  const room = await createRoom(server.url, { map: "small-dense-room", hider: "person", seed: 3, strategy: "behind-desk" });
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${server.url}play/?room=${room.code}&role=spectator`);
  await page.waitForSelector('#view[data-status]:not([data-status="connecting"])');
  assert.equal(await page.isChecked("#sound"), true);
  await page.uncheck("#sound");
  await page.reload();
  await page.waitForSelector("#plan-legend li");
  assert.equal(await page.isChecked("#sound"), false, "the box is remembered");
  const legend = await page.$$eval("#plan-legend li", (lis) => lis.map((li) => [li.dataset.kind, li.textContent]));
  assert.deepEqual(legend.slice(-2), [["hider", "hider"], ["seeker", "robot"]]);
  assert.ok(!legend.some(([kind]) => kind === "spot"));
  await page.close();
});
