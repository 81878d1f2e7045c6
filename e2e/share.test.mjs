// Share links, QR codes, exports and the embed mode in a real browser (Debian's Chromium via
// playwright-core). Screenshots go to e2e/screenshots/.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { ROOT, serve, browser, open, npmText, tableFrequencies, tableChanged } from "./harness.mjs";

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

async function model(page) {
  return JSON.parse(await page.evaluate(() => window.__damperlab.model()));
}

test("a shared link opens the same page in a fresh browser, and the QR code reads back to it", async () => {
  const { page, errors } = await open(context, server.url);
  // An edited model (so the link carries it whole), mode 3 and a chosen cursor.
  await page.click("#part-spring0");
  const before = await tableFrequencies(page);
  await page.locator("#field-spring0-ky").fill("6000");
  await page.locator("#field-spring0-ky").press("Enter");
  await tableChanged(page, before);
  await page.click('#modes-table tr[data-mode="3"] .row-button');
  await page.locator("#chart-canvas").focus();
  await page.keyboard.press("ArrowRight");
  const readout = await page.locator("#chart-readout").textContent();
  const shown = await tableFrequencies(page);
  await page.click("#share");
  const link = await page.locator("#share-link").inputValue();
  assert.match(link, /#m1\.[A-Za-z0-9_-]+/);
  assert.match(await page.locator("#share-length").textContent(), new RegExp(`${link.length} characters`));
  // The link in text under the code, as well as in the field to copy.
  assert.equal(await page.locator("#share-link-text").textContent(), link);
  await page.locator("#share-panel").screenshot({ path: join(SHOTS, "20-share-panel.png") });
  // With its description the symbol is too dense for a lecture hall, and the panel says what
  // would help; without it, the link is shorter (jsQR reads symbols up to about version 20).
  assert.match(await page.locator("#share-qr-dense").textContent(), /too dense .* without the description/);
  await page.click("#share-without-description");
  await page.waitForFunction((l) => document.querySelector("#share-link").value.length < l, link.length);
  const shorter = await page.locator("#share-link").inputValue();
  assert.doesNotMatch(await page.locator("#share-panel").textContent(), /Try a link without the description/);
  // The QR code as drawn, read with an independent decoder.
  await page.addScriptTag({ content: npmText("jsqr/dist/jsQR.js") });
  const decoded = await page.evaluate(async () => {
    // An SVG without a size of its own is drawn at 300 × 150 (and squeezed): give it one.
    const svg = document.querySelector("#share-qr svg").cloneNode(true);
    svg.setAttribute("width", "800");
    svg.setAttribute("height", "800");
    const text = new XMLSerializer().serializeToString(svg);
    const img = new Image();
    img.src = "data:image/svg+xml;base64," + btoa(unescape(encodeURIComponent(text)));
    await img.decode();
    const c = document.createElement("canvas");
    c.width = 800; c.height = 800;
    const ctx = c.getContext("2d");
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, 800, 800);
    ctx.drawImage(img, 0, 0, 800, 800);
    const d = ctx.getImageData(0, 0, 800, 800);
    return window.jsQR(d.data, 800, 800)?.data ?? null;
  });
  assert.equal(decoded, shorter, "the QR code does not read back to the link");
  await page.click("#share-without-description");
  assert.deepEqual(errors, []);
  // A fresh browser profile opens the link: same model, same table, same mode, same cursor.
  const fresh = await browser({ width: 1280, height: 800 });
  try {
    const p2 = fresh.pages()[0] || (await fresh.newPage());
    const e2 = [];
    p2.on("pageerror", (e) => e2.push(String(e)));
    await p2.goto(link);
    await p2.waitForSelector("#modes-table tbody tr");
    await p2.waitForFunction(() => window.__damperlab && window.__damperlab.charts > 0);
    assert.deepEqual(await tableFrequencies(p2), shown);
    assert.equal(await p2.getAttribute('#modes-table tr[data-mode="3"] .row-button', "aria-pressed"), "true");
    assert.equal(await p2.locator("#chart-readout").textContent(), readout);
    assert.equal((await model(p2)).springs[0].ky, 6000);
    assert.match(await p2.locator("#notice").textContent(), /Opened a shared model/);
    assert.deepEqual(e2, []);
    await p2.screenshot({ path: join(SHOTS, "21-opened-link.png") });
  } finally {
    await fresh.close();
  }
});

test("an unchanged built-in model gets a short link", async () => {
  const { page } = await open(context, server.url);
  await page.click("#share");
  const link = await page.locator("#share-link").inputValue();
  assert.match(link, /#example=paper-block-damper(&|$)/);
  assert.ok(link.length < 120, link);
  // Without its description the link would carry the whole model: not offered.
  assert.equal(await page.locator("#share-without-description").count(), 0);
  // Where the page may not use the clipboard (plain http), Copy selects the link and says so.
  await page.evaluate(() => Object.defineProperty(Navigator.prototype, "clipboard", { get: () => undefined, configurable: true }));
  await page.click("#share-copy");
  await page.waitForSelector("#share-copy-note");
  assert.equal(await page.locator("#share-copy").textContent(), "Copy");
  assert.equal(await page.evaluate(() => {
    const f = document.querySelector("#share-link");
    return f.value.slice(f.selectionStart, f.selectionEnd);
  }), link);
});

test("a corrupted or too-new link says what is wrong, and the model the page had stays", async () => {
  const { page } = await open(context, server.url);
  // The student's own edited model, autosaved.
  await page.click("#part-body0");
  await page.locator("#field-body0-mass").fill("11");
  await page.locator("#field-body0-mass").press("Enter");
  await page.waitForFunction(() => (localStorage.getItem("damperlab.autosave") || "").includes('"mass":11'));
  await page.click("#share");
  const good = await page.locator("#share-link").inputValue();
  const fragment = good.split("#")[1];
  const data = fragment.split("&")[0];
  const cases = [
    [`m1.${data.slice(0, data.length - 9)}`, /damaged/],
    [`m1.${data.slice(0, 20)}X${data.slice(21)}`, /damaged/],
    [`m2.${data.slice(3)}`, /newer DamperLab/],
  ];
  for (const [bad, message] of cases) {
    await page.evaluate((h) => { location.hash = h; }, bad);
    await page.waitForSelector("#notice");
    assert.match(await page.locator("#notice").textContent(), message);
    assert.match(await page.locator("#notice").textContent(), /keeps the model it had/);
    assert.equal((await model(page)).bodies[0].mass, 11, "the model the page had is gone");
  }
  await page.screenshot({ path: join(SHOTS, "22-bad-link.png") });
  // Opening a good shared link keeps the student's own autosaved model, and offers it back.
  const other = await browser({ width: 1280, height: 800 });
  try {
    const p2 = other.pages()[0] || (await other.newPage());
    await p2.goto(new URL("__blank.html", server.url).href);
    await p2.goto(server.url);
    await p2.waitForSelector("#modes-table tbody tr");
    await p2.click("#part-body0");
    await p2.locator("#field-body0-mass").fill("13");
    await p2.locator("#field-body0-mass").press("Enter");
    await p2.waitForFunction(() => (localStorage.getItem("damperlab.autosave") || "").includes('"mass":13'));
    await p2.goto(good);
    await p2.waitForSelector("#notice-back-to-own");
    assert.match(await p2.locator("#notice").textContent(), /your own is kept/);
    assert.equal((await model(p2)).bodies[0].mass, 11);
    await p2.waitForTimeout(300);
    assert.equal(await p2.evaluate(() => location.hash), new URL(good).hash, "the address keeps the link it opened");
    // Editing the shared model does not overwrite the student's own.
    await p2.click("#part-body1");
    await p2.locator("#field-body1-mass").fill("0.7");
    await p2.locator("#field-body1-mass").press("Enter");
    await p2.waitForTimeout(700);
    assert.match(await p2.evaluate(() => localStorage.getItem("damperlab.autosave")), /"mass":13/);
    // A second link opened over the first keeps it too (it used to be taken for the student's
    // own and stored in its place), and so does a third, a full one, edited.
    await p2.evaluate(() => { location.hash = "example=two-dof-absorber"; });
    await p2.waitForFunction(() => JSON.parse(window.__damperlab.model()).name !== "Vibration block with dynamic damper");
    await p2.waitForSelector("#notice-back-to-own");
    await p2.evaluate((g) => { location.hash = new URL(g).hash; }, good);
    await p2.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 11);
    await p2.click("#part-body1");
    await p2.locator("#field-body1-mass").fill("0.8");
    await p2.locator("#field-body1-mass").press("Enter");
    await p2.waitForTimeout(700);
    assert.match(await p2.evaluate(() => localStorage.getItem("damperlab.autosave")), /"mass":13/);
    // The edited model is no longer the link's: the address carries the edited one (a shared
    // model over the student's own is not autosaved; a reload opens it as edited), and the
    // first link pasted again opens its model again (the address would not change, and
    // nothing did).
    const edited = await p2.evaluate(() => location.hash);
    assert.match(edited, /^#m1\./);
    assert.notEqual(edited, new URL(good).hash);
    await p2.reload();
    await p2.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[1].mass === 0.8);
    await p2.waitForSelector("#notice-back-to-own");
    assert.match(await p2.evaluate(() => localStorage.getItem("damperlab.autosave")), /"mass":13/);
    await p2.evaluate((g) => { location.hash = new URL(g).hash; }, good);
    await p2.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[1].mass !== 0.8);
    assert.equal((await model(p2)).bodies[0].mass, 11);
    await p2.click("#notice-back-to-own");
    await p2.waitForFunction(() => JSON.parse(window.__damperlab.model()).bodies[0].mass === 13);
  } finally {
    await other.close();
  }
});

test("exports: the chart as PNG, the response as CSV, the matrices for NumPy and MATLAB", async () => {
  const { page } = await open(context, server.url);
  const [png] = await Promise.all([page.waitForEvent("download"), page.click("#export-png")]);
  assert.equal(png.suggestedFilename(), "frequency-response.png");
  const bytes = readFileSync(await png.path());
  assert.deepEqual([...bytes.subarray(1, 4)].map((b) => String.fromCharCode(b)).join(""), "PNG");
  const width = bytes.readUInt32BE(16);
  const shown = await page.$eval("#chart-canvas", (c) => c.getBoundingClientRect().width);
  // Twice the chart's size on screen (the box it fills, a border's pixels either way).
  assert.ok(Math.abs(width - 2 * shown) <= 0.01 * 2 * shown, `PNG ${width} px for a chart ${shown} px wide`);
  const [csv] = await Promise.all([page.waitForEvent("download"), page.click("#export-csv")]);
  const text = readFileSync(await csv.path(), "utf8");
  assert.match(text.split("\n")[0], /^frequency \(Hz\),frame \(block top\) \|x\| \(m\),frame \(block top\) phase \(deg\),damper mass \|x\| \(m\)/);
  const [py] = await Promise.all([page.waitForEvent("download"), page.click("#export-numpy")]);
  assert.match(readFileSync(await py.path(), "utf8"), /import numpy as np/);
  const [m] = await Promise.all([page.waitForEvent("download"), page.click("#export-matlab")]);
  assert.match(readFileSync(await m.path(), "utf8"), /^%/m);
});

test("a model file dropped on the page opens", async () => {
  const { page } = await open(context, server.url);
  const text = readFileSync(join(ROOT, "models", "car-bounce-pitch.json"), "utf8");
  await page.evaluate((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], "car.json", { type: "application/json" }));
    document.querySelector(".app").dispatchEvent(new DragEvent("drop", { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, text);
  await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).name === "Car bounce and pitch (Rao)");
});

test("the embed mode in a sandboxed iframe shows the model view and the chart", async () => {
  const { page } = await open(context, server.url);
  await page.setContent(`<!DOCTYPE html><title>course</title><h1>Week 3: dynamic dampers</h1>
    <iframe id="f" sandbox="allow-scripts" width="900" height="420" src="${server.url}#example=paper-block-damper&embed"></iframe>`);
  const frame = page.frameLocator("#f");
  await frame.locator("#chart-canvas").waitFor();
  await frame.locator("#modes-table").waitFor({ state: "attached" });
  assert.equal(await frame.locator(".top").isVisible(), false, "the header shows in the embed mode");
  assert.equal(await frame.locator("#model-canvas").isVisible(), true);
  assert.equal(await frame.locator("#chart-canvas").isVisible(), true);
  await page.waitForTimeout(500);
  await page.screenshot({ path: join(SHOTS, "23-embed.png") });
  // The frame of 900 × 420 holds both panels whole, without the run-up, and does not scroll.
  const fit = await page.frames()[1].evaluate(() => ({
    readout: document.querySelector("#chart-readout").getBoundingClientRect().bottom,
    height: document.documentElement.scrollHeight,
    runup: document.querySelector(".sweep") && document.querySelector(".sweep").offsetParent !== null,
  }));
  assert.ok(fit.readout <= 420 && fit.height <= 421, `the embed fits its frame: ${JSON.stringify(fit)}`);
  assert.equal(fit.runup, false, "the run-up is the full page's");
  // It shows the model; it is not an editor (no undo button there): a drag moves nothing.
  const before = await page.frames()[1].evaluate(() => window.__damperlab.model());
  const box = await frame.locator("#model-canvas").boundingBox();
  const at = await page.frames()[1].evaluate(() => window.__damperlab.toClient(0, 0));
  const f = await page.locator("#f").boundingBox();
  await page.mouse.move(f.x + at.x, f.y + at.y);
  await page.mouse.down();
  await page.mouse.move(f.x + at.x + 40, f.y + at.y, { steps: 5 });
  await page.mouse.up();
  assert.ok(box.width > 0);
  assert.equal(await page.frames()[1].evaluate(() => window.__damperlab.model()), before, "a drag in the embed moved the model");
  // A damaged link in the frame keeps the embed's layout and says what is wrong.
  await page.setContent(`<!DOCTYPE html><title>course</title>
    <iframe id="f" sandbox="allow-scripts" width="900" height="420" src="${server.url}#m1.eNqrVkrOTFGyUlAqzs9NBQA&embed"></iframe>`);
  const damaged = page.frameLocator("#f");
  await damaged.locator("#chart-canvas").waitFor();
  await damaged.locator(".notice").waitFor();
  assert.equal(await damaged.locator(".top").isVisible(), false, "a damaged link showed the whole page in the frame");
});

test("a link that hides every output opens a chart that says so", async () => {
  const { page } = await open(context, server.url);
  await page.evaluate(() => { location.hash = "example=paper-block-damper&hide=0,1"; });
  await page.waitForSelector("#chart-all-hidden");
  assert.match(await page.locator("#chart-all-hidden").textContent(), /Every output is hidden/);
  await page.locator("#chart-readout input[type=checkbox]").first().check();
  await page.waitForFunction(() => !document.querySelector("#chart-all-hidden"));
});
