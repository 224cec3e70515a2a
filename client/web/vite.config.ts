// Five pages, served by cdp-server from the build's output folder: the lobby (/), the hider's
// play page (/play/), the inspector (/inspect/), a study's participant page (/study/) and the
// operator's study dashboard (/dashboard/).
// CDP_WEB_OUT_DIR is set by the CMake build. The look is ../../assets/style.json, imported by
// src/style.ts and bundled with the fonts and sounds it names (assets/README.md).
import { defineConfig } from "vitest/config";
import { resolve } from "node:path";

// The style, the fonts and the sounds both clients share (assets/README.md), outside this folder.
const ASSETS = resolve(__dirname, "../../assets");

export default defineConfig({
  // Unit tests only; the browser tests in e2e/ run under node --test (tests/web/CMakeLists.txt).
  test: { include: ["src/**/*.test.ts"] },
  // The dev server and Vitest may serve files of assets/ (the sounds as URLs, the fonts).
  server: { fs: { allow: [__dirname, ASSETS] } },
  build: {
    outDir: process.env.CDP_WEB_OUT_DIR ?? "dist",
    emptyOutDir: true,
    rollupOptions: {
      input: {
        lobby: resolve(__dirname, "index.html"),
        play: resolve(__dirname, "play/index.html"),
        inspect: resolve(__dirname, "inspect/index.html"),
        study: resolve(__dirname, "study/index.html"),
        dashboard: resolve(__dirname, "dashboard/index.html"),
      },
    },
  },
});
