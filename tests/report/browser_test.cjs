#!/usr/bin/env node
// The report page in a real browser (Debian's headless Chromium, driven by playwright-core):
//   node browser_test.cjs NODE_MODULES REPORT.html RUN_DIR SHOT_PREFIX
// Checks: the page loads from file:// with no console error and no network request; every chart
// is drawn; the decimated data keep the CSV's extremes of lambda_1 (min/max per bucket); playing
// moves the drawn tool point; scrubbing moves every chart's cursor to the scrubbed time. Saves
// SHOT_PREFIX.png (the top of the page) and SHOT_PREFIX-full.png (the whole page).
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");

const [modules, html, runDir, shot] = process.argv.slice(2);
const { chromium } = require(path.join(path.resolve(modules), "playwright-core"));

let failed = 0, passed = 0;
function check(ok, what) {
  if (ok) { passed++; console.log(`  ok: ${what}`); } else { failed++; console.log(`  FAIL: ${what}`); }
}

function csvExtremes(file, name) {
  const lines = fs.readFileSync(file, "utf8").trim().split("\n");
  const c = lines[0].split(",").indexOf(name);
  let lo = Infinity, hi = -Infinity;
  for (const l of lines.slice(1)) { const v = +l.split(",")[c]; lo = Math.min(lo, v); hi = Math.max(hi, v); }
  return [lo, hi];
}

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "apfc-chromium-"));
  // a fresh profile (--user-data-dir) for every run
  const browser = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium",
    headless: true,
    viewport: { width: 1400, height: 1000 },
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--enable-unsafe-swiftshader"],
  });
  try {
    const page = browser.pages()[0] || (await browser.newPage());
    const errors = [], requests = [];
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) requests.push(r.url()); });
    await page.goto("file://" + path.resolve(html));
    await page.waitForFunction(() => window.apfcReport && window.apfcReport.ready, null, { timeout: 20000 });
    const info = await page.evaluate(() => ({ charts: window.apfcReport.charts(), frames: window.apfcReport.frames(),
      canvas: document.querySelectorAll("#arm canvas").length }));
    check(info.charts >= 8, `${info.charts} charts drawn`);
    check(info.frames > 100, `${info.frames} animation frames`);
    check(info.canvas === 1, "the arm is drawn on a canvas");

    // the envelope: the plotted lambda_1 reaches the CSV's extremes
    const [lo, hi] = csvExtremes(path.join(runDir, "trajectory.csv"), "lambda_1");
    const [plo, phi] = await page.evaluate(() => {
      const d = JSON.parse(document.getElementById("apfc-data").textContent);
      const g = d.plot.groups.find((x) => x.title.startsWith("Contact force"));
      const y = g.series[0].data.filter((v) => v != null);
      return [Math.min(...y), Math.max(...y)];
    });
    const tol = (v) => 1e-4 * Math.max(1, Math.abs(v));
    check(Math.abs(plo - lo) < tol(lo) && Math.abs(phi - hi) < tol(hi),
      `plotted lambda_1 keeps the CSV extremes [${lo}, ${hi}] (plotted [${plo}, ${phi}])`);

    // playing moves the tool
    await page.evaluate(() => window.apfcReport.seek(0));
    const a = await page.evaluate(() => ({ p: window.apfcReport.drawnTool(), t: window.apfcReport.time() }));
    await page.click("button.play");
    let moved = 0;
    for (let i = 0; i < 8; ++i) {  // sampled while playing (a periodic path may come back)
      await page.waitForTimeout(150);
      const p = await page.evaluate(() => window.apfcReport.drawnTool());
      moved = Math.max(moved, Math.hypot(p[0] - a.p[0], p[1] - a.p[1]));
    }
    await page.click("button.play");
    const b = await page.evaluate(() => ({ p: window.apfcReport.drawnTool(), t: window.apfcReport.time() }));
    check(b.t > a.t + 0.2, `the animation advanced from t = ${a.t} to t = ${b.t} s`);
    check(moved > 2, `the drawn tool point moved ${moved.toFixed(1)} px`);

    // scrubbing moves every chart's cursor to the scrubbed time
    const box = await page.locator("input.scrub").boundingBox();
    await page.mouse.click(box.x + 0.6 * box.width, box.y + box.height / 2);
    const s = await page.evaluate(() => ({ t: window.apfcReport.time(), c: window.apfcReport.cursorTimes(),
      tEnd: JSON.parse(document.getElementById("apfc-data").textContent).plot.x.slice(-1)[0] }));
    check(s.t > 0.45 * s.tEnd && s.t < 0.75 * s.tEnd, `scrubbed to t = ${s.t} s`);
    const off = s.c.map((c) => (c == null ? Infinity : Math.abs(c - s.t)));
    check(Math.max(...off) < 0.01 * s.tEnd, `every chart's cursor at the scrubbed time (max offset ${Math.max(...off).toFixed(4)} s)`);
    const dr = await page.evaluate(() => window.apfcReport.drawnTool());
    check(Math.hypot(dr[0] - b.p[0], dr[1] - b.p[1]) > 0.5, "scrubbing redraws the arm");

    check(errors.length === 0, `no console errors${errors.length ? ": " + errors.join(" | ") : ""}`);
    check(requests.length === 0, `no network requests${requests.length ? ": " + requests.join(" ") : ""}`);
    await page.screenshot({ path: shot + ".png" });
    await page.screenshot({ path: shot + "-full.png", fullPage: true });
  } finally {
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
})().catch((e) => { console.error(e); process.exit(1); });
