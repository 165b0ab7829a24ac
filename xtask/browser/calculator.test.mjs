// The calculator page in a real browser (Chromium through playwright-core), against a running
// `bdtm serve`. Run by `cargo xtask browser-test`, which starts the server and sets:
//   BDTM_URL         the server's address (http://127.0.0.1:PORT/)
//   BDTM_BIN         the bdtm binary, whose reports the page's numbers must equal
//   BDTM_ROOT        the repository (for examples/)
//   CHROMIUM         the browser to drive
//   BDTM_SCREENSHOT  where to write the screenshot of the page at 1280×800
//   BDTM_SCRATCH     a folder for downloaded and written files

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { chromium } from "playwright-core";

const URL = process.env.BDTM_URL;
const BIN = process.env.BDTM_BIN;
const ROOT = process.env.BDTM_ROOT;
const SCRATCH = process.env.BDTM_SCRATCH;
const SCREENSHOT = process.env.BDTM_SCREENSHOT;

let browser;
const consoleErrors = [];

before(async () => {
  for (const [name, value] of Object.entries({ URL, BIN, ROOT, SCRATCH, SCREENSHOT })) {
    assert.ok(value, `BDTM_${name} is not set: run cargo xtask browser-test`);
  }
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM,
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
  });
});

after(async () => {
  await browser?.close();
});

async function open(url = URL, viewport = { width: 1280, height: 800 }) {
  const context = await browser.newContext({ viewport, acceptDownloads: true });
  const page = await context.newPage();
  page.on("console", (message) => {
    if (message.type() === "error") consoleErrors.push(message.text());
  });
  page.on("pageerror", (error) => consoleErrors.push(String(error)));
  // The requests still unanswered, named when a page does not settle.
  page.pending = new Map();
  page.on("request", (r) => page.pending.set(r, `${r.method()} ${r.url()}`));
  page.on("requestfinished", (r) => page.pending.delete(r));
  page.on("requestfailed", (r) => page.pending.set(r, `${r.method()} ${r.url()} failed: ${r.failure()?.errorText}`));
  await page.goto(url, { timeout: 90000 });
  await settled(page);
  return page;
}

// Waits until the page has evaluated its last change (state ok or error). The wait is long
// because a first start of Chromium on a busy two-core machine is slow; a page that never
// settles fails with the state it stayed in.
async function settled(page) {
  try {
    await page.waitForFunction(() => ["ok", "error"].includes(document.body.dataset.state), null, {
      timeout: 30000,
    });
  } catch (error) {
    const stuck = await page.evaluate(() => document.body.dataset.state).catch(() => "unknown");
    const pending = [...(page.pending?.values() ?? [])].join(", ") || "none";
    throw new Error(`the page did not settle (state ${stuck}; requests unanswered: ${pending}): ${error.message}`);
  }
  return page.evaluate(() => document.body.dataset.state);
}

// Replaces the text of the input for `fieldPath` as a person types it.
async function type(page, fieldPath, text) {
  const input = page.locator(`[data-path='${fieldPath}']`);
  await input.fill("");
  await input.pressSequentially(text, { delay: 10 });
  await settled(page);
}

function cell(page, row, vehicle) {
  return page.locator(`#report tr[data-row="${row}"] td[data-vehicle="${vehicle}"]`).innerText();
}

function bdtm(args) {
  return execFileSync(BIN, args, { encoding: "utf8" });
}

// The cells of one row of `bdtm run --format table` (label, unit, then one per vehicle).
function tableCells(table, label) {
  const line = table.split("\n").find((l) => l.trimStart().startsWith(label + " "));
  assert.ok(line, `no line ${label}`);
  return line.trim().slice(label.length).trim().split(/\s+/).slice(1);
}

function scratch(name) {
  fs.mkdirSync(SCRATCH, { recursive: true });
  return path.join(SCRATCH, name);
}

const golden = () => fs.readFileSync(path.join(ROOT, "examples", "spreadsheet.toml"), "utf8");

test("the page loads with the spreadsheet case, its report and four charts", async () => {
  const page = await open();
  assert.equal(await page.title(), "BDTM calculator · bekker");
  // The report is `bdtm`'s: DP/W of the golden case in both columns.
  const table = bdtm([]);
  assert.deepEqual(
    [await cell(page, "dp_per_weight", 0), await cell(page, "dp_per_weight", 1)],
    tableCells(table, "DP/Weight"),
  );
  const verdict = page.locator('#report tr[data-row="verdict.fifty_passes"] td[data-vehicle="0"]');
  assert.equal(await verdict.innerText(), "NO-GO");
  assert.equal(await verdict.getAttribute("class"), "nogo");
  const charts = await page.locator("#charts img").evaluateAll((images) =>
    images.map((img) => img.complete && img.naturalWidth > 0));
  assert.deepEqual(charts, [true, true, true, true]);
  // The form's fields are the schema's keys: every number of [soil] and [operating] and of a
  // track (the first vehicle) has its field.
  const schema = await page.evaluate(async () => (await fetch("/api/schema")).json());
  const wanted = schema.filter((k) => ["number", "whole", "choice", "flag"].includes(k.holds) &&
    (["soil", "operating"].includes(k.table) || (k.table === "vehicle" && k.kinds.includes("track"))))
    .map((k) => (k.table === "vehicle" ? `vehicle[0].${k.name}` : `${k.table}.${k.name}`));
  const shown = await page.locator("#form [data-path]").evaluateAll((inputs) => inputs.map((i) => i.dataset.path));
  assert.deepEqual(wanted.filter((path) => !shown.includes(path)), []);
  // Every input has a label.
  const unlabelled = await page.evaluate(() =>
    [...document.querySelectorAll("input, select")].filter((input) =>
      input.type !== "file" && !input.labels?.length && !input.getAttribute("aria-label"))
      .map((input) => input.id));
  assert.deepEqual(unlabelled, []);
  await page.close();
});

test("changing kφ gives the DP/W that bdtm run gives for that scenario", async () => {
  const page = await open();
  await type(page, "soil.kphi", "5.5");
  const redraw = await page.evaluate(() => document.body.dataset.redrawMs);
  console.log(`# report and charts redrawn ${redraw} ms after the last keystroke`);
  const file = scratch("kphi.toml");
  fs.writeFileSync(file, golden().replace(/^kphi = 3 /m, "kphi = 5.5 "));
  const expected = tableCells(bdtm(["run", file]), "DP/Weight");
  assert.deepEqual([await cell(page, "dp_per_weight", 0), await cell(page, "dp_per_weight", 1)], expected);
  assert.notDeepEqual(expected, tableCells(bdtm([]), "DP/Weight"));
  await page.close();
});

test("a vehicle is added, renamed and removed", async () => {
  const page = await open();
  await page.getByRole("button", { name: "Add vehicle" }).click();
  await settled(page);
  const heads = () => page.locator("#report thead th").allInnerTexts();
  assert.deepEqual(await heads(), ["Row", "Unit", "tracked", "wheeled", "vehicle 3"]);
  await type(page, "vehicle[2].name", "light rover");
  assert.deepEqual(await heads(), ["Row", "Unit", "tracked", "wheeled", "light rover"]);
  await type(page, "vehicle[2].weight", "450");
  assert.equal(await cell(page, "ground_pressure", 2), "4.6875"); // 450 lb / 96 in^2
  await page.getByRole("button", { name: "Remove vehicle light rover" }).click();
  await settled(page);
  assert.deepEqual(await heads(), ["Row", "Unit", "tracked", "wheeled"]);
  await page.close();
});

test("a negative width shows its error beside the field and keeps the last good report", async () => {
  const page = await open();
  const before = await cell(page, "dp_per_weight", 1);
  await type(page, "vehicle[1].width", "-4");
  assert.equal(await page.evaluate(() => document.body.dataset.state), "error");
  const error = page.locator('[data-error-for="vehicle[1].width"]');
  const message = await error.innerText();
  // The message names the vehicle by its index and its name.
  assert.match(message, /vehicle\[1\] \("wheeled"\)\.width = -4 is out of range/);
  // The same message as the command line's.
  const file = scratch("negative.toml");
  fs.writeFileSync(file, golden().replace(/^width = 4 /m, "width = -4 "));
  let stderr = "";
  try { bdtm(["run", file]); } catch (e) { stderr = e.stderr; }
  assert.equal(stderr, `bdtm: error: ${file}: ${message}\n`);
  assert.equal(await page.locator("[data-path='vehicle[1].width']").getAttribute("aria-invalid"), "true");
  assert.equal(await cell(page, "dp_per_weight", 1), before);
  assert.match(await page.locator("#report").getAttribute("class"), /stale/);
  await type(page, "vehicle[1].width", "4");
  assert.equal(await error.innerText(), "");
  await page.close();
});

test("switching to SI and back changes no number", async () => {
  const page = await open();
  const values = () => page.locator("#form [data-path]").evaluateAll((inputs) =>
    inputs.map((i) => [i.dataset.path, i.type === "checkbox" ? i.checked : i.value]));
  const before = await values();
  const report = await page.locator("#report").innerHTML();
  await page.getByLabel("SI (m, N, Pa)").check();
  await settled(page);
  assert.equal(await page.locator("[data-path='vehicle[0].width']").inputValue(), "0.0762");
  // 0.2 psi is 1378.95145863 Pa: shown to seven significant digits, kept exact (the numbers
  // come back unchanged below).
  assert.equal(await page.locator("[data-path='soil.cohesion']").inputValue(), "1378.951");
  assert.match(await page.locator("label[for='f-vehicle-0-weight']").innerText(), /\(N\)/);
  // The SI report is `bdtm run` of the SI example (the golden case in SI).
  assert.equal(await cell(page, "drawbar_pull", 0),
    tableCells(bdtm(["run", path.join(ROOT, "examples", "spreadsheet-si.toml")]), "DP")[0]);
  for (let k = 0; k < 3; k++) {
    await page.getByLabel("imperial (in, lb, psi)").check();
    await settled(page);
    await page.getByLabel("SI (m, N, Pa)").check();
    await settled(page);
  }
  await page.getByLabel("imperial (in, lb, psi)").check();
  await settled(page);
  assert.deepEqual(await values(), before);
  assert.equal(await page.locator("#report").innerHTML(), report);
  await page.close();
});

test("the downloaded TOML gives the same report through the command line", async () => {
  const page = await open();
  await type(page, "operating.slip", "0.35");
  await page.getByLabel("SI (m, N, Pa)").check();
  await settled(page);
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Download TOML" }).click(),
  ]);
  assert.equal(download.suggestedFilename(), "scenario.toml");
  const file = scratch("downloaded.toml");
  await download.saveAs(file);
  // The page's report is the command line's: the HTML it shows is the CLI's report of the
  // downloaded file rendered by the same server, and the CLI's table has the page's cells.
  const html = await page.evaluate(async (text) => {
    const r = await fetch("/api/evaluate?format=html", {
      method: "POST", body: text, headers: { "Content-Type": "application/toml" },
    });
    // Parsed as the page's report is, so that both are serialised alike.
    const parsed = document.createElement("div");
    parsed.innerHTML = await r.text();
    return parsed.innerHTML;
  }, fs.readFileSync(file, "utf8"));
  assert.equal(await page.locator("#report").innerHTML(), html);
  const table = bdtm(["run", file]);
  assert.deepEqual(
    [await cell(page, "dp_per_weight", 0), await cell(page, "dp_per_weight", 1)],
    tableCells(table, "DP/Weight"),
  );
  assert.match(table, /slip = 0\.35/);
  // The file opens again in the page (upload).
  const other = await open();
  await other.locator("#upload").setInputFiles(file);
  // The page was settled before the upload: wait for the upload's own result (its form shows
  // the file's slip), then for the page to settle.
  await other.waitForFunction(
    () => document.querySelector("[data-path='operating.slip']")?.value === "0.35", null, { timeout: 30000 });
  await settled(other);
  assert.equal(await other.locator("#report").innerHTML(), html);
  await other.close();
  await page.close();
});

test("a shared link reproduces the page", async () => {
  const page = await open();
  await type(page, "soil.cohesion", "0.45");
  await page.getByRole("button", { name: "Add vehicle" }).click();
  await settled(page);
  const link = page.url();
  assert.match(link, /#s=/);
  const values = (p) => p.locator("#form [data-path]").evaluateAll((inputs) =>
    inputs.map((i) => [i.dataset.path, i.type === "checkbox" ? i.checked : i.value]));
  const shared = await open(link);
  assert.deepEqual(await values(shared), await values(page));
  assert.equal(await shared.locator("#report").innerHTML(), await page.locator("#report").innerHTML());
  await shared.close();
  await page.close();
});

test("the catalogue fills the soil fields", async () => {
  const page = await open();
  await page.getByLabel("Catalogue").selectOption("lete-sand");
  await settled(page);
  assert.equal(await page.locator("[data-path='soil.friction_angle_deg']").inputValue(), "31.1");
  assert.equal(await page.locator("[data-path='soil.n']").inputValue(), "0.79");
  assert.match(await page.locator("#report p.soil").innerText(), /phi = 31\.1 deg/);
  await page.close();
});

test("the P(GO) panel gives bdtm risk's probability", async () => {
  const page = await open();
  await page.locator("[data-spread='kphi']").selectOption("cv");
  await type(page, 'uncertainty."soil.kphi"', "0.3");
  await page.locator("[data-spread='cohesion']").selectOption("sd");
  await type(page, 'uncertainty."soil.cohesion"', "0.05");
  await page.locator("#risk-samples").fill("500");
  await settled(page);
  const shown = await page.locator("#risk td[data-p-go]").evaluateAll((cells) =>
    cells.map((c) => Number(c.dataset.pGo)));
  assert.equal(shown.length, 2);
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Download TOML" }).click(),
  ]);
  const file = scratch("risk.toml");
  await download.saveAs(file);
  assert.match(fs.readFileSync(file, "utf8"), /\[uncertainty\."soil\.kphi"\]/);
  const risk = JSON.parse(bdtm(["risk", file, "--samples", "500", "--seed", "1", "--threads", "1", "--format", "json"]));
  assert.deepEqual(shown, risk.vehicles.map((v) => v.p_go));
  // Sobol's indices name the inputs to measure better.
  assert.match(await page.locator("#risk tbody tr").first().innerText(), /soil\.(kphi|cohesion)/);
  await page.close();
});

test("an uploaded file's uncertainty is shown and used, with or without a control", async () => {
  // A triangular φ (no control of its kind on the page), a lognormal kφ, a vehicle's weight
  // (no control at all) and a correlation.
  const file = scratch("uploaded-uncertainty.toml");
  fs.writeFileSync(file, golden() + `
[uncertainty]
"soil.friction_angle_deg" = { dist = "triangular", low = 26, mode = 30, high = 32 }
"soil.kphi" = { dist = "lognormal", cv = 0.3 }
"vehicle.weight" = { dist = "normal", sd = 80 }
correlation = [["soil.friction_angle_deg", "soil.kphi", 0.4]]
`);
  const page = await open();
  await page.locator("#risk-samples").fill("500");
  await page.locator("#upload").setInputFiles(file);
  // The page was settled before the upload: wait for the upload's own result (the fourth
  // listed input appears only with it), then for the page to settle.
  await page.locator("#risk ul.uncertain li").nth(3).waitFor({ timeout: 30000 });
  await settled(page);
  const phi = page.locator("[data-spread='friction_angle_deg']");
  assert.equal(await phi.inputValue(), "kept");
  assert.match(await phi.locator("option:checked").innerText(), /triangular low 26 mode 30 high 32/);
  assert.equal(await page.locator("[data-spread='kphi']").inputValue(), "cv");
  const listed = await page.locator("#risk ul.uncertain li").allInnerTexts();
  assert.deepEqual(listed, [
    "soil.friction_angle_deg: triangular low 26 mode 30 high 32",
    "soil.kphi: lognormal cv 0.3",
    "vehicle.weight: normal sd 80 (from the file: edit it there)",
    "correlation of soil.friction_angle_deg and soil.kphi: 0.4",
  ]);
  const shown = await page.locator("#risk td[data-p-go]").evaluateAll((cells) =>
    cells.map((c) => Number(c.dataset.pGo)));
  const risk = JSON.parse(bdtm(["risk", file, "--samples", "500", "--seed", "1", "--threads", "1", "--format", "json"]));
  assert.deepEqual(shown, risk.vehicles.map((v) => v.p_go));
  // Editing another value keeps the entries the page has no control for.
  await type(page, "soil.cohesion", "0.25");
  assert.equal(await page.locator("#risk ul.uncertain li").count(), 4);
  assert.equal(await phi.inputValue(), "kept");
  await page.close();
});

test("the page is usable from the keyboard and on a narrow screen", async () => {
  const page = await open();
  await page.locator("[data-path='soil.kphi']").focus();
  // Tab moves to the kφ spread's kind, its amount, then n.
  await page.keyboard.press("Tab");
  assert.equal(await page.evaluate(() => document.activeElement.dataset.spread), "kphi");
  await page.keyboard.press("Tab");
  assert.equal(await page.evaluate(() => document.activeElement.dataset.spreadValue), "kphi");
  await page.keyboard.press("Tab");
  assert.equal(await page.evaluate(() => document.activeElement.dataset.path), "soil.n");
  await page.keyboard.press("Control+A");
  await page.keyboard.type("1.1");
  await settled(page);
  assert.match(await page.locator("#report p.soil").innerText(), /n = 1\.1/);
  await page.close();
  const narrow = await open(URL, { width: 390, height: 844 });
  const overflow = await narrow.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 0, `the page is ${overflow} px wider than a 390 px screen`);
  await narrow.close();
});

// The page with a spread entered, at a window size, settled.
async function withUncertainty(viewport) {
  const page = await open(URL, viewport);
  await page.locator("[data-spread='kphi']").selectOption("cv");
  await type(page, 'uncertainty."soil.kphi"', "0.3");
  await page.locator("#risk td[data-p-go]").first().waitFor();
  return page;
}

// The smallest text of each chart as shown, in CSS pixels: each <text>'s font size (its own
// or inherited) in the SVG's user units, times the width the image is shown at over the
// viewBox's width.
function chartTextPx(page) {
  return page.evaluate(async () => {
    const out = {};
    for (const img of document.querySelectorAll("#charts img")) {
      const svg = new DOMParser()
        .parseFromString(await (await fetch(img.src)).text(), "image/svg+xml").documentElement;
      const box = (svg.getAttribute("viewBox") || "").trim().split(/[\s,]+/).map(Number);
      const units = box.length === 4 ? box[2] : parseFloat(svg.getAttribute("width"));
      const size = (node) => {
        for (let n = node; n && n.getAttribute; n = n.parentNode) {
          const own = n.getAttribute("font-size");
          if (own) return parseFloat(own);
        }
        return 16;
      };
      const sizes = [...svg.querySelectorAll("text")].map(size);
      out[img.closest("figure").id] = Math.min(...sizes) * img.getBoundingClientRect().width / units;
    }
    return out;
  });
}

for (const viewport of [{ width: 1280, height: 800 }, { width: 1920, height: 1080 }]) {
  test(`at ${viewport.width}×${viewport.height} every chart's text is at least 11 px and the verdict is in view`, async () => {
    const page = await withUncertainty(viewport);
    const sizes = await chartTextPx(page);
    assert.equal(Object.keys(sizes).length, 4);
    for (const [chart, px] of Object.entries(sizes)) {
      assert.ok(px >= 11, `${chart}: its smallest text is ${px.toFixed(1)} px on screen`);
    }
    // The summary, each vehicle's verdicts, DP/W and P(GO), without scrolling.
    const summary = await page.locator("#summary table").boundingBox();
    assert.ok(summary.y + summary.height <= viewport.height, `the summary ends at ${summary.y + summary.height} px`);
    const rows = await page.locator("#summary tbody tr").evaluateAll((trs) => trs.map((tr) => [
      tr.querySelector("th").textContent,
      tr.querySelector("[data-summary='dp_per_weight']").textContent,
      tr.querySelector("[data-verdict='drawbar_pull']").textContent,
      tr.querySelector("[data-summary='p_go']").textContent,
    ]));
    assert.deepEqual(rows.map((r) => r.slice(0, 2)), [
      ["tracked", await cell(page, "dp_per_weight", 0)],
      ["wheeled", await cell(page, "dp_per_weight", 1)],
    ]);
    assert.ok(rows.every((r) => /: (GO|NO-GO)$/.test(r[2]) && / %$/.test(r[3])), JSON.stringify(rows));
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `the page is ${overflow} px wider than the window`);
    await page.close();
  });
}

test("on a phone the summary comes first and the page, uncertainty entered, fits the screen", async () => {
  const page = await withUncertainty({ width: 390, height: 844 });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 0, `the page is ${overflow} px wider than a 390 px screen`);
  const top = async (selector) => (await page.locator(selector).boundingBox()).y;
  assert.ok(await top("#summary") < await top("#form"), "the summary is below the form");
  const summary = await page.locator("#summary table").boundingBox();
  assert.ok(summary.y + summary.height <= 844, `the summary ends at ${summary.y + summary.height} px`);
  await page.close();
});

test("a chart opens full size and offers its SVG and CSV", async () => {
  const page = await open();
  const thumbnail = (await page.locator("#chart-dp-vs-slip img").boundingBox()).width;
  await page.locator("#chart-dp-vs-slip img").click();
  const dialog = page.locator("#chart-dialog");
  await dialog.waitFor({ state: "visible" });
  const full = (await page.locator("#chart-dialog-image").boundingBox()).width;
  assert.ok(full > thumbnail, `full size ${full} px, in the page ${thumbnail} px`);
  // The files are bdtm chart's for the same scenario.
  const dir = scratch("charts");
  bdtm(["chart", "dp-vs-slip", "--out", dir]);
  const [csv] = await Promise.all([page.waitForEvent("download"), page.locator("#chart-dialog-csv").click()]);
  assert.equal(csv.suggestedFilename(), "dp-vs-slip.csv");
  const csvFile = scratch("page-dp-vs-slip.csv");
  await csv.saveAs(csvFile);
  assert.equal(fs.readFileSync(csvFile, "utf8"), fs.readFileSync(path.join(dir, "dp-vs-slip.csv"), "utf8"));
  const [svg] = await Promise.all([page.waitForEvent("download"), page.locator("#chart-dialog-svg").click()]);
  assert.equal(svg.suggestedFilename(), "dp-vs-slip.svg");
  const svgFile = scratch("page-dp-vs-slip.svg");
  await svg.saveAs(svgFile);
  assert.equal(fs.readFileSync(svgFile, "utf8"), fs.readFileSync(path.join(dir, "dp-vs-slip.svg"), "utf8"));
  await page.keyboard.press("Escape");
  await dialog.waitFor({ state: "hidden" });
  await page.close();
});

test("a vehicle added and switched to a track is valid, and an error stays in view", async () => {
  const page = await open();
  await page.getByRole("button", { name: "Add vehicle" }).click();
  await settled(page);
  // The copy of the wheeled vehicle becomes a track: its own x (12 in, the rear of a wheeled
  // vehicle's side print) would be out of range on a track; it takes a track's running gear.
  await page.locator("[data-path='vehicle[2].kind']").selectOption("track");
  assert.equal(await settled(page), "ok");
  assert.equal(await page.locator("#problem").isHidden(), true);
  assert.equal(await page.locator("[data-path='vehicle[2].weight']").inputValue(), "900");
  await page.locator("[data-path='vehicle[2].kind']").selectOption("wheeled");
  assert.equal(await settled(page), "ok");
  // A bad value far down the form: the message at the bottom of the window names it, and its
  // button brings the field into view with the focus.
  await type(page, "vehicle[2].width", "-3");
  const problem = page.locator("#problem");
  assert.match(await problem.innerText(), /vehicle\[2\] \("vehicle 3"\)\.width = -3 is out of range/);
  const bar = await problem.boundingBox();
  assert.ok(bar.y >= 0 && bar.y + bar.height <= 800, `the message is at ${bar.y} px`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.getByRole("button", { name: "Show the field" }).click();
  assert.equal(await page.evaluate(() => document.activeElement.dataset.path), "vehicle[2].width");
  const field = await page.locator("[data-path='vehicle[2].width']").boundingBox();
  assert.ok(field.y >= 0 && field.y + field.height <= 800, `the field is at ${field.y} px`);
  await type(page, "vehicle[2].width", "4");
  assert.equal(await problem.isHidden(), true);
  await page.close();
});

test("the P(GO) panel names the command that reproduces it, its redraws and a suspect cv", async () => {
  const page = await open();
  await page.locator("[data-spread='cohesion']").selectOption("sd");
  await type(page, 'uncertainty."soil.cohesion"', "0.3");
  // An amount typed beside "exact" takes the input's usual kind: a cv for K1.
  await type(page, 'uncertainty."soil.k1"', "5");
  assert.equal(await page.locator("[data-spread='k1']").inputValue(), "cv");
  await page.locator("#risk td[data-p-go]").first().waitFor();
  const text = await page.locator("#risk").innerText();
  const command = text.match(/bdtm risk scenario\.toml --samples (\d+) --seed 1/);
  assert.ok(command, text);
  assert.match(text, /draws redrawn: soil\.cohesion outside its allowed range in \d+/);
  assert.match(text, /Warning: soil\.k1: a lognormal cv of 5 is a spread of 500 %/);
  const [download] = await Promise.all([
    page.waitForEvent("download"),
    page.getByRole("button", { name: "Download TOML" }).click(),
  ]);
  const file = scratch("scenario.toml");
  await download.saveAs(file);
  // The downloaded file names each number's unit.
  assert.match(fs.readFileSync(file, "utf8"), /^cohesion = 0\.2  # psi$/m);
  const shown = await page.locator("#risk td[data-p-go]").evaluateAll((cells) => cells.map((c) => Number(c.dataset.pGo)));
  const risk = JSON.parse(bdtm(["risk", file, "--samples", command[1], "--seed", "1", "--format", "json"]));
  assert.deepEqual(shown, risk.vehicles.map((v) => v.p_go));
  assert.ok(risk.redrawn_by["soil.cohesion"] > 0);
  await page.close();
});

test("the summary gives a verdict per wheel model and says where they disagree", async () => {
  const page = await open();
  await page.locator("#upload").setInputFiles(path.join(ROOT, "examples", "rover-lete-sand.toml"));
  await page.locator("#summary [data-disagree]").waitFor({ timeout: 30000 });
  await settled(page);
  // bdtm run's verdicts for the rover: GO on the flat print and Bekker's rigid wheel, NO-GO
  // with Janosi's thrust and by Wong and Reece's wheel.
  const verdict = JSON.parse(bdtm(["run", path.join(ROOT, "examples", "rover-lete-sand.toml"), "--format", "json"]))
    .vehicles[0].verdict;
  for (const model of ["drawbar_pull", "rigid_wheel", "rigid_wheel_janosi", "wong_reece"]) {
    const chip = await page.locator(`#summary [data-verdict="${model}"]`).innerText();
    assert.ok(chip.endsWith(`: ${verdict[model]}`), `${model}: ${chip}, bdtm run ${verdict[model]}`);
  }
  assert.match(await page.locator("#summary [data-disagree]").innerText(), /^rover: the wheel models disagree/);
  await page.close();
});

test("a screenshot of the page at 1280×800", async () => {
  const page = await open();
  await page.screenshot({ path: SCREENSHOT });
  assert.ok(fs.statSync(SCREENSHOT).size > 20000);
  await page.close();
  assert.deepEqual(consoleErrors.filter((e) => !e.includes("400 (Bad Request)")), []);
});
