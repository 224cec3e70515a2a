// What the browser tests share: a cdp-server started as a child process on a free loopback port
// with a fresh session log, and Debian's Chromium driven headless by playwright-core.
//
//   CDP_SERVER       the cdp-server binary (default: ../../build/bin/cdp-server)
//   CDP_WEB_ROOT     the built web client (default: ../../build/web, where the build puts it)
//   CDP_SCREENSHOTS  where screenshots are written (default: ../../build/screenshots)
//   CHROMIUM         the browser (default: /usr/bin/chromium)

import { spawn } from "node:child_process";
import { mkdtempSync, mkdirSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, "../../..");
export const TOKEN = "e2e-inspector-token";
export const screenshots = resolve(process.env.CDP_SCREENSHOTS ?? join(repo, "build/screenshots"));
mkdirSync(screenshots, { recursive: true });

// `args`: more of cdp-server's options, e.g. { args: ["--study", file] }.
export async function startServer({ args = [] } = {}) {
  const bin = process.env.CDP_SERVER ?? join(repo, "build/bin/cdp-server");
  const webRoot = process.env.CDP_WEB_ROOT ?? join(repo, "build/web");
  const dir = mkdtempSync(join(tmpdir(), "cdp-web-e2e-"));
  const child = spawn(
    bin,
    ["--port", "0", "--db", join(dir, "sessions.sqlite"), "--web-root", webRoot, "--inspector-token", TOKEN,
     "--log-level", "warn", ...args],
    { stdio: ["ignore", "pipe", "pipe"] },
  );
  let stderr = "";
  child.stderr.on("data", (d) => (stderr += d));
  const url = await new Promise((ok, fail) => {
    let out = "";
    const timer = setTimeout(() => fail(new Error(`cdp-server did not start: ${stderr}`)), 20000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/http:\/\/[^\s/]+:\d+\//);
      if (m) {
        clearTimeout(timer);
        ok(m[0]);
      }
    });
    child.on("exit", (code) => fail(new Error(`cdp-server exited with ${code}: ${stderr}`)));
  });
  return {
    url,
    db: join(dir, "sessions.sqlite"),
    async stop() {
      child.kill("SIGTERM");
      await new Promise((ok) => (child.exitCode !== null ? ok() : child.on("exit", ok)));
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

export async function launchBrowser() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    // A closed network: no background connections, no first-run work.
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
           "--disable-component-update", "--disable-sync"],
  });
}

export async function createRoom(url, request) {
  const res = await fetch(new URL("/api/rooms", url), {
    method: "POST",
    headers: { "Content-Type": "application/json", Authorization: `Bearer ${TOKEN}` },
    body: JSON.stringify(request),
  });
  const body = await res.json();
  if (res.status !== 201) throw new Error(`POST /api/rooms: ${res.status} ${JSON.stringify(body)}`);
  return body;
}

// Holds `key` for about `ms` and returns how long the page saw it held (its keyup's timeStamp
// minus its keydown's). On a loaded machine the wait overshoots, and a test that judges a hold by
// the time it asked for judges the machine instead; the steps a hold plays follow from how long
// it really lasted.
export async function holdKey(page, key, ms) {
  await page.evaluate(() => {
    if (window.__holds) return;
    window.__holds = [];
    window.addEventListener("keydown", (e) => !e.repeat && window.__holds.push({ down: e.timeStamp }), true);
    window.addEventListener("keyup", (e) => {
      const h = window.__holds.at(-1);
      if (h && h.up === undefined) h.up = e.timeStamp;
    }, true);
  });
  await page.keyboard.down(key);
  await page.waitForTimeout(ms);
  await page.keyboard.up(key);
  return page.evaluate(() => {
    const h = window.__holds.at(-1);
    return h.up - h.down;
  });
}

// The steps a hold of `held` ms plays by the play page's rule (controls.ts: one at the press, one
// at 300 ms, then one every 200 ms), as the set of counts allowed: a hold that ends within 50 ms
// of a repeat's time may or may not reach it, by where the page's frames fall.
export function stepsForHold(held) {
  const rule = (t) => 1 + (t >= 300 ? 1 + Math.floor((t - 300) / 200) : 0);
  return new Set([rule(held - 50), rule(held + 50)]);
}
