// Shared set-up for the browser tests and measurements: a static server for dist/ under a
// sub-path (as on a course page), and Debian's Chromium driven by playwright-core.
import { createServer } from "node:http";
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import { extname, join, normalize } from "node:path";
import { fileURLToPath } from "node:url";
import { mkdtempSync, readFileSync } from "node:fs";
import { execFileSync } from "node:child_process";
import { tmpdir } from "node:os";

export const ROOT = fileURLToPath(new URL("..", import.meta.url));
export const DIST = join(ROOT, "dist");
export const BASE_PATH = "/course/damperlab/";
const BLANK = "__blank.html";

const TYPES = {
  ".html": "text/html; charset=utf-8", ".js": "text/javascript", ".mjs": "text/javascript",
  ".wasm": "application/wasm", ".css": "text/css", ".json": "application/json", ".png": "image/png",
};

/// Serves dist/ at BASE_PATH. `overrides` maps a file name to a function rewriting its text
/// (to play a new release to the service worker).
export async function serve(overrides = {}) {
  const server = createServer(async (req, res) => {
    const url = new URL(req.url, "http://localhost");
    if (!url.pathname.startsWith(BASE_PATH)) {
      res.writeHead(404).end("not found");
      return;
    }
    let name = decodeURIComponent(url.pathname.slice(BASE_PATH.length)) || "index.html";
    if (name === BLANK) {
      // A page of the app's origin that is not the app (see `open`).
      res.writeHead(200, { "content-type": "text/html; charset=utf-8" }).end("<!DOCTYPE html><title>blank</title><link rel=\"icon\" href=\"data:,\">");
      return;
    }
    name = normalize(name).replace(/^(\.\.[/\\])+/, "");
    try {
      let body = await readFile(join(DIST, name));
      if (overrides[name]) body = Buffer.from(overrides[name](body.toString("utf8")));
      // As GitHub Pages and most static hosts do: the page's files may be fetched from a
      // sandboxed frame (an opaque origin), as in a course page's embed.
      res.writeHead(200, {
        "content-type": TYPES[extname(name)] || "application/octet-stream",
        "cache-control": "no-cache",
        "access-control-allow-origin": "*",
      });
      res.end(body);
    } catch {
      res.writeHead(404).end("not found");
    }
  });
  await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
  const { port } = server.address();
  return { url: `http://127.0.0.1:${port}${BASE_PATH}`, close: () => new Promise((r) => server.close(r)), overrides };
}

const require = createRequire(import.meta.url);
function playwright() {
  const paths = (process.env.NODE_PATH || "").split(":").filter(Boolean);
  for (const p of paths) {
    try { return require(join(p, "playwright-core")); } catch { /* next */ }
  }
  return require("playwright-core");
}

/// The text of a file of an npm package installed beside playwright-core (NODE_PATH), e.g.
/// `npmText("jsqr/dist/jsQR.js")`: a browser build to inject into the page.
export function npmText(path) {
  for (const p of (process.env.NODE_PATH || "").split(":").filter(Boolean)) {
    try { return readFileSync(require.resolve(join(p, path)), "utf8"); } catch { /* next */ }
  }
  return readFileSync(require.resolve(path), "utf8");
}

/// A fresh Chromium profile (so every run starts with no service worker or cache).
export async function browser({ width = 1366, height = 768, scale = 1, touch = false } = {}) {
  const { chromium } = playwright();
  const context = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), "damperlab-e2e-")), {
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    viewport: { width, height },
    deviceScaleFactor: scale,
    hasTouch: touch,
    isMobile: touch,
    args: [
      "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
    ],
  });
  return context;
}

/// Opens the page, collecting console errors and page errors. Unless `keep`, the browser's
/// storage for the page is emptied first, so an earlier test's autosave does not carry over.
export async function open(context, url, { keep = false } = {}) {
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  if (!keep) {
    // A page of the same origin that is not the app: no autosave timer can run there.
    await page.goto(new URL(BLANK, url).href);
    await page.evaluate(() => localStorage.clear());
  }
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForSelector("#modes-table tbody tr");
  await page.waitForFunction(() => window.__damperlab && window.__damperlab.charts > 0);
  return { page, errors };
}

/// Counts a canvas's pixels that are not white (its ink).
export async function ink(page, selector) {
  return page.$eval(selector, (c) => {
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) n++;
    return n;
  });
}

/// A short fingerprint of a canvas's pixels.
export async function fingerprint(page, selector) {
  return page.$eval(selector, (c) => {
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let h = 2166136261;
    for (let i = 0; i < d.length; i += 7) { h ^= d[i]; h = Math.imul(h, 16777619) >>> 0; }
    return h;
  });
}

/// The frequency column of the modes table, as numbers.
export async function tableFrequencies(page) {
  return page.$$eval("#modes-table tbody td.frequency", (cells) => cells.map((c) => c.textContent.trim()));
}

/// Client pixels of a model point (m), through the page's contract.
export async function toClient(page, x, y) {
  return page.evaluate(([x, y]) => window.__damperlab.toClient(x, y), [x, y]);
}

/// A mouse drag between two model points, in `steps` moves.
export async function mouseDrag(page, from, to, { steps = 8, up = true } = {}) {
  const a = await toClient(page, ...from);
  const b = await toClient(page, ...to);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move(b.x, b.y, { steps });
  if (up) await page.mouse.up();
}

/// A mouse click at a model point.
export async function clickAt(page, x, y) {
  const p = await toClient(page, x, y);
  await page.mouse.click(p.x, p.y);
}

/// From a new model, with the pointer: a 0.4 × 0.2 m block dragged out at the origin and two
/// bushings under its bottom corners (the body and bushing tools; the bushing tool stays on).
export async function drawBlockOnBushings(page) {
  await page.click("#new-model");
  await page.click('[data-tool="body"]');
  await mouseDrag(page, [-0.2, -0.1], [0.2, 0.1], { steps: 10 });
  await page.click('[data-tool="bushing"]');
  await clickAt(page, -0.2, -0.1);
  await clickAt(page, 0.2, -0.1);
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).springs.length === 2);
}

/// A one-finger drag between two model points, as real touch events (the browser makes them
/// pointer events of type "touch").
export async function touchDrag(page, from, to, steps = 8) {
  const a = await toClient(page, ...from);
  const b = await toClient(page, ...to);
  const cdp = await page.context().newCDPSession(page);
  const point = (p) => [{ x: p.x, y: p.y, id: 1 }];
  await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: point(a) });
  for (let k = 1; k <= steps; k++) {
    const p = { x: a.x + ((b.x - a.x) * k) / steps, y: a.y + ((b.y - a.y) * k) / steps };
    await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: point(p) });
  }
  await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
  await cdp.detach();
}

/// A finger's tap on model point `at` (a finger drags only the part it has tapped).
export async function touchTap(page, at) {
  const a = await toClient(page, ...at);
  const cdp = await page.context().newCDPSession(page);
  await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: [{ x: a.x, y: a.y, id: 1 }] });
  await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
  await cdp.detach();
}

/// Waits until the modes table shows something other than `before`.
export async function tableChanged(page, before) {
  await page.waitForFunction((b) => {
    const now = [...document.querySelectorAll("#modes-table tbody td.frequency")].map((c) => c.textContent.trim());
    return JSON.stringify(now) !== JSON.stringify(b);
  }, before);
}

/// Runs the command line and parses its JSON output.
export function cli(...args) {
  // The test command builds the CLI and names it; else build and run it through cargo.
  const bin = process.env.DAMPERLAB_CLI;
  const out = bin
    ? execFileSync(bin, args, { cwd: ROOT })
    : execFileSync("cargo", ["run", "--quiet", "--bin", "damperlab", "--", ...args], { cwd: ROOT });
  return JSON.parse(out.toString());
}

/// `x` to 4 significant figures, as the page prints it.
export function sig4(x) {
  if (x === 0) return "0";
  return Number(x.toPrecision(4)).toString();
}
