// How long the hider's first-person view takes to draw in headless Chromium (software
// rendering, no GPU): one frame per step, as the page draws it. Plays a lock-step game on each
// map with a walking hider and prints the per-frame times as a Markdown table row per map.
//
//   node bench/render_bench.mjs [STEPS]        (from client/web; needs the build's cdp-server)

import { createRoom, launchBrowser, startServer } from "../e2e/harness.mjs";

const steps = Number(process.argv[2] ?? 60);
const maps = ["small-dense-room", "medium-dense-room", "large-sparse-room", "crossroad"];
const server = await startServer();
const browser = await launchBrowser();
const quantile = (xs, q) => xs.slice().sort((a, b) => a - b)[Math.min(xs.length - 1, Math.floor(q * xs.length))];
console.log(`| map | frames | p50 ms | p90 ms | max ms |  (800x480 canvas, ${steps} steps)`);
console.log("|---|--:|--:|--:|--:|");
try {
  for (const map of maps) {
    const room = await createRoom(server.url, { map, hider: "person", seed: 1, step_limit: steps + 1 });
    const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
    await page.goto(`${server.url}play/?room=${room.code}`);
    await page.waitForSelector('#view[data-step="0"]');
    const times = [];
    const keys = ["KeyW", "KeyW", "KeyQ", "KeyW", "KeyE", "KeyA", "KeyW", "KeyD", "KeyS"];
    for (let i = 0; i < steps * 3 && times.length < steps; i++) {
      const before = await page.$eval("#view", (v) => ({ step: Number(v.dataset.step), errors: Number(v.dataset.errors ?? 0) }));
      await page.keyboard.press(keys[i % keys.length]);
      await page.waitForFunction(
        (b) => {
          const v = document.getElementById("view");
          return Number(v.dataset.step) > b.step || Number(v.dataset.errors ?? 0) > b.errors || v.dataset.status === "ended";
        },
        before,
      );
      const v = await page.$eval("#view", (el) => ({ step: Number(el.dataset.step), ms: Number(el.dataset.renderMs), status: el.dataset.status }));
      if (v.step > before.step) times.push(v.ms);
      if (v.status === "ended") break;
    }
    console.log(`| ${map} | ${times.length} | ${quantile(times, 0.5).toFixed(2)} | ${quantile(times, 0.9).toFixed(2)} | ${Math.max(...times).toFixed(2)} |`);
    await page.close();
  }
} finally {
  await browser.close();
  await server.stop();
}
