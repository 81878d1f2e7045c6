// Real-browser tests of the built page (dist/), in Debian's Chromium via playwright-core.
// Run: node --test e2e/  (scripts/test.sh does, after `trunk build --release`).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { ROOT, serve, browser, open, ink, fingerprint, tableFrequencies, cli, sig4 } from "./harness.mjs";

const SHOTS = process.env.SHOTS || join(ROOT, "e2e", "screenshots");
mkdirSync(SHOTS, { recursive: true });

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

test("loads without console errors and shows the CLI's natural frequencies", async () => {
  const { page, errors } = await open(context, server.url);
  const expected = cli("modes", "models/paper-block-damper.json", "--json").modes.map((m) => sig4(m.frequency_hz));
  const shown = await tableFrequencies(page);
  assert.deepEqual(shown, expected);
  assert.equal(await page.$eval("#model-select", (s) => s.value), "paper-block-damper");
  assert.deepEqual(errors, []);
  await page.screenshot({ path: join(SHOTS, "01-first-visit.png"), fullPage: true });
});

test("the model view and the chart are drawn", async () => {
  const { page } = await open(context, server.url);
  const model = await ink(page, "#model-canvas");
  const chart = await ink(page, "#chart-canvas");
  const total = await page.$eval("#chart-canvas", (c) => c.width * c.height);
  assert.ok(model > 2000, `model view has only ${model} inked pixels`);
  assert.ok(chart > 0.02 * total, `chart has only ${chart} of ${total} pixels inked`);
  await page.locator(".panel-chart").screenshot({ path: join(SHOTS, "02-chart.png") });
  await page.locator(".panel-model").screenshot({ path: join(SHOTS, "03-model-view.png") });
});

test("editing a stiffness updates the results; invalid values are refused with a message", async () => {
  const { page, errors } = await open(context, server.url);
  await page.click("#part-spring0");
  const field = page.locator("#field-spring0-ky");
  await field.waitFor();
  const before = await tableFrequencies(page);
  const chartBefore = await fingerprint(page, "#chart-canvas");
  await field.fill("5000");
  await field.press("Enter");
  await page.waitForFunction((b) => {
    const now = [...document.querySelectorAll("#modes-table tbody td.frequency")].map((c) => c.textContent.trim());
    return JSON.stringify(now) !== JSON.stringify(b);
  }, before);
  const after = await tableFrequencies(page);
  assert.notDeepEqual(after, before);
  await page.waitForFunction(() => window.__damperlab.charts >= 2);
  assert.notEqual(await fingerprint(page, "#chart-canvas"), chartBefore, "the chart did not change");
  // The CLI agrees on the edited model: write it out through the page's own JSON.
  for (const bad of ["-5", "abc"]) {
    const f = page.locator("#field-spring0-ky");
    await f.fill(bad);
    await f.press("Enter");
    const message = await page.locator("#field-spring0-ky-error").textContent();
    assert.match(message, bad === "-5" ? /ky must be ≥ 0, got -5/ : /"abc" is not a number/);
    assert.deepEqual(await tableFrequencies(page), after, "the results changed after an invalid value");
    assert.equal(await page.locator("#field-spring0-ky").inputValue(), bad, "the typed text was lost");
  }
  await page.locator(".panel-properties").screenshot({ path: join(SHOTS, "04-invalid-value.png") });
  assert.deepEqual(errors, []);
});

test("the mode animation runs, and pausing stops it", async () => {
  const { page } = await open(context, server.url);
  const a = await fingerprint(page, "#model-canvas");
  await page.waitForTimeout(350);
  const b = await fingerprint(page, "#model-canvas");
  assert.notEqual(a, b, "two frames of the animation are the same");
  const frames = await page.evaluate(() => window.__damperlab.frames);
  assert.ok(frames > 3);
  await page.click("#play-pause");
  await page.waitForTimeout(100);
  const c = await fingerprint(page, "#model-canvas");
  const framesPaused = await page.evaluate(() => window.__damperlab.frames);
  await page.waitForTimeout(400);
  assert.equal(await fingerprint(page, "#model-canvas"), c, "the picture changed while paused");
  assert.equal(await page.evaluate(() => window.__damperlab.frames), framesPaused, "frames were drawn while paused");
  await page.click("#play-pause");
  await page.waitForTimeout(300);
  assert.notEqual(await fingerprint(page, "#model-canvas"), c, "playing again did not restart the animation");
});

test("choosing a mode and the forced response, and dragging the excitation cursor", async () => {
  const { page } = await open(context, server.url);
  await page.click('#modes-table tr[data-mode="3"] .row-button');
  await page.click("#play-pause");
  await page.locator(".panel-model").screenshot({ path: join(SHOTS, "05-mode-3.png") });
  await page.click("#animate-forced");
  await page.locator(".panel-model").screenshot({ path: join(SHOTS, "06-forced-at-6-hz.png") });
  // At the damper's tuning (6.00 Hz) the block's top barely moves while the damper swings.
  const readout = await page.locator("#chart-readout").textContent();
  assert.match(readout, /f = 5\.997 Hz/);
  await page.locator("#chart-canvas").scrollIntoViewIfNeeded();
  const box = await page.locator("#chart-canvas").boundingBox();
  await page.mouse.move(box.x + box.width * 0.3, box.y + box.height * 0.4);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.45, box.y + box.height * 0.4, { steps: 4 });
  await page.mouse.up();
  const moved = await page.locator("#chart-readout").textContent();
  assert.notEqual(moved, readout, "dragging the cursor did not change the read-out");
  assert.doesNotMatch(moved, /f = 5\.997 Hz/);
});

test("the model downloads as JSON that the CLI reads; the keyboard moves the cursor", async () => {
  const { page } = await open(context, server.url);
  await page.click("#part-body1");
  const mass = page.locator("#field-body1-mass");
  await mass.fill("0,6");
  await mass.press("Enter");
  await page.waitForFunction(() => document.querySelector("#field-body1-mass").value === "0.6");
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("text=Download JSON")]);
  assert.equal(download.suggestedFilename(), "vibration-block-with-dynamic-damper.json");
  const text = readFileSync(await download.path(), "utf8");
  assert.equal(JSON.parse(text).bodies[1].mass, 0.6);
  const saved = join(SHOTS, "downloaded-model.json");
  writeFileSync(saved, text);
  const modes = cli("modes", saved, "--json").modes.map((m) => sig4(m.frequency_hz));
  assert.deepEqual(await tableFrequencies(page), modes, "the page and the CLI disagree on the downloaded model");
  await page.focus("#chart-canvas");
  await page.keyboard.press("ArrowRight");
  await page.keyboard.press("ArrowRight");
  assert.match(await page.locator("#chart-readout").textContent(), /f = 6\.096 Hz/);
  await page.keyboard.press("Home");
  assert.match(await page.locator("#chart-readout").textContent(), /f = 0\.1 Hz/);
});

test("with dashpots the damping ratios come from the state-space eigenvalues", async () => {
  const { page, errors } = await open(context, server.url);
  await page.selectOption("#model-select", "den-hartog-absorber");
  await page.waitForFunction(() => {
    const rows = document.querySelectorAll("#modes-table tbody tr");
    return rows.length === 2 && ![...rows].some((r) => r.cells[2].textContent.includes("…"));
  });
  const shown = await page.$$eval("#modes-table tbody tr", (rows) => rows.map((r) => r.cells[2].textContent.trim()));
  const expected = cli("modes", "models/den-hartog-absorber.json", "--json").modes.map((m) => `${Number((100 * m.damping_ratio).toPrecision(3))} %`);
  assert.deepEqual(shown, expected);
  assert.deepEqual(errors, []);
});

test("undamped resonance: the chart clips and nothing is blank or NaN", async () => {
  const { page, errors } = await open(context, server.url);
  await page.selectOption("#model-select", "two-dof-absorber");
  await page.waitForFunction(() => document.querySelectorAll("#modes-table tbody tr").length === 2);
  await page.waitForTimeout(200);
  const chart = await ink(page, "#chart-canvas");
  assert.ok(chart > 5000, "the chart of an undamped model is blank");
  const text = await page.locator(".panel-chart").textContent();
  assert.doesNotMatch(text, /NaN|Infinity/);
  await page.locator(".panel-chart").screenshot({ path: join(SHOTS, "07-undamped-clipped.png") });
  assert.deepEqual(errors, []);
});

test("opening a bad file keeps the model and says what is wrong", async () => {
  const { page } = await open(context, server.url);
  const before = await tableFrequencies(page);
  await page.setInputFiles("#open-file", { name: "broken.json", mimeType: "application/json", buffer: Buffer.from('{"format": "damperlab-model", "version": 1, "bodies": [{"id": "b", "mass": -1, "inertia": 1, "position": [0, 0]}]}') });
  const notice = page.locator(".notice");
  await notice.waitFor();
  assert.match(await notice.textContent(), /broken\.json.*not opened.*bodies\[0\] \("b"\): mass must be > 0, got -1/);
  assert.deepEqual(await tableFrequencies(page), before);
  // A good file opens.
  const text = (await import("node:fs")).readFileSync(join(ROOT, "models", "car-bounce-pitch.json"));
  await page.setInputFiles("#open-file", { name: "car.json", mimeType: "application/json", buffer: text });
  await page.waitForFunction(() => document.querySelectorAll("#modes-table tbody tr").length === 2);
  assert.deepEqual(await tableFrequencies(page), ["0.9325", "1.501"]);
  // A file whose own excitation frequency lies outside its range opens at the range's end,
  // and says so beside the cursor.
  const car = JSON.parse(text);
  car.analysis = { ...car.analysis, excitation_hz: 250 };
  await page.setInputFiles("#open-file", { name: "car-250.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(car)) });
  const fMax = car.analysis.f_max_hz;
  await page.waitForFunction((f) => Math.abs(Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) - f) < 1e-9, fMax);
  assert.match(await page.locator("#cursor-hz-error").textContent(), /^The model's excitation frequency: 250 Hz is outside the chart's range, .*–.* Hz: the cursor is at its end\.$/);
  assert.equal(await page.getAttribute("#cursor-hz", "aria-invalid"), "false");
  // Moved elsewhere, the cursor has nothing to explain.
  await page.fill("#cursor-hz", String(fMax / 2));
  await page.press("#cursor-hz", "Enter");
  await page.waitForFunction(() => document.querySelector("#cursor-hz-error").textContent === "");
});

test("the layout reflows: projector, laptop and portrait tablet", async () => {
  for (const [name, width, height] of [["projector", 1920, 1080], ["laptop", 1280, 800], ["tablet-portrait", 768, 1024]]) {
    const ctx = await browser({ width, height });
    try {
      const { page, errors } = await open(ctx, server.url);
      const model = await page.locator(".panel-model").boundingBox();
      const modes = await page.locator(".panel-modes").boundingBox();
      if (width >= 1200) {
        assert.ok(modes.x > model.x + model.width - 1, `${name}: panels should sit side by side`);
      } else {
        assert.ok(modes.y >= model.y + model.height - 1, `${name}: panels should stack`);
      }
      const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
      assert.ok(overflow <= 0, `${name}: the page scrolls sideways by ${overflow}px`);
      await page.screenshot({ path: join(SHOTS, `08-${name}.png`), fullPage: true });
      assert.deepEqual(errors, []);
    } finally {
      await ctx.close();
    }
  }
});

test("works offline after the first visit, and offers a new release", async () => {
  const ctx = await browser();
  try {
    const { page } = await open(ctx, server.url);
    await page.evaluate(async () => { await navigator.serviceWorker.ready; });
    // The first visit is not controlled yet; after a reload the worker serves the page.
    await page.reload();
    await page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 10000 });
    await page.waitForSelector("#modes-table tbody tr");
    await page.evaluate(async () => { await navigator.serviceWorker.ready; });
    await ctx.setOffline(true);
    await page.reload();
    await page.waitForSelector("#modes-table tbody tr", { timeout: 10000 });
    assert.ok((await tableFrequencies(page)).length === 4, "offline reload did not show the model");
    await ctx.setOffline(false);
    // A new release: the same files, another version. The page offers to reload.
    server.overrides["sw.js"] = (text) => text.replace(/const VERSION = "[^"]+"/, 'const VERSION = "next-release"');
    await page.evaluate(async () => { const r = await navigator.serviceWorker.getRegistration(); await r.update(); });
    await page.locator("#update-banner").waitFor({ state: "visible", timeout: 10000 });
    assert.match(await page.locator("#update-banner").textContent(), /new version .* available/);
    await page.screenshot({ path: join(SHOTS, "09-new-version.png") });
    await Promise.all([page.waitForEvent("load"), page.click("#update-reload")]);
    await page.waitForSelector("#modes-table tbody tr");
  } finally {
    delete server.overrides["sw.js"];
    await ctx.close();
  }
});
