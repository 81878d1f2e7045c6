// Browser tests of the glass-box views ("Inside the analysis"): the page's numbers against the
// command line's (`matrices`, `energy`, `periodic`), a chosen spring's highlights, the periodic
// load's harmonics on the chart, a 90-DOF model's tables, and screenshots of each view.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdirSync } from "node:fs";
import { join } from "node:path";
import { ROOT, serve, browser, open, cli, clickAt, sig4, tableFrequencies } from "./harness.mjs";

const SHOTS = process.env.SHOTS || join(ROOT, "e2e", "screenshots");
mkdirSync(SHOTS, { recursive: true });

let server;
let context;
before(async () => {
  server = await serve();
  context = await browser({ width: 1280, height: 720 });
});
after(async () => {
  await context?.close();
  await server?.close();
});

/// Opens a built-in model and waits until its modes are the command line's.
async function openModel(page, slug) {
  const expected = cli("modes", `models/${slug}.json`, "--json").modes.map((m) => sig4(m.frequency_hz));
  if ((await page.$eval("#model-select", (s) => s.value)) !== slug) await page.selectOption("#model-select", slug);
  await page.waitForFunction((e) => {
    const now = [...document.querySelectorAll("#modes-table tbody td.frequency")].map((c) => c.textContent.trim());
    return JSON.stringify(now) === JSON.stringify(e);
  }, expected);
  assert.deepEqual(await tableFrequencies(page), expected);
}

/// Opens a view of the glass-box panel (if it is not open already).
async function openView(page, name) {
  const tab = page.locator(`#glass-${name}`);
  if ((await tab.getAttribute("aria-selected")) !== "true") await tab.click();
}

/// A table's cells as numbers: `{rows, cols, cells: Map("i,j" -> value), names}`.
async function readTable(page, id) {
  return page.$eval(`#${id}`, (t) => ({
    rows: Number(t.dataset.rows),
    cols: Number(t.dataset.cols),
    columns: [...t.querySelectorAll("thead th")].slice(1).map((h) => h.textContent),
    rowNames: [...t.querySelectorAll("tbody th")].map((h) => h.textContent),
    cells: [...t.querySelectorAll("td")].map((c) => [Number(c.dataset.i), Number(c.dataset.j), Number(c.dataset.value), c.className.split(" ")]),
  }));
}

function assertClose(actual, expected, tolerance, what) {
  assert.ok(Math.abs(actual - expected) <= tolerance, `${what}: ${actual} vs ${expected} (tolerance ${tolerance})`);
}

for (const slug of ["two-dof-absorber", "paper-block-damper"]) {
  test(`the Method view's K is damperlab matrices' on ${slug}`, async () => {
    const { page, errors } = await open(context, server.url);
    await openModel(page, slug);
    await openView(page, "method");
    const expected = cli("matrices", `models/${slug}.json`, "--json");
    const k = await readTable(page, "method-K");
    const n = expected.dofs.length;
    assert.equal(k.rows, n);
    assert.deepEqual(k.columns, expected.dofs);
    assert.deepEqual(k.rowNames, expected.dofs);
    assert.equal(k.cells.length, n * n);
    // The same assembly in wasm and natively: equal to rounding of the sines of the angles.
    const scale = Math.max(...expected.K.flat().map(Math.abs));
    for (const [i, j, v] of k.cells) assertClose(v, expected.K[i][j], 1e-13 * scale, `K[${i}][${j}]`);
    // M too, and the rows of A.
    const m = await readTable(page, "method-M");
    for (const [i, j, v] of m.cells) assert.equal(v, expected.M[i][j], `M[${i}][${j}]`);
    const a = await readTable(page, "method-A");
    assert.deepEqual(a.rowNames, expected.A.rows);
    for (const [i, j, v] of a.cells) assertClose(v, expected.A.matrix[i][j], 1e-15, `A[${i}][${j}]`);
    if (slug === "paper-block-damper") await page.locator(".panel-glass").screenshot({ path: join(SHOTS, "20-method-view.png") });
    assert.deepEqual(errors, []);
  });
}

test("choosing a spring highlights its rows of A and G and its entries of K; an entry names its springs", async () => {
  const { page, errors } = await open(context, server.url);
  await openModel(page, "paper-block-damper");
  await openView(page, "method");
  const expected = cli("matrices", "models/paper-block-damper.json", "--json");
  const ids = cli("energy", "models/paper-block-damper.json", "--json").modes[0].springs;
  const springIds = Object.keys(ids);
  const n = expected.dofs.length;
  // The entries spring s makes up: Σ_r A[3s+r][i] G[3s+r] A[3s+r][j], beyond rounding beside
  // √(K_ii K_jj) (the page's rule for what a spring makes up).
  const entries = (s) => {
    const out = [];
    for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) {
      let v = 0;
      for (let r = 3 * s; r < 3 * s + 3; r++) v += expected.A.matrix[r][i] * expected.G[r] * expected.A.matrix[r][j];
      const ref = Math.sqrt(Math.abs(expected.K[i][i] * expected.K[j][j]));
      if (v !== 0 && Math.abs(v) >= 1e-4 * ref) out.push(`${i},${j}`);
    }
    return out.sort();
  };
  const marked = async () => (await readTable(page, "method-K")).cells.filter((c) => c[3].includes("hl")).map((c) => `${c[0]},${c[1]}`).sort();
  assert.deepEqual(await marked(), [], "nothing is marked before a spring is chosen");
  for (let s = 0; s < expected.A.rows.length / 3; s++) {
    await page.click(`#method-springs [data-spring="${s}"]`);
    await page.waitForSelector(`#method-springs [data-spring="${s}"][aria-pressed="true"]`);
    assert.deepEqual(await marked(), entries(s), `spring ${s}`);
    const rows = await page.$$eval("#method-A tbody tr.hl th", (h) => h.map((x) => x.textContent));
    assert.deepEqual(rows, expected.A.rows.slice(3 * s, 3 * s + 3));
    const g = await page.$$eval("#method-G tbody tr.hl td", (c) => c.map((x) => Number(x.dataset.value)));
    assert.deepEqual(g, expected.G.slice(3 * s, 3 * s + 3));
    // The keyboard stays on the button that was pressed.
    // (The focus is put back once the new text is in: wait for it, do not race it.)
    await page.waitForFunction((s) => document.activeElement?.dataset.spring === s, String(s), { timeout: 5000 });
  }
  // The damper's coil, clicked in the model view, is chosen here too.
  await page.locator("#model-canvas").scrollIntoViewIfNeeded();
  await clickAt(page, 0.0, 0.118);
  await page.waitForSelector(`#method-springs [data-spring="2"][aria-pressed="true"]`);
  assert.deepEqual(await marked(), entries(2));
  // Pointing at the block's vertical stiffness: the two bushings, shares summing to 100 %.
  const y = expected.dofs.indexOf("block.y");
  await page.hover(`#method-K td[data-i="${y}"][data-j="${y}"]`);
  await page.waitForFunction(() => document.querySelector("#method-sources").textContent.startsWith("K(block.y, block.y)"));
  const text = await page.textContent("#method-sources");
  for (const id of springIds) assert.ok(text.includes(`“${id}”`), text);
  const shares = [...text.matchAll(/\(([\d.]+) %\)/g)].map((m) => Number(m[1]));
  assert.equal(shares.length, 3, text);
  assertClose(shares.reduce((a, b) => a + b, 0), 100, 0.2, "shares");
  assert.equal(await page.$eval(`#method-K td[data-i="${y}"][data-j="${y}"]`, (c) => c.classList.contains("active")), true);
  // Tabbing to an entry does the same.
  await page.focus(`#method-K td[data-i="0"][data-j="0"]`);
  await page.waitForFunction(() => document.querySelector("#method-sources").textContent.startsWith("K(block.x, block.x)"));
  await page.locator("#method-springs").scrollIntoViewIfNeeded();
  await page.locator(".panel-glass").screenshot({ path: join(SHOTS, "21-method-spring.png") });
  assert.deepEqual(errors, []);
});

test("the Energy view's shares are damperlab energy's, and the frequency table names the dominant spring", async () => {
  const { page, errors } = await open(context, server.url);
  for (const slug of ["paper-block-damper", "car-bounce-pitch"]) {
    await openModel(page, slug);
    await openView(page, "energy");
    const expected = cli("energy", `models/${slug}.json`, "--json").modes;
    for (const mode of expected) {
      await page.click(`#modes-table tr[data-mode="${mode.index}"] button`);
      await page.waitForFunction((m) => document.querySelector("#energy-view h3")?.textContent.startsWith(`Mode ${m} `), mode.index);
      const springs = await readTable(page, "energy-springs");
      assert.deepEqual(springs.rowNames, Object.keys(mode.springs));
      for (const [i, j, v] of springs.cells) {
        const share = mode.springs[springs.rowNames[i]];
        assertClose(v, j === 0 ? 100 * share : 5 * share, 1e-9, `${slug} mode ${mode.index} ${springs.rowNames[i]}`);
      }
      const bodies = await readTable(page, "energy-bodies");
      const axes = ["x", "y", "rz"];
      for (const [i, j, v] of bodies.cells) assertClose(v, 100 * mode.bodies[`${bodies.rowNames[i]}.${axes[j]}`], 1e-9, `${slug} mode ${mode.index} kinetic`);
      // The frequency table's column names the spring with the largest share.
      const top = Math.max(...Object.values(mode.springs));
      const named = await page.textContent(`#modes-table tr[data-mode="${mode.index}"] td.dominant`);
      const dominant = Object.keys(mode.springs).filter((id) => top - mode.springs[id] <= 1e-9 * top);
      assert.ok(named.startsWith(dominant.join(", ") + " "), `${named} vs ${dominant}`);
      assert.match(await page.textContent("#raise-mode"), new RegExp(`^To raise mode ${mode.index} `));
    }
    // The sizing estimate beside the natural frequencies, one row per DOF.
    const sizing = await readTable(page, "energy-uncoupled");
    assert.equal(sizing.rows, expected.length);
    if (slug === "paper-block-damper") {
      await page.click(`#modes-table tr[data-mode="2"] button`);
      await page.waitForFunction(() => document.querySelector("#energy-view h3")?.textContent.startsWith("Mode 2 "));
      await page.locator(".panel-glass").screenshot({ path: join(SHOTS, "22-energy-view.png") });
      await page.locator(".panel-modes").screenshot({ path: join(SHOTS, "23-frequency-table.png") });
      await page.locator(".panel-model").screenshot({ path: join(SHOTS, "24-model-strain-energy.png") });
    }
  }
  assert.deepEqual(errors, []);
});

test("the Periodic view's x(t) is damperlab periodic's, with the near-resonance warning; the chart marks the harmonics", async () => {
  const { page, errors } = await open(context, server.url);
  await openModel(page, "paper-block-damper");
  assert.equal(await page.locator("#glass-periodic").count(), 0, "no periodic view without a periodic load");
  const purple = async () => page.$eval("#chart-canvas", (c) => {
    // The harmonic markers are drawn in the loads' purple (142, 42, 107), nothing else is.
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 142) < 30 && d[i + 1] < 90 && Math.abs(d[i + 2] - 107) < 40) n++;
    return n;
  });
  assert.equal(await purple(), 0);
  await openModel(page, "engine-mount");
  await page.waitForFunction(() => window.__damperlab.charts > 1);
  await page.waitForTimeout(100);
  assert.ok((await purple()) > 50, "the chart marks the periodic load's harmonics");
  await openView(page, "periodic");
  const expected = cli("periodic", "models/engine-mount.json", "--json", "--samples", "128");
  for (const [label, dof] of [["engine bounce", "engine.y"], ["engine roll", "engine.rz"]]) {
    await page.selectOption("#periodic-output", { label });
    await page.waitForFunction((l) => document.querySelector("#periodic-period")?.getAttribute("aria-label").includes(l), label);
    const samples = (await page.getAttribute("#periodic-period", "data-samples")).split(",").map(Number);
    const want = expected.samples[dof];
    assert.equal(samples.length, want.length);
    const scale = Math.max(...want.map(Math.abs));
    samples.forEach((v, k) => assertClose(v, want[k], 1e-9 * scale, `${dof} sample ${k}`));
  }
  const warnings = await page.$$eval("#periodic-warnings li", (l) => l.map((x) => x.textContent));
  assert.equal(warnings.length, expected.near_resonance.length);
  expected.near_resonance.forEach((n, k) => assert.ok(warnings[k].startsWith(`Order ${n.order} (`) && warnings[k].includes(`mode ${n.mode}'s `), warnings[k]));
  assert.ok(warnings[0].includes("±5 %"));
  // Both charts are drawn.
  for (const id of ["periodic-harmonics", "periodic-period"]) {
    const inked = await page.$eval(`#${id}`, (c) => {
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] < 200) n++;
      return n;
    });
    assert.ok(inked > 2000, `${id}: ${inked} inked pixels`);
  }
  await page.selectOption("#periodic-output", { label: "engine bounce" });
  await page.waitForTimeout(100);
  await page.locator(".panel-glass").screenshot({ path: join(SHOTS, "25-periodic-view.png") });
  await page.locator(".panel-chart").screenshot({ path: join(SHOTS, "26-chart-harmonics.png") });
  // The tab list from the keyboard: an arrow key opens the view beside, Escape closes it.
  await page.focus("#glass-periodic");
  await page.keyboard.press("ArrowLeft");
  await page.waitForFunction(() => document.querySelector("#glass-energy").getAttribute("aria-selected") === "true");
  assert.equal(await page.evaluate(() => document.activeElement.id), "glass-energy");
  // From a tab beside the open one, the arrow opens the view it lands on (it does not shut it).
  await page.focus("#glass-method");
  await page.keyboard.press("ArrowRight");
  await page.waitForTimeout(150);
  assert.equal(await page.getAttribute("#glass-energy", "aria-selected"), "true");
  await page.keyboard.press("ArrowRight");
  await page.waitForFunction(() => document.querySelector("#glass-periodic").getAttribute("aria-selected") === "true");
  await page.keyboard.press("Escape");
  await page.waitForFunction(() => !document.querySelector('.panel-glass [role="tab"][aria-selected="true"]'));
  assert.deepEqual(errors, []);
});

test("a 90-DOF chain's tables show a window and say so, and the window moves", async () => {
  const { page, errors } = await open(context, server.url);
  const bin = process.env.DAMPERLAB_CLI;
  const text = bin ? execFileSync(bin, ["example-chain", "30"]) : execFileSync("cargo", ["run", "--quiet", "--bin", "damperlab", "--", "example-chain", "30"], { cwd: ROOT });
  await page.setInputFiles("#open-file", { name: "chain-30.json", mimeType: "application/json", buffer: text });
  await page.waitForFunction(() => document.querySelectorAll("#modes-table tbody tr").length === 90);
  // The energy view's lists are whole (they scroll), one row per DOF for the estimates.
  await openView(page, "energy");
  await page.waitForSelector("#energy-uncoupled");
  assert.equal((await readTable(page, "energy-uncoupled")).cells.length, 3 * 90);
  assert.equal(await page.locator(".matrix-window").count(), 0);
  await openView(page, "method");
  await page.waitForSelector("#method-modal");
  const note = await page.$$eval(".matrix-window", (p) => p.map((x) => x.textContent));
  assert.ok(note.length > 0 && note[0].startsWith("Too large to show whole"), JSON.stringify(note));
  const k = await readTable(page, "method-K");
  assert.equal(k.rows, 90);
  assert.equal(k.cells.length, 144);
  assert.equal(k.rowNames[0], k.columns[0]);
  await page.click('[data-move="method-K rows 1"]');
  await page.waitForFunction(() => document.querySelector("#method-K tbody td").dataset.i === "6");
  // The focus stays on the button, so a keyboard can page on.
  await page.keyboard.press("Enter");
  await page.waitForFunction(() => document.querySelector("#method-K tbody td").dataset.i === "12");
  // A spring at the far end brings its DOFs into K's window.
  const last = await page.$$eval("#method-springs [data-spring]", (b) => b.length - 1);
  await page.click(`#method-springs [data-spring="${last}"]`);
  await page.waitForFunction(() => document.querySelectorAll("#method-K td.hl").length > 0);
  await page.locator("#method-K").scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(SHOTS, "27-chain-method.png") });
  // The page still answers: the model view and the table are there and the chart redraws.
  const charts = await page.evaluate(() => window.__damperlab.charts);
  await page.click(`#modes-table tr[data-mode="3"] button`);
  await page.focus("#chart-canvas");
  await page.keyboard.press("ArrowRight");
  await page.waitForFunction((c) => window.__damperlab.charts > c, charts);
  await page.waitForFunction(() => document.querySelector("#method-modal caption") !== null);
  assert.deepEqual(errors, []);
});
