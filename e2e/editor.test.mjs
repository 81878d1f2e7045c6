// The planar editor in a real browser (Debian's Chromium via playwright-core): building a model
// with the pointer, dragging, undo, Escape, autosave, touch, present mode, deleting with
// dependents, and focus staying in a field. Screenshots go to e2e/screenshots/.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import {
  ROOT, serve, browser, open, tableFrequencies, cli, sig4, toClient, mouseDrag, clickAt, touchDrag, touchTap, tableChanged,
  drawBlockOnBushings,
} from "./harness.mjs";

const SHOTS = process.env.SHOTS || join(ROOT, "e2e", "screenshots");
mkdirSync(SHOTS, { recursive: true });

let server;
let context;
before(async () => {
  server = await serve();
  context = await browser({ width: 1280, height: 800 });
});
after(async () => {
  await context?.close();
  await server?.close();
});

/// The page's model, through the test contract.
async function model(page) {
  return JSON.parse(await page.evaluate(() => window.__damperlab.model()));
}

/// The natural frequencies `damperlab modes` gives for the page's current model.
async function cliFrequencies(page, name) {
  const path = join(SHOTS, name);
  writeFileSync(path, await page.evaluate(() => window.__damperlab.model()));
  return cli("modes", path, "--json").modes.map((m) => sig4(m.frequency_hz));
}

/// Types `text` into a field and commits it with Enter.
async function type(page, id, text) {
  const f = page.locator(`#${id}`);
  await f.fill(text);
  await f.press("Enter");
}

test("from a new model: draw a body, put bushings under it, type the numbers, and see the CLI's frequencies", async () => {
  const { page, errors } = await open(context, server.url);
  await page.click("#new-model");
  await page.waitForSelector("#model-advice");
  assert.match(await page.locator("#model-advice").textContent(), /The model is empty/);
  assert.equal((await model(page)).bodies.length, 0);
  // The body tool, a 0.4 × 0.2 m outline dragged out on the canvas.
  await page.click('[data-tool="body"]');
  assert.equal(await page.getAttribute('[data-tool="body"]', "aria-pressed"), "true");
  await mouseDrag(page, [-0.2, -0.1], [0.2, 0.1], { steps: 10 });
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies.length === 1);
  let m = await model(page);
  assert.deepEqual(m.bodies[0].shape, { rect: [0.4, 0.2] });
  assert.deepEqual(m.bodies[0].position, [0, 0]);
  // Nothing holds it yet: the page says what to add.
  await page.waitForFunction(() => /Nothing holds/.test(document.querySelector("#model-advice")?.textContent));
  assert.match(await page.locator("#model-advice").textContent(), /Nothing holds “body1”.*Add a spring to ground/);
  // Two bushings under its bottom corners, by clicking with the bushing tool.
  await page.click('[data-tool="bushing"]');
  await clickAt(page, -0.2, -0.1);
  await clickAt(page, 0.2, -0.1);
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).springs.length === 2);
  m = await model(page);
  assert.deepEqual(m.springs.map((s) => [s.from, s.to, s.at]), [["ground", "body1", [-0.2, -0.1]], ["ground", "body1", [0.2, -0.1]]]);
  await page.keyboard.press("Escape");
  // Type the mass and the stiffnesses in the inspector beside the part.
  await page.click("#part-body0");
  await type(page, "field-body0-mass", "10");
  for (const i of [0, 1]) {
    await page.click(`#part-spring${i}`);
    await type(page, `field-spring${i}-kx`, "2500");
    await type(page, `field-spring${i}-ky`, "7100");
  }
  await page.waitForFunction(() => !document.querySelector("#model-advice"));
  m = await model(page);
  assert.equal(m.bodies[0].mass, 10);
  assert.deepEqual(m.springs.map((s) => [s.kx, s.ky]), [[2500, 7100], [2500, 7100]]);
  const expected = await cliFrequencies(page, "editor-built-model.json");
  assert.equal(expected.length, 3);
  await page.waitForFunction((n) => document.querySelectorAll("#modes-table tbody tr").length === n, expected.length);
  assert.deepEqual(await tableFrequencies(page), expected);
  // Nothing drives it yet: the chart says so instead of drawing a response of zero.
  assert.match(await page.locator("#chart-no-load").textContent(), /Nothing drives this model.*Force \(F\)/);
  assert.ok(await page.isDisabled("#runup-run"), "no run-up without a load");
  assert.match(await page.locator("#sweep-undriven").textContent(), /needs a load/);
  await page.screenshot({ path: join(SHOTS, "10-editor-built-model.png") });
  // A force at the body's centre, with the force tool's key: the note goes, the read-out moves.
  await page.locator("#model-canvas").focus();
  await page.keyboard.press("f");
  assert.equal(await page.getAttribute('[data-tool="force"]', "aria-pressed"), "true");
  await clickAt(page, 0, 0);
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).loads.length === 1);
  await page.waitForSelector("#chart-no-load", { state: "detached" });
  assert.equal(await page.isDisabled("#runup-run"), false);
  // A force alone is swept in frequency; the device's motors run up in speed.
  assert.match(await page.locator("#sweep-heading").textContent(), /forcing frequency swept/);
  await page.waitForFunction(() =>
    [...document.querySelectorAll("#chart-readout .readout-value")].some((e) => !/^0 (m|rad)[:,]/.test(e.textContent)));
  // A centred vertical force: the sway and the rock are exactly zero, and say so (no phase).
  const readings = await page.$$eval("#chart-readout .readout-value", (es) => es.map((e) => e.textContent));
  assert.deepEqual(readings.map((t) => /^0 (m|rad): no harmonic load moves it$/.test(t)), [true, false, true], readings.join(" | "));
  await page.keyboard.press("Escape");
  await page.screenshot({ path: join(SHOTS, "10b-editor-force-added.png") });
  assert.deepEqual(errors, []);
});

test("every tool with the pointer: a second body, a coil spring, a dashpot, the motors, an output, a guide, delete", async () => {
  const { page, errors } = await open(context, server.url);
  await drawBlockOnBushings(page);
  await page.click('[data-tool="body"]');
  await mouseDrag(page, [-0.05, 0.2], [0.05, 0.25], { steps: 10 });
  // Press on one point, release on another: from the big body's top to the small one's foot.
  await page.click('[data-tool="coil"]');
  await mouseDrag(page, [0, 0.1], [0, 0.2], { steps: 6 });
  await page.click('[data-tool="dashpot"]');
  await mouseDrag(page, [0.05, 0.1], [0.05, 0.2], { steps: 6 });
  await page.click('[data-tool="unbalance"]');
  await clickAt(page, 0.1, 0);
  await page.click('[data-tool="output"]');
  await clickAt(page, 0, 0.225);
  // The guide tool's default: vertical motion only.
  await page.click('[data-tool="guide"]');
  await clickAt(page, 0, 0.225);
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[1]?.guide);
  const m = await model(page);
  assert.deepEqual(m.bodies.map((b) => [b.id, b.position, b.shape]), [
    ["body1", [0, 0], { rect: [0.4, 0.2] }],
    ["body2", [0, 0.225], { rect: [0.1, 0.05] }],
  ]);
  assert.deepEqual(m.bodies[1].guide, ["y"]);
  const coil = m.springs.find((s) => s.kind === "coil");
  assert.deepEqual([coil.from, coil.to, coil.from_at, coil.to_at], ["body1", "body2", [0, 0.1], [0, 0.2]]);
  assert.equal(m.dampers.length, 1);
  assert.deepEqual([m.dampers[0].from, m.dampers[0].to], ["body1", "body2"]);
  assert.deepEqual(m.loads.map((l) => [l.kind, l.body, l.at]), [["unbalance_pair", "body1", [0.1, 0]]]);
  assert.match(await page.locator("#sweep-heading").textContent(), /motors' speed swept/);
  assert.deepEqual(m.analysis.outputs, [{ body: "body2", at: [0, 0.225], axis: "y" }]);
  // The page's frequencies are the command line's for the same model.
  const expected = await cliFrequencies(page, "editor-every-tool.json");
  await page.waitForFunction((n) => document.querySelectorAll("#modes-table tbody tr").length === n, expected.length);
  assert.deepEqual(await tableFrequencies(page), expected);
  // With a dashpot the damping ratios come from the state-space poles; each fits its column.
  await page.waitForSelector('#modes-table[aria-busy="false"]');
  // (A right-aligned cell overflows to the left, into the frequency, which scrollWidth misses.)
  const overflowing = await page.$$eval("#modes-table td.num", (cells) =>
    cells
      .filter((c) => {
        const range = document.createRange();
        range.selectNodeContents(c);
        const text = range.getBoundingClientRect();
        const cell = c.getBoundingClientRect();
        return text.left < cell.left - 0.5 || text.right > cell.right + 0.5;
      })
      .map((c) => c.textContent));
  assert.deepEqual(overflowing, []);
  await page.keyboard.press("Escape");
  await page.screenshot({ path: join(SHOTS, "17-every-tool.png") });
  // The delete tool takes the dashpot; undo brings it back.
  await page.click('[data-tool="delete"]');
  await clickAt(page, 0.05, 0.15);
  await page.waitForFunction(() => (JSON.parse(window.__damperlab.model()).dampers || []).length === 0);
  await page.click("#undo");
  await page.waitForFunction(() => (JSON.parse(window.__damperlab.model()).dampers || []).length === 1);
  assert.deepEqual(errors, []);
});

test("a model whose loads are all periodic: the chart and the run-up say where their response is", async () => {
  const { page, errors } = await open(context, server.url);
  await page.selectOption("#model-select", "engine-mount");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).loads?.length === 2);
  assert.equal(await page.locator("#chart-no-load").count(), 0, "its unbalance drives the chart");
  // Delete the unbalance: the periodic mass forces remain, which the chart does not apply.
  await page.click("#part-load1");
  await page.click('.inspector button:has-text("Delete")');
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).loads.length === 1);
  assert.match(await page.locator("#chart-no-load").textContent(), /loads are periodic.*Periodic load/);
  assert.match(await page.locator("#sweep-undriven").textContent(), /loads are periodic/);
  assert.ok(await page.isDisabled("#runup-run"));
  assert.deepEqual(errors, []);
});

test("dragging a body changes the table; undo twice brings back the earlier values", async () => {
  const { page, errors } = await open(context, server.url);
  const original = await tableFrequencies(page);
  // Drag the damper mass sideways: its coil spring leans over, and the frequencies follow.
  // (Straight up would only lengthen the coil, which changes nothing in linear theory.)
  await mouseDrag(page, [0.0, 0.16], [0.06, 0.16]);
  await tableChanged(page, original);
  const once = await tableFrequencies(page);
  const m1 = await model(page);
  assert.ok(Math.abs(m1.bodies[1].position[0] - 0.06) < 1e-9, `moved to ${m1.bodies[1].position}`);
  assert.deepEqual(m1.springs[2].to_at, [0.06, 0.135], "the coil's end moved with the damper");
  // Drag a bushing under the block to the middle of its bottom edge (a handle of the selected
  // part; it snaps onto the edge's midpoint).
  await page.click("#part-spring0");
  await mouseDrag(page, [-0.15, -0.1], [0.003, -0.1]);
  await tableChanged(page, once);
  const twice = await tableFrequencies(page);
  assert.deepEqual((await model(page)).springs[0].at, [0, -0.1]);
  await page.screenshot({ path: join(SHOTS, "11-after-two-drags.png") });
  await page.click("#undo");
  await tableChanged(page, twice);
  assert.deepEqual(await tableFrequencies(page), once);
  await page.keyboard.press("Control+z");
  await tableChanged(page, once);
  assert.deepEqual(await tableFrequencies(page), original);
  assert.equal(await page.isDisabled("#redo"), false);
  await page.keyboard.press("Control+Shift+Z");
  await tableChanged(page, original);
  assert.deepEqual(await tableFrequencies(page), once);
  assert.deepEqual(errors, []);
});

test("Escape in the middle of a drag puts the part back", async () => {
  const { page } = await open(context, server.url);
  const before = await model(page);
  const frequencies = await tableFrequencies(page);
  await mouseDrag(page, [-0.08, -0.05], [0.3, 0.2], { up: false });
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].position[0] > 0.2);
  // The read-out beside the pointer and the hint line say what the drag does.
  await page.screenshot({ path: join(SHOTS, "12-mid-drag.png") });
  await page.keyboard.press("Escape");
  await page.mouse.up();
  await page.waitForFunction((x) => JSON.parse(window.__damperlab.model()).bodies[0].position[0] === x, before.bodies[0].position[0]);
  assert.deepEqual(await model(page), before);
  await page.waitForTimeout(100);
  assert.deepEqual(await tableFrequencies(page), frequencies);
  assert.equal(await page.isDisabled("#undo"), true, "a cancelled drag leaves no undo step");
});

test("an edit is autosaved and comes back after a reload, with a line saying so", async () => {
  const { page } = await open(context, server.url);
  const original = await tableFrequencies(page);
  await page.click("#part-body0");
  await type(page, "field-body0-mass", "12.5");
  await tableChanged(page, original);
  const edited = await tableFrequencies(page);
  await page.waitForFunction(() => (localStorage.getItem("damperlab.autosave") || "").includes('"mass":12.5'));
  await page.reload();
  await page.waitForSelector("#modes-table tbody tr");
  assert.equal((await model(page)).bodies[0].mass, 12.5);
  assert.deepEqual(await tableFrequencies(page), edited);
  assert.match(await page.locator("#notice").textContent(), /Restored “Vibration block with dynamic damper” as you left it/);
  await page.screenshot({ path: join(SHOTS, "13-restored.png") });
  // The way back to the built-in model, offered with the notice, is undoable.
  await page.click("#notice-open-builtin");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 10);
  await page.click("#undo");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 12.5);
});

test("a stored model that cannot be read is kept aside and reported", async () => {
  const { page } = await open(context, server.url);
  // Written from a page of the same origin that is not the app, so that no autosave of the
  // running app can overwrite it before the app starts again.
  await page.goto(new URL("__blank.html", server.url).href);
  await page.evaluate(() => localStorage.setItem("damperlab.autosave", '{"format": "damperlab-autosave", "version": 7, "model": {}}'));
  await page.goto(server.url);
  await page.waitForSelector("#notice");
  assert.match(await page.locator("#notice").textContent(), /could not be opened: it was saved by a newer DamperLab.*kept aside/);
  const kept = await page.evaluate(() => localStorage.getItem("damperlab.autosave.kept"));
  assert.match(kept, /"version": 7/);
  assert.equal((await model(page)).name, "Vibration block with dynamic damper", "the built-in model opens instead");
});

test("without storage (a sandboxed page) the editor works and says autosave is off", async () => {
  const ctx = await browser({ width: 1280, height: 800 });
  try {
    const page = await ctx.newPage();
    await page.addInitScript(() => {
      Object.defineProperty(window, "localStorage", { get() { throw new DOMException("denied", "SecurityError"); } });
    });
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto(server.url);
    await page.waitForSelector("#modes-table tbody tr");
    assert.match(await page.locator("#notice").textContent(), /Autosave is off/);
    await page.click("#part-body0");
    await type(page, "field-body0-mass", "11");
    await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 11);
    assert.deepEqual(errors, []);
  } finally {
    await ctx.close();
  }
});

test("the same drag by touch on a portrait tablet", async () => {
  const ctx = await browser({ width: 768, height: 1024, touch: true });
  try {
    const { page, errors } = await open(ctx, server.url);
    const original = await tableFrequencies(page);
    await page.locator("#model-canvas").scrollIntoViewIfNeeded();
    // A finger drags the part it has tapped.
    await touchTap(page, [0.0, 0.16]);
    await page.waitForSelector("#field-body1-mass");
    await page.locator("#model-canvas").scrollIntoViewIfNeeded();
    await touchDrag(page, [0.0, 0.16], [0.06, 0.16]);
    await tableChanged(page, original);
    const m = await model(page);
    assert.ok(Math.abs(m.bodies[1].position[0] - 0.06) < 1e-9, `moved to ${m.bodies[1].position}`);
    // Touch targets: the tools are at least 44 CSS px.
    const box = await page.locator('[data-tool="body"]').boundingBox();
    assert.ok(box.width >= 44 && box.height >= 44, `tool button ${box.width}×${box.height}`);
    await page.screenshot({ path: join(SHOTS, "14-touch-portrait.png"), fullPage: true });
    assert.deepEqual(errors, []);
  } finally {
    await ctx.close();
  }
});

/// The view's scale (CSS px per m) and where model point `p` is on screen.
async function viewAt(page, p) {
  const a = await toClient(page, ...p);
  const b = await toClient(page, p[0] + 0.1, p[1]);
  return { at: a, scale: (b.x - a.x) / 0.1 };
}

/// The model point (m) at client pixel (x, y) of the model view (its map is a scale, a flip
/// of y and a shift).
async function toModel(page, x, y) {
  const o = await toClient(page, 0, 0);
  const { scale } = await viewAt(page, [0, 0]);
  return [(x - o.x) / scale, (o.y - y) / scale];
}

test("the wheel zooms about the pointer once the view has the focus, else scrolls the page", async () => {
  const { page, errors } = await open(context, server.url);
  const before = await model(page);
  // Empty space near the view's top left corner.
  const box = await page.locator("#model-canvas").boundingBox();
  const p = await toModel(page, box.x + 40, box.y + 40);
  const v0 = await viewAt(page, p);
  await page.mouse.move(v0.at.x, v0.at.y);
  await page.mouse.wheel(0, 200);
  // Not focused: the page scrolls as everywhere else, and the hint says how to zoom.
  await page.waitForFunction(() => /Click the view \(or hold Ctrl\) to zoom/.test(document.querySelector(".hint")?.textContent));
  assert.equal((await viewAt(page, p)).scale, v0.scale);
  await page.waitForFunction(() => window.scrollY > 0);
  await page.locator("#model-canvas").focus();
  const v1 = await viewAt(page, p);
  await page.mouse.move(v1.at.x, v1.at.y);
  await page.mouse.wheel(0, -300);
  await page.waitForFunction((s) => {
    const a = window.__damperlab.toClient(0, 0), b = window.__damperlab.toClient(0.1, 0);
    return (b.x - a.x) / 0.1 > 1.2 * s;
  }, v1.scale);
  const v2 = await viewAt(page, p);
  // exp(0.0015 · 300) per 300 px of wheel, about the point under the pointer.
  assert.ok(Math.abs(v2.scale / v1.scale - Math.exp(0.45)) < 0.01, `zoomed ×${v2.scale / v1.scale}`);
  assert.ok(Math.hypot(v2.at.x - v1.at.x, v2.at.y - v1.at.y) < 1.5, "the point under the pointer stays");
  assert.deepEqual(await model(page), before, "zooming changes no part");
  assert.deepEqual(errors, []);
});

test("two fingers pinch-zoom about their centre, and nothing moves", async () => {
  const ctx = await browser({ width: 768, height: 1024, touch: true });
  try {
    const { page, errors } = await open(ctx, server.url);
    await page.locator("#model-canvas").scrollIntoViewIfNeeded();
    const before = await model(page);
    // The first finger on the block, the second beside it: the press becomes a pinch.
    const c = [-0.05, 0.0];
    const v0 = await viewAt(page, c);
    const cdp = await page.context().newCDPSession(page);
    const fingers = (d) => [
      { x: v0.at.x - d, y: v0.at.y, id: 1 },
      { x: v0.at.x + d, y: v0.at.y, id: 2 },
    ];
    await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: fingers(40).slice(0, 1) });
    await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: fingers(40) });
    for (let k = 1; k <= 8; k++) {
      await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: fingers(40 + 5 * k) });
    }
    await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
    await cdp.detach();
    const v1 = await viewAt(page, c);
    // The fingers went from 80 to 160 px apart: twice the scale, about their centre.
    assert.ok(Math.abs(v1.scale / v0.scale - 2) < 0.02, `zoomed ×${v1.scale / v0.scale}`);
    assert.ok(Math.hypot(v1.at.x - v0.at.x, v1.at.y - v0.at.y) < 1.5, "the centre stays under the fingers");
    assert.deepEqual(await model(page), before, "a pinch moves no part");
    assert.deepEqual(errors, []);
  } finally {
    await ctx.close();
  }
});

test("present mode: the view pans and selects, nothing moves", async () => {
  const { page } = await open(context, server.url);
  const before = await model(page);
  await page.click("#present");
  assert.equal(await page.getAttribute("#present", "aria-pressed"), "true");
  assert.equal(await page.isDisabled('[data-tool="body"]'), true);
  const a = await toClient(page, 0, 0);
  await mouseDrag(page, [0.0, 0.16], [0.1, 0.3]);
  await clickAt(page, -0.08, -0.05);
  assert.deepEqual(await model(page), before, "a drag in present mode moved something");
  const b = await toClient(page, 0, 0);
  assert.ok(Math.abs(b.x - a.x) > 5, "the drag panned the view");
  assert.equal(await page.isDisabled("#field-body0-mass"), true, "fields are locked");
  await page.keyboard.press("Delete");
  assert.deepEqual(await model(page), before);
  // One click on "New model" must not empty the presented model.
  assert.equal(await page.isDisabled("#new-model"), true, "New model is locked too");
  await page.screenshot({ path: join(SHOTS, "15-present-mode.png") });
  await page.click("#present");
});

test("deleting a body says what goes with it; undo restores all of it", async () => {
  const { page } = await open(context, server.url);
  const before = await model(page);
  await page.click("#part-body0");
  await page.click("#delete-part");
  await page.waitForSelector("#confirm-delete");
  assert.match(await page.locator("#confirm-delete").textContent(), /Delete body “block” and the springs “left”, “right” and “damper-spring”, the load “motors” and the output “frame \(block top\)” attached to it\?/);
  await page.screenshot({ path: join(SHOTS, "16-confirm-delete.png") });
  // The question has the focus, on its safe answer.
  await page.waitForFunction(() => document.activeElement && document.activeElement.id === "confirm-delete-no");
  await page.click("#confirm-delete-yes");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies.length === 1);
  assert.equal((await model(page)).springs, undefined, "no spring is left dangling");
  await page.click("#undo");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies.length === 2);
  assert.deepEqual(await model(page), before);
});

test("focus stays in a field after Enter and Tab; relative values are accepted", async () => {
  const { page } = await open(context, server.url);
  await page.click("#part-spring0");
  const kx = page.locator("#field-spring0-kx");
  await kx.fill("×2");
  await kx.press("Enter");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).springs[0].kx === 5000);
  assert.equal(await page.evaluate(() => document.activeElement.id), "field-spring0-kx", "focus left the field after Enter");
  assert.equal(await kx.inputValue(), "5000");
  await page.keyboard.press("Tab");
  assert.equal(await page.evaluate(() => document.activeElement.id), "field-spring0-ky");
  await page.keyboard.type("+10 %");
  await page.keyboard.press("Tab");
  await page.waitForFunction(() => Math.abs(JSON.parse(window.__damperlab.model()).springs[0].ky - 7810) < 1e-9);
  assert.equal(await page.evaluate(() => document.activeElement.id), "field-spring0-kr");
  // Ctrl+Z in a field is the field's own; on the page it undoes the last edit.
  await page.locator("#model-canvas").focus();
  await page.keyboard.press("Control+z");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).springs[0].ky === 7100);
});

test("Escape in a field takes back what was typed; Ctrl+Z after Enter undoes the edit", async () => {
  const { page } = await open(context, server.url);
  const before = await model(page);
  await page.click("#part-body0");
  const mass = page.locator("#field-body0-mass");
  await mass.fill("99");
  await mass.press("Escape");
  assert.equal(await mass.inputValue(), "10", "the field shows the model's value again");
  assert.equal(await page.evaluate(() => document.activeElement.id), "field-body0-mass", "focus stays in the field");
  assert.equal(await page.isDisabled("#undo"), true, "no undo step");
  // A second Escape, with nothing typed, goes on to the page: the part closes, and nothing
  // typed before is saved as the field goes.
  await mass.press("Escape");
  await page.waitForFunction(() => !document.querySelector("#field-body0-mass"));
  assert.deepEqual(await model(page), before);
  // A refused value's text is taken back too, with its message.
  await page.click("#part-body0");
  await mass.fill("abc");
  await mass.press("Enter");
  await page.waitForSelector("#field-body0-mass-error");
  await mass.press("Escape");
  await page.waitForFunction(() => !document.querySelector("#field-body0-mass-error"));
  assert.equal(await mass.inputValue(), "10");
  // After Enter the value is the model's: Ctrl+Z in the field undoes it (not the field's text
  // alone, which left the table on the new value), and Ctrl+Shift+Z redoes it.
  await mass.fill("12");
  await mass.press("Enter");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 12);
  await mass.press("Control+z");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 10);
  assert.equal(await mass.inputValue(), "10");
  await mass.press("Control+Shift+z");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 12);
  // While a value is being typed, Ctrl+Z is the field's own.
  await mass.fill("13");
  await mass.press("Control+z");
  assert.equal((await model(page)).bodies[0].mass, 12);
});

test("keys: tools, nudging the selection, and modifiers left to the browser", async () => {
  const { page } = await open(context, server.url);
  await page.locator("#model-canvas").focus();
  await page.keyboard.press("b");
  assert.equal(await page.getAttribute('[data-tool="body"]', "aria-pressed"), "true");
  await page.keyboard.press("Escape");
  assert.equal(await page.getAttribute('[data-tool="select"]', "aria-pressed"), "true");
  // Ctrl+F and Ctrl+0 are the browser's: the view's keys ignore them.
  const zoomed = await page.evaluate(() => {
    const e = new KeyboardEvent("keydown", { key: "0", ctrlKey: true, bubbles: true, cancelable: true });
    document.querySelector("#model-canvas").dispatchEvent(e);
    return e.defaultPrevented;
  });
  assert.equal(zoomed, false);
  await page.click("#part-body1");
  await page.locator("#model-canvas").focus();
  const y = (await model(page)).bodies[1].position[1];
  await page.keyboard.press("ArrowUp");
  await page.waitForFunction((y) => JSON.parse(window.__damperlab.model()).bodies[1].position[1] > y, y);
  const moved = (await model(page)).bodies[1].position[1] - y;
  assert.ok(moved > 0 && moved < 0.1, `nudged by ${moved} m`);
  await page.keyboard.press("Shift+ArrowDown");
  await page.waitForFunction((y) => JSON.parse(window.__damperlab.model()).bodies[1].position[1] < y, y + moved);
  const tenth = y + moved - (await model(page)).bodies[1].position[1];
  assert.ok(Math.abs(tenth - moved / 10) < 1e-9, `Shift nudges a tenth: ${tenth} vs ${moved}`);
});

test("on a phone, dragging a part by touch moves it with the finger and the page stays put", async () => {
  const ctx = await browser({ width: 390, height: 844, touch: true });
  try {
    const { page, errors } = await open(ctx, server.url);
    const original = await tableFrequencies(page);
    await page.locator("#model-canvas").scrollIntoViewIfNeeded();
    // A swipe that starts on the block, which is not selected, scrolls the page and leaves
    // the block where it was (it covers much of a phone's model view).
    const start = await toClient(page, 0.0, 0.0);
    const top = await page.evaluate(() => window.scrollY);
    const cdp = await page.context().newCDPSession(page);
    await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: [{ x: start.x, y: start.y }] });
    for (let k = 1; k <= 12; k++) {
      await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: [{ x: start.x, y: start.y - 15 * k }] });
    }
    await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
    await cdp.detach();
    await page.waitForFunction((t) => window.scrollY > t + 50, top);
    assert.deepEqual((await model(page)).bodies[0].position, [0, 0], "the swipe moved the block");
    assert.equal(await page.isDisabled("#undo"), true, "the swipe made an undo step");
    // A tap chooses the block and leaves it where the finger is (its numbers are not
    // scrolled to: that took the block off the screen); then the finger drags it.
    await page.locator("#model-canvas").scrollIntoViewIfNeeded();
    const before = await page.evaluate(() => window.scrollY);
    await touchTap(page, [0.0, 0.0]);
    await page.waitForSelector("#field-body0-mass");
    await page.waitForTimeout(300);
    const scrolled = await page.evaluate(() => window.scrollY);
    assert.equal(scrolled, before, "the tap scrolled the page");
    await touchDrag(page, [0.0, 0.0], [0.05, 0.0]);
    await tableChanged(page, original);
    const m = await model(page);
    // Dragging the block does not scroll the page: a scroll under the finger moved it by the
    // scroll (0.9 m).
    assert.equal(await page.evaluate(() => window.scrollY), scrolled, "the page scrolled during the drag");
    // With the finger, to the grid (steps of 0.02 m at a phone's zoom): it ended at (0.06, −0.9).
    assert.ok(Math.abs(m.bodies[0].position[0] - 0.05) <= 0.011 && Math.abs(m.bodies[0].position[1]) < 1e-9,
      `moved to ${m.bodies[0].position}`);
    await page.screenshot({ path: join(SHOTS, "14-touch-phone.png") });
    // A body drawn with the Body tool stays in sight: its numbers are not scrolled to (the
    // student goes on building on the model).
    await page.click('[data-tool="body"]');
    await page.locator("#model-canvas").scrollIntoViewIfNeeded();
    const at = await page.evaluate(() => window.scrollY);
    await touchDrag(page, [-0.1, 0.25], [0.0, 0.3]);
    await page.waitForFunction((n) => JSON.parse(window.__damperlab.model()).bodies.length === n + 1, m.bodies.length);
    await page.waitForTimeout(200);
    assert.equal(await page.evaluate(() => window.scrollY), at, "adding a body scrolled the page");
    assert.deepEqual(errors, []);
  } finally {
    await ctx.close();
  }
});

test("an edit made just before a reload is not lost", async () => {
  const { page } = await open(context, server.url);
  await page.click("#part-body0");
  await type(page, "field-body0-mass", "21");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 21);
  // Well within autosave's wait after an edit: the page saves as it is left.
  await page.reload();
  await page.waitForSelector("#modes-table tbody tr");
  assert.equal((await model(page)).bodies[0].mass, 21);
  await page.click("#notice-open-builtin");
});

test("leaving one edited model for another and then a third keeps both, by name", async () => {
  const { page } = await open(context, server.url);
  const edit = async (mass) => {
    await page.click("#part-body0");
    await type(page, "field-body0-mass", String(mass));
    await page.waitForFunction((m) => JSON.parse(window.__damperlab.model()).bodies[0].mass === m, mass);
  };
  await page.selectOption("#model-select", "sdof");
  await edit(111);
  await page.selectOption("#model-select", "car-bounce-pitch");
  await edit(1234);
  await page.selectOption("#model-select", "five-body-chain");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies.length === 5);
  const kept = await page.$$eval("#model-select option", (o) =>
    o.filter((x) => x.value.startsWith(":kept:")).map((x) => [x.value, x.textContent]));
  assert.equal(kept.length, 2, JSON.stringify(kept));
  assert.equal(kept[0][1], "Your kept model: Car bounce and pitch (Rao)", JSON.stringify(kept));
  assert.equal(kept[1][1], "Your kept model: Single degree of freedom", JSON.stringify(kept));
  // Each opens the model it names, with its edit.
  await page.selectOption("#model-select", kept[1][0]);
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 111);
  await page.selectOption("#model-select", { label: "Your kept model: Car bounce and pitch (Rao)" });
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 1234);
});

test("a new model leaves nothing of the old one on the chart", async () => {
  const { page } = await open(context, server.url);
  await page.waitForFunction(() => window.__damperlab.charts > 0);
  const inked = () => page.evaluate(() => {
    const c = document.querySelector("#chart-canvas");
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let k = 3; k < d.length; k += 4) if (d[k] !== 0) n++;
    return n;
  });
  assert.ok((await inked()) > 1000, "the chart was drawn");
  await page.click("#new-model");
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies.length === 0);
  await page.waitForTimeout(300);
  assert.equal(await inked(), 0, "the old chart is still on the canvas");
  // Nor a run-up read-out or an output form for parts the model does not have yet.
  assert.match(await page.locator("#sweep-undriven").textContent(), /Nothing to run up yet: the model is empty/);
  assert.equal(await page.locator("form.add-output").count(), 0);
  await page.click("#undo");
});

test("the present lock is readable while the pointer is still on it", async () => {
  const { page } = await open(context, server.url);
  await page.click("#present");
  await page.hover("#present");
  const [bg, fg] = await page.$eval("#present", (b) => [getComputedStyle(b).backgroundColor, getComputedStyle(b).color]);
  const rgb = (s) => s.match(/\d+/g).slice(0, 3).map(Number);
  const lum = (c) => {
    const [r, g, b] = rgb(c).map((v) => { v /= 255; return v <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4; });
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
  };
  const [hi, lo] = [lum(bg), lum(fg)].sort((a, b) => b - a);
  const contrast = (hi + 0.05) / (lo + 0.05);
  assert.ok(contrast >= 4.5, `contrast ${contrast.toFixed(2)} (${fg} on ${bg})`);
  await page.click("#present");
});
