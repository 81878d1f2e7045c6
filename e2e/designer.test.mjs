// The dynamic-damper designer and the run-up in a real browser (Debian's Chromium via
// playwright-core): on the paper's block, design for the vertical mode with 5 %, see the
// preview, the reduction (the command line's number) and the band shaded on the chart; mistune
// and see the reduction fall; add the damper and compare with the model before; the sweep
// player moves the cursor and the animation; the run-up in time draws; undo removes the damper.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync } from "node:fs";
import { join } from "node:path";
import { execFileSync } from "node:child_process";
import { ROOT, serve, browser, open, cli, fingerprint, tableFrequencies, sig4, clickAt, drawBlockOnBushings } from "./harness.mjs";

const SHOTS = process.env.SHOTS || join(ROOT, "e2e", "screenshots");
mkdirSync(SHOTS, { recursive: true });

let server;
let context;
before(async () => {
  server = await serve();
  context = await browser({ width: 1366, height: 900 });
});
after(async () => {
  await context?.close();
  await server?.close();
});

async function model(page) {
  return JSON.parse(await page.evaluate(() => window.__damperlab.model()));
}

async function openBlock(page) {
  const expected = cli("modes", "models/paper-block.json", "--json").modes.map((m) => sig4(m.frequency_hz));
  await page.selectOption("#model-select", "paper-block");
  await page.waitForFunction((e) => {
    const now = [...document.querySelectorAll("#modes-table tbody td.frequency")].map((c) => c.textContent.trim());
    return JSON.stringify(now) === JSON.stringify(e);
  }, expected);
  assert.deepEqual(await tableFrequencies(page), expected);
}

/// The reduction the panel reports (a fraction), once the panel shows the figures of `kind`.
async function reduction(page, kind) {
  await page.waitForSelector(`#designer-effect[data-kind="${kind}"] #designer-reduction`);
  return Number(await page.$eval("#designer-reduction", (d) => d.dataset.reduction));
}

/// Waits until the reported reduction differs from `before`, and returns it.
async function reductionChanged(page, before) {
  await page.waitForFunction((b) => {
    const d = document.querySelector("#designer-reduction");
    return d && Number(d.dataset.reduction) !== b;
  }, before);
  return Number(await page.$eval("#designer-reduction", (d) => d.dataset.reduction));
}

/// Pixels of the chart in the band's shade (the green at 13 % on white).
async function bandPixels(page) {
  return page.$eval("#chart-canvas", (c) => {
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - 222) <= 3 && Math.abs(d[i + 1] - 242) <= 3 && Math.abs(d[i + 2] - 237) <= 3) n++;
    }
    return n;
  });
}

/// The cursor's frequency, as the chart's read-out prints it.
async function cursorHz(page) {
  const text = await page.$eval("#chart-readout strong", (s) => s.textContent);
  return Number(/f = ([0-9.]+) Hz/.exec(text)[1]);
}

test("design on the block: preview, reduction and band, mistuning, add, sweep, run-up, undo", async () => {
  const { page, errors } = await open(context, server.url);
  await openBlock(page);
  await page.click("#designer-open");
  // The vertical mode (mode 2, 6.00 Hz), 5 %, the paper's rule.
  const vertical = await page.$$eval("#designer-mode option", (os) => os.find((o) => /— (5\.99\d*|6(\.00*)?) Hz/.test(o.textContent))?.value);
  assert.equal(vertical, "2");
  await page.selectOption("#designer-mode", vertical);
  await page.fill("#designer-mu", "5");
  await page.check("#designer-tuning-paper");
  const preview = await reduction(page, "preview");
  // The command line's numbers for the same damper and output.
  const expected = cli("design-damper", "models/paper-block.json", "--body", "block", "--at", "0,0.1",
    "--direction-deg", "90", "--mode", "2", "--mass-ratio", "0.05", "--output", "block@0,0.1:y", "--json");
  assert.ok(preview >= 0.95, `reduction ${preview}`);
  assert.ok(Math.abs(preview - expected.reduction_at_target) < 1e-9, `${preview} vs ${expected.reduction_at_target}`);
  const band = await page.$eval("#designer-band", (d) => [Number(d.dataset.lowHz), Number(d.dataset.highHz), d.textContent]);
  assert.ok(Math.abs(band[0] - expected.band_hz[0]) < 1e-5 * band[0], `${band} vs ${expected.band_hz}`);
  assert.ok(Math.abs(band[1] - expected.band_hz[1]) < 1e-5 * band[1], `${band} vs ${expected.band_hz}`);
  assert.match(band[2], /Hz \(.* rpm\) to .* wide/);
  assert.match(await page.textContent("#designer-reduction"), /% \(.* dB\)/);
  assert.match(await page.textContent("#designer-mistune-note"), /narrow region/);
  assert.match(await page.textContent("#designer-rayleigh"), /Rayleigh/);
  await page.waitForFunction(() => window.__damperlab.charts > 0);
  await page.waitForTimeout(300);
  assert.ok((await bandPixels(page)) > 500, "the band is shaded on the chart");
  await page.locator(".panel-designer").screenshot({ path: join(SHOTS, "30-designer-preview.png") });
  await page.locator(".panel-chart").screenshot({ path: join(SHOTS, "31-chart-preview.png") });

  // Mistuned: 10 % on k_d, the reduction falls; 10 % on the speed, the damper makes it worse.
  await page.fill("#designer-mistune", "10");
  const detuned = await reductionChanged(page, preview);
  assert.ok(detuned < preview - 0.01, `${detuned} vs ${preview}`);
  await page.selectOption("#designer-mistune-on", "speed");
  const offSpeed = await reductionChanged(page, detuned);
  assert.ok(offSpeed < 0, `speed +10 %: ${offSpeed}`);
  assert.match(await page.textContent("#designer-reduction"), /worse with the damper/);
  await page.locator(".panel-designer").screenshot({ path: join(SHOTS, "32-designer-mistuned.png") });
  // Den Hartog's optimum: less reduction at the target, far less harm off it.
  await page.check("#designer-tuning-den-hartog");
  const hartogOff = await reductionChanged(page, offSpeed);
  assert.ok(hartogOff > offSpeed + 0.5, `Den Hartog at speed +10 %: ${hartogOff} vs ${offSpeed}`);
  assert.match(await page.textContent("#designer-mistune-note"), /depth for robustness/);
  await page.fill("#designer-mistune", "0");
  const hartog = await reductionChanged(page, hartogOff);
  assert.ok(hartog < preview && hartog > 0.5, `Den Hartog at the target: ${hartog} vs ${preview}`);
  await page.locator(".panel-designer").screenshot({ path: join(SHOTS, "32b-designer-den-hartog.png") });
  await page.check("#designer-tuning-paper");
  await page.selectOption("#designer-mistune-on", "spring");
  assert.ok(Math.abs((await reductionChanged(page, hartog)) - preview) < 1e-12);

  // Add it: one step; the panel compares with the model before it.
  const chartBefore = await fingerprint(page, "#chart-canvas");
  await page.click("#designer-add");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies.length === 2);
  const after = await reduction(page, "baseline");
  assert.ok(after >= 0.95 && Math.abs(after - preview) < 1e-9, `${after} vs ${preview}`);
  assert.match(await page.textContent("#designer-effect"), /before the damper/);
  await page.waitForFunction((f) => {
    const c = document.querySelector("#chart-canvas");
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let h = 2166136261;
    for (let i = 0; i < d.length; i += 7) { h ^= d[i]; h = Math.imul(h, 16777619) >>> 0; }
    return h !== f;
  }, chartBefore);
  assert.ok((await bandPixels(page)) > 500, "the band is shaded after adding too");
  await page.locator(".panel-chart").screenshot({ path: join(SHOTS, "33-chart-before-after.png") });

  // The sweep player: the cursor runs up the range and the model view moves.
  await page.fill("#sweep-duration", "10");
  const f0 = await cursorHz(page);
  const view0 = await fingerprint(page, "#model-canvas");
  const analyses = await page.evaluate(() => window.__damperlab.recomputes.length);
  await page.click("#sweep-play");
  assert.equal(await page.getAttribute("#sweep-play", "aria-pressed"), "true");
  await page.waitForTimeout(1500);
  const f1 = await cursorHz(page);
  // A frame only moves the cursor: no analysis is redone while the sweep runs.
  assert.equal(await page.evaluate(() => window.__damperlab.recomputes.length), analyses);
  assert.ok(f1 !== f0, `the cursor moved: ${f0} → ${f1}`);
  // From the range's lower end (0.1 Hz), as the motors run up, not from the cursor (6 Hz):
  // after 1.5 s of a 10 s sweep to 10 Hz it is near 1.6 Hz.
  assert.ok(f1 > 0.1 && f1 < 3.5 && (f0 < 3.5 || f1 < f0), `the sweep starts at the range's lower end: ${f0} → ${f1}`);
  assert.notEqual(await fingerprint(page, "#model-canvas"), view0, "the model view animates");
  assert.equal(await page.$$eval("#sweep-readout tbody tr", (rs) => rs.length), 2, "with and without the damper");
  assert.match(await page.textContent("#sweep-readout"), /without: the model before the damper/);
  await page.locator(".panel-chart").screenshot({ path: join(SHOTS, "34-sweep.png") });
  await page.click("#sweep-play");
  assert.equal(await page.getAttribute("#sweep-play", "aria-pressed"), "false");
  const paused = await cursorHz(page);
  await page.waitForTimeout(400);
  assert.equal(await cursorHz(page), paused, "paused");
  // Played again, it resumes where it was paused.
  await page.click("#sweep-play");
  await page.waitForTimeout(300);
  const resumed = await cursorHz(page);
  await page.click("#sweep-play");
  assert.ok(resumed > paused && resumed < paused + 1.5, `resumed from ${paused}: ${resumed}`);

  // The run-up in time: its envelope over the steady state, peaks said.
  await page.click("#runup-run");
  await page.waitForSelector("#runup-summary", { timeout: 60000 });
  assert.match(await page.textContent("#runup-summary"), /steady-state peak .* run up in 10 s, peak/);
  const runInk = await page.$eval("#runup-canvas", (c) => {
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) n++;
    return n;
  });
  assert.ok(runInk > 2000, `run-up chart ink ${runInk}`);
  await page.locator(".sweep").screenshot({ path: join(SHOTS, "35-runup.png") });

  // Undo removes the damper.
  await page.click("#undo");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies.length === 1);
  assert.equal((await model(page)).bodies.length, 1);
  // With the damper undone the model is its baseline again: no "0 %" figures of a damper
  // that is not there.
  await page.waitForTimeout(300);
  assert.equal(await page.locator("#designer-reduction").count(), 0, "figures of an undone damper");
  assert.deepEqual(errors, []);
});

test("designing on a model without a load says there is nothing to reduce yet, then reports once a force acts", async () => {
  const { page, errors } = await open(context, server.url);
  await drawBlockOnBushings(page);
  await page.keyboard.press("Escape");
  await page.click("#designer-open");
  await page.waitForSelector("#designer-effect-undriven");
  assert.match(await page.locator("#designer-effect-undriven").textContent(), /Nothing drives the model yet/);
  assert.equal(await page.locator("#designer-reduction").count(), 0);
  // A vertical force on the block: the figures replace the note.
  await page.click('[data-tool="force"]');
  await clickAt(page, 0, 0);
  await page.waitForSelector("#designer-reduction");
  assert.equal(await page.locator("#designer-effect-undriven").count(), 0);
  assert.match(await page.locator("#designer-reduction").textContent(), /%/);
  assert.deepEqual(errors, []);
});

test("the designer opened from the keyboard takes the focus, and gives it back when it closes", async () => {
  const { page, errors } = await open(context, server.url);
  const focused = () => page.evaluate(() => document.activeElement?.id || document.activeElement?.tagName);
  await page.focus("#designer-open");
  await page.keyboard.press("Enter");
  await page.waitForFunction(() => document.activeElement?.id === "designer-body");
  await page.keyboard.press("Escape");
  await page.waitForSelector("#designer-open");
  await page.waitForFunction(() => document.activeElement?.id === "designer-open");
  // Closed by its × button, from the keyboard, too.
  await page.keyboard.press("Enter");
  await page.waitForFunction(() => document.activeElement?.id === "designer-body");
  await page.focus('button[aria-label="Close the designer"]');
  await page.keyboard.press("Enter");
  await page.waitForSelector("#designer-open");
  await page.waitForFunction(() => document.activeElement?.id === "designer-open");
  assert.equal(await focused(), "designer-open");
  assert.deepEqual(errors, []);
});

test("a run-up on a 90-DOF chain runs in slices, and a longer one is left to the command line", async () => {
  const { page, errors } = await open(context, server.url);
  const bin = process.env.DAMPERLAB_CLI;
  const text = bin ? execFileSync(bin, ["example-chain", "30"]) : execFileSync("cargo", ["run", "--quiet", "--bin", "damperlab", "--", "example-chain", "30"], { cwd: ROOT });
  await page.setInputFiles("#open-file", { name: "chain-30.json", mimeType: "application/json", buffer: text });
  await page.waitForFunction(() => document.querySelectorAll("#modes-table tbody tr").length === 90);
  await page.fill("#sweep-duration", "20");
  const start = Date.now();
  await page.click("#runup-run");
  await page.waitForSelector("#runup-summary", { timeout: 60000 });
  const ms = Date.now() - start;
  assert.match(await page.textContent("#runup-status"), /time steps of/);
  await page.locator(".sweep").screenshot({ path: join(SHOTS, "36-runup-chain.png") });
  await page.fill("#sweep-duration", "60");
  await page.click("#runup-run");
  await page.waitForFunction(() => /too many for the page/.test(document.querySelector("#runup-status").textContent));
  assert.match(await page.textContent("#runup-status"), /damperlab runup FILE --from 0\.1 --to 10 --duration 60/);
  console.log(`chain run-up of 20 s: ${ms} ms in the page`);
  assert.deepEqual(errors, []);
});

test("with reduced motion the sweep does not start by itself", async () => {
  const page = context.pages()[0];
  await page.emulateMedia({ reducedMotion: "reduce" });
  const { page: p, errors } = await open(context, server.url);
  await openBlock(p);
  await p.waitForTimeout(500);
  assert.equal(await p.getAttribute("#sweep-play", "aria-pressed"), "false");
  const f = await cursorHz(p);
  await p.waitForTimeout(500);
  assert.equal(await cursorHz(p), f);
  await p.emulateMedia({ reducedMotion: "no-preference" });
  assert.deepEqual(errors, []);
});
