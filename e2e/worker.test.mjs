// Large models in the browser: analysed in the page's worker while the page keeps answering
// input, superseded by a newer edit, deferred while dragged, and with the command line's
// results. Prints the measured input delays (figures, medians; the assertion is the 100 ms
// goal of issue 8).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { ROOT, serve, browser, open, mouseDrag, tableFrequencies, cli, sig4 } from "./harness.mjs";
import { mkdirSync, mkdtempSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { tmpdir } from "node:os";

const SHOTS = process.env.SHOTS || join(ROOT, "e2e", "screenshots");
mkdirSync(SHOTS, { recursive: true });

const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };

function chain(bodies, dashpots) {
  const args = ["example-chain", String(bodies), ...(dashpots ? ["--dashpots"] : [])];
  const bin = process.env.DAMPERLAB_CLI;
  return bin ? execFileSync(bin, args) : execFileSync("cargo", ["run", "--quiet", "--bin", "damperlab", "--", ...args], { cwd: ROOT });
}

let server;
let context;
before(async () => {
  server = await serve();
  context = await browser();
});
after(async () => {
  await context?.close();
  await server?.close();
});

/// Input delay: from the key event's creation to its handler (the main thread's queueing
/// delay, as First Input Delay measures it), and the longest tasks the page ran meanwhile.
async function recordInput(page) {
  await page.evaluate(() => {
    window.__delays = [];
    window.__longTasks = [];
    window.addEventListener("keydown", (e) => window.__delays.push(performance.now() - e.timeStamp), true);
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push(e.duration);
    }).observe({ type: "longtask" });
  });
}

/// Presses Shift `count` times, 150 ms apart (only while `whileShown` is on the page, if
/// given); the round trips to the page.
async function pressKeys(page, count, whileShown) {
  const roundTrips = [];
  for (let k = 0; k < count && (!whileShown || (await page.isVisible(whileShown))); k++) {
    await page.keyboard.press("Shift");
    const t = performance.now();
    await page.evaluate(() => 0);
    roundTrips.push(performance.now() - t);
    await page.waitForTimeout(150);
  }
  return roundTrips;
}

test("the 500-body chain: analysed in the worker, input answered meanwhile, a newer edit supersedes", async () => {
  const { page, errors } = await open(context, server.url);
  await recordInput(page);
  await page.setInputFiles("#open-file", { name: "chain-500.json", mimeType: "application/json", buffer: chain(500, false) });
  await page.waitForSelector("#analysing", { timeout: 30000 });
  // The analysis takes about 1.2 s on a quiet machine (since the banded eigensolver; 3.2 s
  // before): three keys fit in it, and the edit that supersedes it.
  const roundTrips = await pressKeys(page, 3);
  assert.equal(await page.evaluate(() => window.__damperlab.workerAnalyses || 0), 0, "the analysis took under half a second?");

  // The newer edit: the first spring's first number.
  await page.click("#part-spring0");
  const field = page.locator("#inspector .field input.number").first();
  const base = Number(await field.inputValue());
  await field.fill(String(base * 1.5));
  await field.press("Enter");
  await page.waitForFunction(() => (window.__damperlab.workerSuperseded || 0) >= 1, null, { timeout: 10000 });
  assert.ok(await page.isVisible("#analysing"), "no sign of the newer analysis");
  // The keys that follow measure the page while the analysis runs, not behind the edit's own
  // rendering of a 500-body model.
  await page.locator("#model-canvas").focus();
  await page.waitForTimeout(200);
  const during = await pressKeys(page, 9, "#analysing");
  roundTrips.push(...during);

  const delays = await page.evaluate(() => window.__delays);
  const longest = await page.evaluate(() => Math.max(0, ...window.__longTasks));
  console.log(`500-body chain (1500 DOF) in the worker: input delay median ${median(delays).toFixed(1)} ms, max ${Math.max(...delays).toFixed(1)} ms over ${delays.length} keys; round trip to the page median ${median(roundTrips).toFixed(1)} ms; longest task meanwhile ${longest.toFixed(0)} ms`);
  assert.ok(during.length >= 2, `only ${during.length} keys pressed while the newer analysis ran`);
  assert.ok(delays.length >= roundTrips.length, `${delays.length} key events arrived for ${roundTrips.length} keys`);
  assert.ok(median(delays) < 100, `input delay median ${median(delays)} ms`);
  assert.ok(Math.max(...delays) < 100, `input delay max ${Math.max(...delays)} ms`);

  // The results come, of the newest model only: one analysis delivered, 1500 modes, the table
  // filled a chunk of rows per task (the longest task from here to the full table is printed).
  await page.evaluate(() => { window.__longTasks = []; });
  await page.waitForSelector("#analysing", { state: "detached", timeout: 900000 });
  const ms = await page.evaluate(() => window.__damperlab.lastWorkerMs);
  console.log(`500-body chain: the worker's analysis took ${(ms / 1000).toFixed(1)} s`);
  assert.equal(await page.evaluate(() => window.__damperlab.workerAnalyses), 1);
  // Rayleigh damping is exact from the modes: one message, no first results before it.
  assert.equal(await page.evaluate(() => window.__damperlab.workerPartials || 0), 0);
  await page.waitForSelector('#modes-table[aria-busy="false"]', { timeout: 30000 });
  assert.equal(await page.$$eval("#modes-table tbody tr", (r) => r.length), 1500);
  const arrival = await page.evaluate(() => [...window.__longTasks]);
  console.log(`500-body chain: its results shown in tasks of at most ${Math.max(0, ...arrival).toFixed(0)} ms (long tasks: ${arrival.map((t) => t.toFixed(0)).join(", ")} ms)`);
  const edited = JSON.parse(await page.evaluate(() => window.__damperlab.model()));
  assert.ok(Object.values(edited.springs[0]).flat().includes(base * 1.5), "the edit is not in the model");
  // Then the mode animates: how fast the page paints 500 bodies.
  const frames = await page.evaluate(async () => {
    const before = window.__damperlab.frames || 0;
    await new Promise((r) => setTimeout(r, 2000));
    return (window.__damperlab.frames || 0) - before;
  });
  console.log(`500-body chain: then the mode animates at ${(frames / 2).toFixed(1)} frames/s`);
  // The Method view's modal matrices would be products of 1500 × 1500 matrices (6 s in the
  // page): it says that instead, and the page goes on answering.
  await page.evaluate(() => { window.__longTasks = []; });
  await page.click("#glass-method");
  const note = await page.waitForSelector("#method-too-large", { timeout: 10000 });
  assert.match(await note.textContent(), /1500 DOFs.*up to 150.*damperlab matrices/s);
  await page.waitForTimeout(500);
  const methodTask = await page.evaluate(() => Math.max(0, ...window.__longTasks));
  console.log(`500-body chain: opening the Method view, longest task ${methodTask.toFixed(0)} ms`);
  assert.deepEqual(errors, []);
});

test("the 500-body chain with dashpots: its frequencies and response within seconds, the damping after, input answered meanwhile", async () => {
  const { page, errors } = await open(context, server.url);
  await recordInput(page);
  const t0 = Date.now();
  await page.setInputFiles("#open-file", { name: "chain-500d.json", mimeType: "application/json", buffer: chain(500, true) });
  // Its first results by the banded direct sweep (about 6 s on a quiet machine; 101 s by the
  // Woodbury correction before).
  await page.waitForFunction(() => (window.__damperlab.workerPartials || 0) >= 1, null, { timeout: 300000 });
  const first = await page.evaluate(() => window.__damperlab.lastWorkerPartialMs);
  console.log(`500-body chain with dashpots (1500 DOF): first results after ${(first / 1000).toFixed(1)} s (${((Date.now() - t0) / 1000).toFixed(1)} s from the file's choice)`);
  assert.ok(await page.isVisible("#damping-follows"), "no note that the damping follows");
  assert.equal(await page.evaluate(() => window.__damperlab.workerAnalyses || 0), 0, "the damped poles took seconds?");
  // Every mode's row (the table stays `aria-busy` until the exact damping is there too).
  await page.waitForFunction(() => document.querySelectorAll("#modes-table tbody tr").length === 1500, null, { timeout: 60000 });
  assert.equal(await page.getAttribute("#modes-table", "aria-busy"), "true");
  // The response is drawn: the chart's cursor reads an amplitude.
  const reading = await page.$eval("#chart-canvas", (c) => c.getAttribute("aria-valuetext"));
  assert.match(reading, /Hz, .* \d[\d.]* (m|mm|µm|nm)\b/, `the chart reads ${reading}`);
  await page.screenshot({ path: join(SHOTS, "worker-500-dashpots-first.png") });
  // Input while the damped poles are computed and the mode animates (a figure: the page's
  // 40 frames/s or so of 500 bodies, drawn plainly in the crowded view, leave it 15-25 ms).
  await page.evaluate(() => { window.__delays = []; });
  await page.locator("#model-canvas").focus();
  await pressKeys(page, 6, "#damping-follows");
  const delays = await page.evaluate(() => window.__delays);
  console.log(`500-body chain with dashpots: input delay while its damped poles are computed and its mode animates, median ${median(delays).toFixed(1)} ms, max ${Math.max(...delays).toFixed(1)} ms over ${delays.length} keys`);
  assert.ok(delays.length >= 2, `${delays.length} key events arrived`);
  // Another model supersedes the poles' long wait: the note goes, the worker is ended.
  await page.selectOption("#model-select", "sdof");
  await page.waitForSelector("#damping-follows", { state: "detached", timeout: 10000 });
  await page.waitForFunction(() => document.querySelectorAll("#modes-table tbody tr").length === 1, null, { timeout: 10000 });
  assert.deepEqual(errors, []);
});

test("above the live limit: the worker's modes are the command line's; a drag is analysed when it ends", async () => {
  const { page, errors } = await open(context, server.url);
  await page.setInputFiles("#open-file", { name: "chain-40.json", mimeType: "application/json", buffer: chain(40, true) });
  await page.waitForFunction(() => (window.__damperlab.workerAnalyses || 0) >= 1, null, { timeout: 120000 });
  await page.waitForSelector("#analysing", { state: "detached", timeout: 120000 });
  const dir = mkdtempSync(join(tmpdir(), "damperlab-worker-"));
  const file = join(dir, "chain-40.json");
  writeFileSync(file, await page.evaluate(() => window.__damperlab.model()));
  const expected = cli("modes", file, "--json").modes.map((m) => sig4(m.frequency_hz));
  assert.equal(expected.length, 120);
  assert.deepEqual(await tableFrequencies(page), expected);
  // With dashpots the worker sent its results first without the damped poles, then with
  // them; the page computed none itself (that would hold it for the poles' whole time).
  assert.equal(await page.evaluate(() => window.__damperlab.workerPartials), 1);
  assert.equal(await page.evaluate(() => window.__damperlab.dampedModes || 0), 0);
  await page.waitForSelector("#damping-follows", { state: "detached", timeout: 10000 });
  assert.doesNotMatch((await page.$$eval("#modes-table tbody tr td:nth-child(3)", (c) => c.map((x) => x.textContent))).join(" "), /…/);

  // Dragging a body: the page says it analyses when the drag ends, then does.
  const before = await page.evaluate(() => window.__damperlab.workerAnalyses);
  const canvasTop = () => page.$eval("#model-canvas", (c) => c.getBoundingClientRect().top);
  const top = await canvasTop();
  await mouseDrag(page, [14 * 0.4, 0.0], [14 * 0.4 + 0.3, 0.2], { up: false });
  await page.waitForSelector("#analysis-deferred", { timeout: 5000 });
  // The note does not move the view under the pointer (it once pushed it 55 px down, and the
  // drag's point with it).
  assert.equal(await canvasTop(), top, "the model view moved under the pointer");
  // The results shown meanwhile are the model's before the drag: greyed.
  assert.equal(await page.$$(".layout.stale-results").then((x) => x.length), 1);
  assert.equal(await page.evaluate(() => window.__damperlab.workerAnalyses), before, "analysed during the drag");
  await page.mouse.up();
  await page.waitForFunction((b) => window.__damperlab.workerAnalyses > b, before, { timeout: 120000 });
  assert.equal(await page.$$("#analysis-deferred").then((x) => x.length), 0);
  await page.waitForSelector(".layout.stale-results", { state: "detached", timeout: 120000 });
  writeFileSync(file, await page.evaluate(() => window.__damperlab.model()));
  const moved = cli("modes", file, "--json").modes.map((m) => sig4(m.frequency_hz));
  assert.notDeepEqual(moved, expected, "the drag changed nothing");
  assert.deepEqual(await tableFrequencies(page), moved);
  assert.deepEqual(errors, []);
});

test("offline after the first visit, the worker still analyses (the service worker caches it)", async () => {
  const ctx = await browser();
  try {
    const { page, errors } = await open(ctx, server.url);
    await page.evaluate(async () => { await navigator.serviceWorker.ready; });
    await page.reload();
    await page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 10000 });
    await page.waitForSelector("#modes-table tbody tr");
    // The release's cache holds the worker's script beside the module it loads.
    const cached = await page.evaluate(async () => {
      const names = [];
      for (const key of await caches.keys()) {
        for (const r of await (await caches.open(key)).keys()) names.push(new URL(r.url).pathname.split("/").pop());
      }
      return names;
    });
    assert.ok(cached.includes("worker.js"), `cached: ${cached}`);
    assert.ok(cached.some((n) => n.endsWith("_bg.wasm")), `cached: ${cached}`);
    await ctx.setOffline(true);
    await page.reload();
    await page.waitForSelector("#modes-table tbody tr", { timeout: 10000 });
    await page.setInputFiles("#open-file", { name: "chain-40.json", mimeType: "application/json", buffer: chain(40, true) });
    await page.waitForFunction(() => (window.__damperlab.workerAnalyses || 0) >= 1, null, { timeout: 120000 });
    assert.equal(await page.$$eval("#modes-table tbody tr", (r) => r.length), 120);
    assert.deepEqual(errors.filter((e) => !/ERR_INTERNET_DISCONNECTED/.test(e)), []);
  } finally {
    await ctx.setOffline(false);
    await ctx.close();
  }
});
