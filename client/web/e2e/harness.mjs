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
