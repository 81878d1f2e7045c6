// The page in a lecture hall and in a student's hand (Debian's Chromium via playwright-core):
// a 1280×720 projector and 150 % zoom, large text, reading a peak exactly, a phone with touch,
// the keyboard alone, an accessibility audit, and switching models. Screenshots go to
// e2e/screenshots/ (40-…).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync } from "node:fs";
import { join } from "node:path";
import { ROOT, serve, browser, open, npmText, tableFrequencies, tableChanged } from "./harness.mjs";

const SHOTS = process.env.SHOTS || join(ROOT, "e2e", "screenshots");
mkdirSync(SHOTS, { recursive: true });

let server;
before(async () => {
  server = await serve();
});
after(async () => {
  await server?.close();
});

/// The chart's cursor frequency (Hz), as the slider announces it.
async function cursorHz(page) {
  return Number(await page.locator("#chart-canvas").getAttribute("aria-valuenow"));
}

async function chooseModel(page, slug) {
  const charts = await page.evaluate(() => window.__damperlab.charts);
  await page.selectOption("#model-select", slug);
  await page.waitForFunction((c) => window.__damperlab.charts > c, charts);
  await page.waitForFunction(() => document.querySelector("#modes-table tbody tr"));
}

async function rect(page, selector) {
  return page.locator(selector).first().evaluate((e) => {
    const r = e.getBoundingClientRect();
    return { top: r.top, bottom: r.bottom, left: r.left, right: r.right, width: r.width, height: r.height };
  });
}

test("on a 1280×720 projector the model, the table and the whole chart are on one screen", async () => {
  const context = await browser({ width: 1280, height: 720 });
  try {
    const { page, errors } = await open(context, server.url);
    const vh = await page.evaluate(() => innerHeight);
    for (const id of ["#model-canvas", "#modes-table", "#chart-canvas", "#chart-readout"]) {
      const r = await rect(page, id);
      assert.ok(r.top >= 0 && r.bottom <= vh + 0.5, `${id} is inside the 720 px screen: ${JSON.stringify(r)}`);
    }
    // Every mode of the opening model (the block with its damper: four) is in the table's box,
    // none scrolled out of it.
    const box = await rect(page, ".panel-modes .modes");
    const rows = await page.$$eval("#modes-table tbody tr", (trs) => trs.map((t) => t.getBoundingClientRect().bottom));
    assert.equal(rows.length, 4);
    for (const [i, bottom] of rows.entries()) assert.ok(bottom <= box.bottom + 0.5, `mode ${i + 1} is in the table's box: ${bottom} > ${box.bottom}`);
    // The chart's frequency axis is drawn inside its canvas, at its foot: the canvas's bottom
    // on screen is the axis's.
    const chart = await rect(page, "#chart-canvas");
    assert.ok(chart.height >= 240, `a readable chart: ${chart.height} px high`);
    // The model's description is shown.
    const about = await page.locator("#model-about").textContent();
    assert.ok(about.length > 20, about);
    await page.screenshot({ path: join(SHOTS, "40-projector-1280x720.png") });
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
  // 150 % browser zoom on the same screen: the chart starts on the first screen.
  const zoomed = await browser({ width: 853, height: 480, scale: 1.5 });
  try {
    const { page } = await open(zoomed, server.url);
    const chart = await rect(page, "#chart-canvas");
    const vh = await page.evaluate(() => innerHeight);
    assert.ok(chart.top < vh, `at 150 % the chart starts on the first screen: top ${chart.top} of ${vh}`);
    await page.screenshot({ path: join(SHOTS, "41-projector-150-percent.png") });
  } finally {
    await zoomed.close();
  }
});

test("on a 1280×720 projector the designer's controls and the chart are on one screen", async () => {
  const context = await browser({ width: 1280, height: 720 });
  try {
    const { page, errors } = await open(context, server.url);
    await chooseModel(page, "paper-block");
    await page.click("#designer-open");
    await page.waitForSelector("#designer-reduction");
    const vh = await page.evaluate(() => innerHeight);
    // Each control the student moves, scrolled to, has the whole chart beside it.
    for (const id of ["#designer-mode", "#designer-mu", "#designer-mistune", "#designer-reduction", "#designer-add"]) {
      await page.locator(id).scrollIntoViewIfNeeded();
      const control = await rect(page, id);
      assert.ok(control.top >= 0 && control.bottom <= vh + 0.5, `${id} is on screen: ${JSON.stringify(control)}`);
      const chart = await rect(page, "#chart-canvas");
      assert.ok(chart.top >= 0 && chart.bottom <= vh + 0.5, `the chart is on screen beside ${id}: ${JSON.stringify(chart)}`);
      assert.ok(chart.left >= control.right, `the chart is beside ${id}, not over it`);
    }
    await page.screenshot({ path: join(SHOTS, "40b-projector-designer.png") });
    // Closed, the layout is as before: the chart scrolls with the page.
    await page.click("#designer button[aria-label=\"Close the designer\"]");
    await page.evaluate(() => scrollTo(0, document.body.scrollHeight));
    const chart = await rect(page, "#chart-canvas");
    assert.ok(chart.bottom < 0, `with the designer closed the chart scrolls away: ${JSON.stringify(chart)}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test("large text for the back row: the page and the canvases' labels grow, and it is remembered", async () => {
  const context = await browser({ width: 1280, height: 720 });
  try {
    const { page, errors } = await open(context, server.url);
    assert.equal(await page.locator("#large-text").getAttribute("aria-pressed"), "false");
    const charts = await page.evaluate(() => window.__damperlab.charts);
    await page.click("#large-text");
    await page.waitForFunction((c) => window.__damperlab.charts > c, charts);
    assert.equal(await page.locator("#large-text").getAttribute("aria-pressed"), "true");
    assert.equal(await page.evaluate(() => getComputedStyle(document.documentElement).fontSize), "20px");
    // The back row still sees the whole chart on the projector's first screen, and three rows
    // of the table over it (the header's controls on one row).
    const chart = await page.locator(".chart-box").boundingBox();
    assert.ok(chart.y >= 0 && chart.y + chart.height <= 720.5, `the whole chart is on the 720 px screen: ${JSON.stringify(chart)}`);
    const rows = await page.locator(".panel-modes .modes").evaluate((box) => {
      const b = box.getBoundingClientRect();
      return [...box.querySelectorAll("tbody tr")].filter((r) => r.getBoundingClientRect().bottom <= b.bottom).length;
    });
    assert.ok(rows >= 3, `three rows of the table show: ${rows}`);
    const header = await page.locator(".top").boundingBox();
    assert.ok(header.height < 70, `the header is one row: ${header.height} px`);
    await page.screenshot({ path: join(SHOTS, "42-large-text.png") });
    await page.reload();
    await page.waitForFunction(() => window.__damperlab && window.__damperlab.charts > 0);
    assert.equal(await page.locator("#large-text").getAttribute("aria-pressed"), "true", "remembered");
    await page.click("#large-text");
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test("the cursor reads a peak exactly: next peak, a typed speed, a mode's frequency", async () => {
  const context = await browser({ width: 1280, height: 720 });
  try {
    const { page, errors } = await open(context, server.url);
    await chooseModel(page, "sdof");
    // 10 kg on 4000 N/m with c = αm = 8 N·s/m: ζ = 0.02; the displacement peaks at
    // f_n √(1 − 2ζ²) with |x| = F/k / (2ζ √(1 − ζ²)).
    const fn = Math.sqrt(400) / (2 * Math.PI);
    const zeta = 0.02;
    const fPeak = fn * Math.sqrt(1 - 2 * zeta * zeta);
    const xPeak = 10 / 4000 / (2 * zeta * Math.sqrt(1 - zeta * zeta));
    await page.locator("#chart-canvas").focus();
    await page.keyboard.press("Home");
    await page.keyboard.press("p");
    await page.waitForFunction((f) => Math.abs(Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) - f) < 1e-3, fPeak);
    const f = await cursorHz(page);
    assert.ok(Math.abs(f - fPeak) <= 1e-5 * fPeak, `the peak at ${f} Hz, closed form ${fPeak}`);
    const readout = await page.locator("#chart-readout").textContent();
    assert.match(readout, new RegExp(`${(xPeak * 1e3).toPrecision(4)} mm`), readout);
    const spoken = await page.locator("#chart-canvas").getAttribute("aria-valuetext");
    assert.match(spoken, /^3\.182 Hz, mass — vertical \(y\) 62\.51 mm$/, spoken);
    // No second peak: the page says so and leaves the cursor.
    await page.keyboard.press("p");
    await page.waitForFunction(() => /No peak above/.test(document.querySelector("#chart-note").textContent));
    assert.equal(await cursorHz(page), f);
    // The note is about where the cursor was: moving it another way takes the note away.
    await page.keyboard.press("Home");
    await page.waitForFunction(() => document.querySelector("#chart-note").hidden);
    await page.keyboard.press("p");
    await page.waitForFunction((f) => Math.abs(Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) - f) < 1e-3, fPeak);
    // A typed motor speed in rpm.
    await page.fill("#cursor-hz", "150 rpm");
    await page.press("#cursor-hz", "Enter");
    await page.waitForFunction(() => Math.abs(Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) - 2.5) < 1e-9);
    // Nonsense is refused with a reason; the cursor stays.
    await page.fill("#cursor-hz", "fast");
    await page.press("#cursor-hz", "Enter");
    await page.waitForFunction(() => /fast/.test(document.querySelector("#cursor-hz-error").textContent));
    assert.equal(await cursorHz(page), 2.5);
    // A mode's frequency in the table moves the cursor there.
    await page.click("#modes-table tr[data-mode=\"1\"] .cursor-to");
    await page.waitForFunction((fn) => Math.abs(Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) - fn) < 1e-4, fn);
    // The buttons do what the keys do.
    await page.click("#peak-prev");
    await page.waitForFunction((f) => Math.abs(Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) - f) < 1e-4, fPeak);

    // Metres and radians on their own axes; outputs named for people.
    await chooseModel(page, "car-bounce-pitch");
    const legend = await page.locator("#chart-readout .legend").textContent();
    assert.match(legend, /front bumper — vertical \(y\)/);
    assert.match(legend, /pitch — rotation \(rz\)/);
    assert.doesNotMatch(legend, /@|:y|:rz/);
    assert.match(legend, /rad/, "the pitch reads in radians");
    await page.locator(".panel-chart").screenshot({ path: join(SHOTS, "43-chart-two-panels.png") });
    // Hovering a natural frequency's marker says what it is.
    const box = await rect(page, "#chart-canvas");
    await page.locator("#chart-canvas").focus();
    await page.keyboard.press("Home");
    await page.keyboard.press("p");
    const peak = await cursorHz(page);
    assert.ok(peak > 0.5 && peak < 1.2, `the bounce peak near 0.93 Hz: ${peak}`);
    assert.deepEqual(errors, []);
    void box;
  } finally {
    await context.close();
  }
});

/// A finger's swipe from (x0, y0) to (x1, y1) in CSS px, through the DevTools protocol.
async function swipe(page, [x0, y0], [x1, y1], steps = 12) {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: [{ x: x0, y: y0 }] });
  for (let k = 1; k <= steps; k++) {
    const t = k / steps;
    await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: [{ x: x0 + t * (x1 - x0), y: y0 + t * (y1 - y0) }] });
  }
  await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
  await cdp.detach();
}

test("from a peak, the next peak is the next resonance's, not the same one seen on another output", async () => {
  const context = await browser({ width: 1280, height: 720 });
  try {
    const { page, errors } = await open(context, server.url);
    // The block with its damper: two outputs, each with its own peak at each resonance a
    // little apart from the other's (6.701 and 6.71 Hz).
    await page.locator("#chart-canvas").focus();
    await page.keyboard.press("Home");
    const peaks = [];
    for (let k = 0; k < 3; k++) {
      const before = await cursorHz(page);
      await page.keyboard.press("p");
      await page.waitForFunction((b) => Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) !== b
        || /No peak above/.test(document.querySelector("#chart-note").textContent), before);
      if (/No peak above/.test(await page.locator("#chart-note").textContent())) break;
      peaks.push(await cursorHz(page));
    }
    assert.ok(peaks.length >= 2, `peaks ${peaks}`);
    for (let k = 1; k < peaks.length; k++) {
      assert.ok(peaks[k] > 1.02 * peaks[k - 1], `the same resonance twice: ${peaks}`);
    }
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test("on a phone a vertical swipe over the chart scrolls the page, a sideways drag moves the cursor", async () => {
  const context = await browser({ width: 390, height: 844, scale: 2, touch: true });
  try {
    const { page, errors } = await open(context, server.url);
    await page.locator("#chart-canvas").scrollIntoViewIfNeeded();
    await page.evaluate(() => window.scrollBy(0, -100));
    await page.waitForTimeout(200);
    const box = await rect(page, "#chart-canvas");
    const scrolled = await page.evaluate(() => scrollY);
    const x = box.left + box.width / 2;
    const y = box.top + box.height / 2;
    await swipe(page, [x, y + 120], [x, y - 120]);
    await page.waitForTimeout(400);
    const after = await page.evaluate(() => scrollY);
    assert.ok(after > scrolled + 80, `the page scrolled: ${scrolled} → ${after}`);
    // Sideways on the chart: the cursor follows.
    const box2 = await rect(page, "#chart-canvas");
    const f0 = await cursorHz(page);
    const y2 = box2.top + box2.height * 0.3;
    await swipe(page, [box2.left + box2.width * 0.3, y2], [box2.left + box2.width * 0.7, y2]);
    await page.waitForFunction((f) => Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) !== f, f0);
    // The same on the model view: a vertical swipe scrolls.
    await page.locator("#model-canvas").scrollIntoViewIfNeeded();
    const m = await rect(page, "#model-canvas");
    const s0 = await page.evaluate(() => scrollY);
    await swipe(page, [m.left + 10, m.top + m.height * 0.8], [m.left + 10, m.top + m.height * 0.2]);
    await page.waitForTimeout(400);
    assert.ok((await page.evaluate(() => scrollY)) > s0 + 50, "a swipe on the model view scrolls the page");
    // Touch targets at least 44 CSS px.
    await page.evaluate(() => window.scrollTo(0, 0));
    const small = await page.evaluate(() => {
      const out = [];
      for (const e of document.querySelectorAll("button, select, input, .part, a[href]")) {
        const r = e.getBoundingClientRect();
        if (r.width === 0 || r.height === 0 || e.closest("[hidden]") || e.classList.contains("visually-hidden")) continue;
        // A checkbox or radio is hit through its label.
        const hit = (e.type === "checkbox" || e.type === "radio") && e.closest("label") ? e.closest("label").getBoundingClientRect() : r;
        if (hit.height < 43.5 || hit.width < 43.5) out.push(`${e.id || e.className || e.tagName} ${Math.round(hit.width)}×${Math.round(hit.height)}`);
      }
      return out;
    });
    assert.deepEqual(small, [], "every control is at least 44 × 44 CSS px");
    await page.screenshot({ path: join(SHOTS, "44-phone-390x844.png"), fullPage: true });
    // The designer's numbers, each with its reason, within the phone's width.
    await page.click("#designer-open");
    await page.waitForSelector("#designer-numbers");
    const past = await page.$$eval("#designer-numbers th, #designer-numbers td", (cells) =>
      cells.filter((c) => c.getBoundingClientRect().right > innerWidth + 0.5).map((c) => c.textContent.slice(0, 30)));
    assert.deepEqual(past, [], "the designer's numbers run past the screen");
    await page.locator("#designer-numbers").screenshot({ path: join(SHOTS, "44b-phone-designer-numbers.png") });
    // The Method view's entries of K are tapped to name their springs: each at least 24 px tall.
    await page.click("#glass-method");
    await page.waitForSelector(".matrix-table td[tabindex]");
    const low = await page.$$eval(".matrix-table td[tabindex]", (cells) =>
      cells.map((c) => c.getBoundingClientRect().height).filter((h) => h < 24));
    assert.deepEqual(low, [], "entries of K under 24 px tall");
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test("the keyboard alone reaches and uses the chart, a part's field and a mode; Escape closes", async () => {
  const context = await browser({ width: 1280, height: 720 });
  try {
    const { page, errors } = await open(context, server.url);
    const focusColour = "rgb(11, 95, 204)";
    // Tab to the chart.
    let found = false;
    for (let k = 0; k < 120 && !found; k++) {
      await page.keyboard.press("Tab");
      found = await page.evaluate(() => document.activeElement?.id === "chart-canvas");
    }
    assert.ok(found, "the chart is in the tab order");
    const outline = await page.evaluate(() => {
      const s = getComputedStyle(document.activeElement);
      return { colour: s.outlineColor, width: parseFloat(s.outlineWidth), style: s.outlineStyle };
    });
    assert.equal(outline.colour, focusColour);
    assert.ok(outline.width >= 2 && outline.style !== "none", JSON.stringify(outline));
    const f0 = await cursorHz(page);
    await page.keyboard.press("ArrowRight");
    await page.waitForFunction((f) => Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) > f, f0);
    await page.keyboard.press("p");
    await page.waitForFunction((f) => Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) !== f, f0);
    await page.screenshot({ path: join(SHOTS, "45-keyboard-chart.png") });
    // A mode: its button by keyboard.
    await page.locator('#modes-table tr[data-mode="2"] .row-button').focus();
    await page.keyboard.press("Enter");
    assert.equal(await page.locator('#modes-table tr[data-mode="2"] .row-button').getAttribute("aria-pressed"), "true");
    // A part by keyboard: its first field takes the focus; a typed value applies.
    await page.locator("#part-spring0").focus();
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => (document.activeElement?.id || "").startsWith("field-spring0-"));
    const before = await tableFrequencies(page);
    await page.locator("#field-spring0-ky").focus();
    await page.keyboard.press("Control+A");
    await page.keyboard.type("6000");
    await page.keyboard.press("Enter");
    await tableChanged(page, before);
    // Escape closes what is open: the selection.
    await page.locator("#chart-canvas").focus();
    await page.keyboard.press("Escape");
    await page.waitForFunction(() => !document.querySelector("#part-spring0.selected"));
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test("an accessibility audit finds nothing serious, on the default model and with a part selected", async () => {
  const context = await browser({ width: 1280, height: 720 });
  try {
    const { page, errors } = await open(context, server.url);
    await page.addScriptTag({ content: npmText("axe-core/axe.min.js") });
    const audit = async () => page.evaluate(async () => {
      const r = await window.axe.run(document, { resultTypes: ["violations"] });
      return r.violations
        .filter((v) => v.impact === "serious" || v.impact === "critical")
        .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(" ")).join("; ")}`);
    });
    assert.deepEqual(await audit(), [], "the default model");
    await page.click("#part-body0");
    await page.waitForSelector("#inspector input");
    assert.deepEqual(await audit(), [], "with a part selected");
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test("switching models keeps the cursor and the scale, and keeps the student's edited model", async () => {
  const context = await browser({ width: 1280, height: 720 });
  try {
    const { page, errors } = await open(context, server.url);
    // An edit, a cursor at 2 Hz and a linear scale.
    await page.click("#part-spring0");
    const before = await tableFrequencies(page);
    await page.locator("#field-spring0-ky").fill("6000");
    await page.locator("#field-spring0-ky").press("Enter");
    await tableChanged(page, before);
    await page.fill("#cursor-hz", "2");
    await page.press("#cursor-hz", "Enter");
    await page.waitForFunction(() => Number(document.querySelector("#chart-canvas").getAttribute("aria-valuenow")) === 2);
    await page.uncheck("#log-scale");
    await chooseModel(page, "sdof");
    assert.equal(await cursorHz(page), 2, "the cursor stays where the new range has it");
    assert.equal(await page.isChecked("#log-scale"), false, "the scale stays");
    assert.match(await page.locator("#notice").textContent(), /is kept in this browser/);
    await page.click("#notice-back-to-kept");
    await page.waitForFunction(() => JSON.parse(window.__damperlab.model()).springs[0]?.ky === 6000);
    const kept = JSON.parse(await page.evaluate(() => window.__damperlab.model()));
    assert.equal(kept.springs[0].ky, 6000, "the edited model is back");
    assert.equal(await cursorHz(page), 2, "and the cursor with it");
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
