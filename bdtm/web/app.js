// The BDTM calculator page. The page holds one scenario as the JSON tree of a scenario file
// (units, soil, operating, vehicle[], uncertainty) and asks the server for everything
// computed: the report, the charts, P(GO), unit conversions and the TOML text. No number is
// computed here, so that the page's numbers are the command line's.

// The wait after a change before the page asks for the new report: it gathers the events
// of one keystroke (input and change) and of a paste; each later keystroke asks again, and
// an answer to an older one is dropped (`state.sequence`), so the wait is kept short for the
// report and charts to follow the last keystroke within 200 ms.
const DEBOUNCE_MS = 20;

// The form's fields are the scenario file's keys as GET /api/schema lists them (each key's
// table, the vehicles it belongs to, what it holds, its unit in the page's system, its label),
// and its values those of the scenario: nothing here repeats the file format.

const CHARTS = [
  ["dpw-vs-k", "DP/W against kφ (paper Figure 5)"],
  ["tractive-force", "Tractive force along the contact (Figure 6)"],
  ["tractive-effort-vs-slip", "Tractive effort against slip (Figure 7)"],
  ["dp-vs-slip", "Drawbar pull against slip"],
];

const state = {
  tree: null,
  units: null,
  sequence: 0,
  timer: null,
  chartUrls: {},
  chartStems: {},
  forceVehicle: 0,
};

const $ = (selector) => document.querySelector(selector);

function element(tag, attributes = {}, children = []) {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) {
    if (value === false || value === undefined || value === null) continue;
    if (name === "text") node.textContent = value;
    else node.setAttribute(name, value === true ? "" : value);
  }
  for (const child of children) node.append(child);
  return node;
}

// The path of a field as the server names it: soil.kphi, vehicle[1].width,
// vehicle[1].wes.radius, uncertainty."soil.kphi".sd.
function idOf(path) {
  return "f-" + path.replace(/[^A-Za-z0-9_]+/g, "-");
}

async function api(path, body, contentType = "application/json") {
  const init = body === undefined
    ? { method: "GET" }
    : { method: "POST", body, headers: { "Content-Type": contentType } };
  const response = await fetch(path, init);
  const text = await response.text();
  let json = null;
  if ((response.headers.get("Content-Type") || "").startsWith("application/json")) {
    try { json = JSON.parse(text); } catch { json = null; }
  }
  return { ok: response.ok, status: response.status, text, json, headers: response.headers };
}

// The schema's keys of `table` (for a vehicle's and a WES table's, those of `kind`), the
// ones the form shows as fields: numbers, whole numbers, choices and flags.
function schemaFields(table, kind) {
  return state.schema.filter((k) => k.table === table && (!kind || k.kinds.includes(kind)) &&
    ["number", "whole", "choice", "flag"].includes(k.holds));
}

function schemaKey(table, name) {
  return state.schema.find((k) => k.table === table && k.name === name);
}

// What field() draws for a schema key: a list of choices, a check box or a text box.
function fieldKind(key) {
  return key.holds === "choice" ? key.choices : key.holds === "flag" ? "boolean" : "number";
}

function unitOf(key) {
  return key.unit && key.unit !== "-" ? key.unit : "";
}

// The spread an amount typed beside "exact" takes: the one usual for the input (a cv for the
// positive moduli and slip coefficients), as the schema says.
function usualSpread(name) {
  return schemaKey("soil", name)?.uncertain || "sd";
}

// --- The form -----------------------------------------------------------------------------

// A number as a field shows it: at most 7 significant digits (a conversion to SI gives
// 4826.3301052 Pa for 0.7 psi), trailing zeros dropped. The tree keeps the exact value, which
// is what is sent until the field is edited, so that the page's numbers stay the command
// line's.
function numberText(value) {
  if (value === undefined || value === null) return "";
  if (typeof value !== "number" || !Number.isFinite(value)) return String(value);
  return String(Number(value.toPrecision(7)));
}

function field(path, label, value, kind, unit) {
  const id = idOf(path);
  const wrapper = element("div", { class: "field" });
  let input;
  if (Array.isArray(kind)) {
    input = element("select", { id, "data-path": path, "data-kind": "choice" });
    input.append(element("option", { value: "", text: "(default)" }));
    for (const option of kind) input.append(element("option", { value: option, text: option }));
    input.value = value ?? "";
  } else if (kind === "boolean") {
    input = element("input", { id, type: "checkbox", "data-path": path, "data-kind": "boolean" });
    input.checked = value === true;
  } else if (kind === "text") {
    input = element("input", { id, type: "text", "data-path": path, "data-kind": "text" });
    input.value = value ?? "";
  } else {
    input = element("input", {
      id, type: "text", inputmode: "decimal", "data-path": path, "data-kind": "number",
      size: 10,
    });
    input.value = numberText(value);
  }
  const text = unit ? `${label} (${unit})` : label;
  wrapper.append(element("label", { for: id, text }), input);
  wrapper.append(element("span", { class: "error", "data-error-for": path, role: "alert" }));
  return wrapper;
}

function uncertaintyOf(key) {
  const table = state.tree.uncertainty || {};
  return table[`soil.${key}`];
}

// The kind of spread the page edits for an [uncertainty] entry: "sd" (normal), "cv"
// (lognormal), "kept" for another distribution from a file (shown, kept as it is), "" none.
function spreadKind(entry) {
  if (!entry) return "";
  if (entry.dist === "lognormal" && entry.cv !== undefined) return "cv";
  if (entry.dist === "normal" && entry.sd !== undefined) return "sd";
  return "kept";
}

// An [uncertainty] entry in words: "lognormal, cv 0.25", "uniform 28 to 32".
function describeSpread(entry) {
  const spread = ["sd", "cv"].filter((k) => entry[k] !== undefined).map((k) => `${k} ${numberText(entry[k])}`);
  const range = ["low", "mode", "high"].filter((k) => entry[k] !== undefined).map((k) => `${k} ${numberText(entry[k])}`);
  return [entry.dist, ...spread, ...range].join(" ");
}

function spreadControls(key) {
  const path = `uncertainty."soil.${key}"`;
  const entry = uncertaintyOf(key);
  const kind = spreadKind(entry);
  const wrap = element("div", { class: "spread" });
  const select = element("select", {
    id: idOf(path) + "-dist", "data-spread": key, "aria-label": `Uncertainty of soil ${key}: kind`,
  });
  select.append(
    element("option", { value: "", text: "exact" }),
    element("option", { value: "sd", text: "± sd" }),
    element("option", { value: "cv", text: "cv" }),
  );
  // A distribution the page has no control for (uniform, triangular, a normal given by cv)
  // stays as the file gives it and is named here, until another kind is chosen.
  if (kind === "kept") {
    select.append(element("option", { value: "kept", text: describeSpread(entry) }));
    select.title = describeSpread(entry);
  }
  select.value = kind;
  const amount = element("input", {
    id: idOf(path), type: "text", inputmode: "decimal", size: 6, "data-spread-value": key,
    "data-path": path, "aria-label": `Uncertainty of soil ${key}: amount`,
  });
  amount.value = kind === "cv" ? numberText(entry.cv) : kind === "sd" ? numberText(entry.sd) : "";
  amount.disabled = kind === "kept";
  amount.placeholder = kind === "" ? usualSpread(key) : "";
  wrap.append(select, amount,
    element("span", { class: "error", "data-error-for": path, role: "alert" }));
  return wrap;
}

function renderForm() {
  const tree = state.tree;
  document.getElementById(`units-${tree.units === "si" ? "si" : "imperial"}`).checked = true;
  const soil = tree.soil || {};
  $("#catalogue").value = soil.catalogue || "";
  const soilFields = $("#soil-fields");
  soilFields.replaceChildren();
  for (const key of schemaFields("soil")) {
    const row = field(`soil.${key.name}`, key.label, soil[key.name], "number", unitOf(key));
    row.title = key.doc;
    if (key.uncertain) {
      row.classList.add("uncertain");
      row.append(spreadControls(key.name));
    }
    soilFields.append(row);
  }
  const operating = tree.operating || {};
  const operatingFields = $("#operating-fields");
  operatingFields.replaceChildren();
  for (const key of schemaFields("operating")) {
    const row = field(`operating.${key.name}`, key.label, operating[key.name], fieldKind(key), unitOf(key));
    row.title = key.doc;
    operatingFields.append(row);
  }
  const vehicles = $("#vehicles");
  vehicles.replaceChildren();
  (tree.vehicle || []).forEach((vehicle, i) => vehicles.append(vehicleFieldset(vehicle, i)));
  const names = (tree.vehicle || []).map((v) => v.name);
  state.forceVehicle = Math.min(state.forceVehicle, Math.max(0, names.length - 1));
}

function vehicleFieldset(vehicle, i) {
  const kind = vehicle.kind === "wheeled" ? "wheeled" : "track";
  const base = `vehicle[${i}]`;
  const set = element("fieldset", { class: "vehicle", "data-vehicle": i });
  set.append(element("legend", { text: `Vehicle ${i + 1}: ${vehicle.name ?? ""}` }));
  const [nameKey, kindKey, wesKey] = ["name", "kind", "wes"].map((k) => schemaKey("vehicle", k));
  set.append(field(`${base}.name`, nameKey.label, vehicle.name, "text"));
  set.append(field(`${base}.kind`, kindKey.label, vehicle.kind, kindKey.choices));
  for (const key of schemaFields("vehicle", kind).filter((k) => k.name !== "kind")) {
    const row = field(`${base}.${key.name}`, key.label, vehicle[key.name], fieldKind(key), unitOf(key));
    row.title = key.doc;
    set.append(row);
  }
  const wesId = idOf(`${base}.wes`) + "-on";
  const wesToggle = element("div", { class: "field" });
  const box = element("input", { id: wesId, type: "checkbox", "data-wes": i });
  box.checked = vehicle.wes !== undefined;
  wesToggle.append(element("label", { for: wesId, text: wesKey.label }), box);
  wesToggle.append(element("span", { class: "error", "data-error-for": `${base}.wes`, role: "alert" }));
  set.append(wesToggle);
  if (vehicle.wes) {
    for (const key of schemaFields("wes", kind)) {
      const row = field(`${base}.wes.${key.name}`, key.label, vehicle.wes[key.name], fieldKind(key), unitOf(key));
      row.title = key.doc;
      set.append(row);
    }
  }
  const remove = element("button", {
    type: "button", "data-remove": i, text: "Remove vehicle",
    "aria-label": `Remove vehicle ${vehicle.name ?? i + 1}`,
  });
  remove.disabled = (state.tree.vehicle || []).length <= 1;
  set.append(remove, element("span", { class: "error", "data-error-for": base, role: "alert" }));
  return set;
}

// Paths into the tree: `vehicle[1].wes.radius` → ["vehicle", 1, "wes", "radius"].
function segments(path) {
  const quoted = path.match(/^uncertainty\."([^"]+)"(?:\.(.+))?$/);
  if (quoted) return ["uncertainty", quoted[1], ...(quoted[2] ? [quoted[2]] : [])];
  return path.split(".").flatMap((part) => {
    const m = part.match(/^(.+)\[(\d+)\]$/);
    return m ? [m[1], Number(m[2])] : [part];
  });
}

function setPath(tree, path, value) {
  const parts = segments(path);
  let node = tree;
  for (const part of parts.slice(0, -1)) {
    if (node[part] === undefined) node[part] = {};
    node = node[part];
  }
  const last = parts[parts.length - 1];
  if (value === undefined) delete node[last];
  else node[last] = value;
}

function valueOf(input) {
  switch (input.dataset.kind) {
    case "boolean": return input.checked ? true : undefined;
    case "choice": return input.value === "" ? undefined : input.value;
    case "text": return input.value;
    default: {
      const text = input.value.trim();
      if (text === "") return undefined;
      const number = Number(text);
      // Text that is not a number goes to the server as it is, which names the field.
      return Number.isFinite(number) ? number : text;
    }
  }
}

function onInput(event) {
  const input = event.target;
  if (input.dataset.spread !== undefined || input.dataset.spreadValue !== undefined) {
    setSpread(input.dataset.spread ?? input.dataset.spreadValue);
  } else if (input.dataset.path && input.id !== "catalogue") {
    setPath(state.tree, input.dataset.path, valueOf(input));
    if (input.dataset.path.endsWith(".name")) {
      const set = input.closest("fieldset");
      const i = Number(set.dataset.vehicle);
      set.querySelector("legend").textContent = `Vehicle ${i + 1}: ${input.value}`;
      set.querySelector("[data-remove]").setAttribute("aria-label", `Remove vehicle ${input.value}`);
    }
  } else {
    return;
  }
  schedule();
}

function setSpread(key) {
  const select = document.querySelector(`[data-spread="${key}"]`);
  const amount = document.querySelector(`[data-spread-value="${key}"]`);
  if (select.value === "" && amount.value.trim() !== "") {
    select.value = usualSpread(key);
  }
  amount.disabled = select.value === "kept";
  amount.placeholder = select.value === "" ? usualSpread(key) : "";
  if (select.value === "kept") return;
  const table = state.tree.uncertainty || {};
  const name = `soil.${key}`;
  const text = amount.value.trim();
  if (select.value === "" || text === "") {
    delete table[name];
  } else {
    const number = Number(text);
    const value = Number.isFinite(number) ? number : text;
    table[name] = select.value === "cv" ? { dist: "lognormal", cv: value } : { dist: "normal", sd: value };
  }
  if (Object.keys(table).length) state.tree.uncertainty = table;
  else delete state.tree.uncertainty;
}

async function onChange(event) {
  const input = event.target;
  if (input.id === "catalogue") {
    await chooseSoil(input.value);
  } else if (input.dataset.path && input.dataset.path.endsWith(".kind")) {
    changeKind(Number(input.closest("fieldset").dataset.vehicle), input.value);
  } else if (input.dataset.wes !== undefined) {
    const i = Number(input.dataset.wes);
    const vehicle = state.tree.vehicle[i];
    if (input.checked) vehicle.wes = structuredClone(kindModel(vehicle.kind === "wheeled" ? "wheeled" : "track").wes);
    else delete vehicle.wes;
    renderForm();
    schedule();
  } else if (input.name === "units") {
    await convertTo(input.value);
  } else if (input.id === "upload") {
    await upload(input.files[0]);
    input.value = "";
  } else if (input.dataset.forceVehicle !== undefined) {
    state.forceVehicle = Number(input.value);
    drawChart("tractive-force", state.sequence);
  }
}

// A vehicle switched to another kind takes that kind's running gear from the default
// scenario (the spreadsheet's tracked or wheeled vehicle, in the page's units), keeping its
// name, weight and internal resistance: a wheeled vehicle's own x or print length means
// something else on a track and is often out of its range there.
function changeKind(i, kind) {
  const vehicle = state.tree.vehicle[i];
  const model = kindModel(kind);
  const hadWes = vehicle.wes !== undefined;
  const kept = { name: vehicle.name, weight: vehicle.weight, internal_resistance: vehicle.internal_resistance };
  for (const key of Object.keys(vehicle)) delete vehicle[key];
  Object.assign(vehicle, structuredClone(model), Object.fromEntries(
    Object.entries(kept).filter(([, value]) => value !== undefined)));
  vehicle.kind = kind;
  if (!hadWes) delete vehicle.wes;
  renderForm();
  schedule();
}

// The default scenario's vehicle of `kind` in the page's unit system.
function kindModel(kind) {
  const models = state.tree.units === "si" ? state.models.si : state.models.imperial;
  return models[kind];
}

async function chooseSoil(name) {
  document.body.dataset.state = "pending";
  const soil = state.tree.soil || {};
  if (name === "") {
    delete soil.catalogue;
    state.tree.soil = soil;
    schedule();
    return;
  }
  // The entry's values replace the soil's; what the catalogue does not hold stays.
  for (const key of ["cohesion", "friction_angle_deg", "kc", "kphi", "n", "shear_modulus_k"]) {
    delete soil[key];
  }
  soil.catalogue = name;
  state.tree.soil = soil;
  const reply = await api("/api/scenario?expand=true", JSON.stringify(state.tree));
  if (!reply.ok) return showErrors(reply);
  state.tree = reply.json;
  renderForm();
  schedule();
}

async function convertTo(units) {
  if (state.tree.units === units) return;
  document.body.dataset.state = "pending";
  const reply = await api(`/api/scenario?units=${units}`, JSON.stringify(state.tree));
  if (!reply.ok) {
    renderForm();
    return showErrors(reply);
  }
  state.tree = reply.json;
  await loadUnits();
  renderForm();
  schedule();
}

async function upload(file) {
  if (!file) return;
  document.body.dataset.state = "pending";
  const text = await file.text();
  const type = file.name.toLowerCase().endsWith(".json") ? "application/json" : "application/toml";
  const reply = await api("/api/scenario?expand=true", text, type);
  if (!reply.ok) {
    document.body.dataset.state = "error";
    return showErrors(reply, `${file.name}: `);
  }
  state.tree = reply.json;
  await loadUnits();
  renderForm();
  schedule();
}

async function download() {
  const reply = await api("/api/scenario?format=toml", JSON.stringify(state.tree));
  if (!reply.ok) return showErrors(reply);
  save(reply.text, "application/toml", "scenario.toml");
}

function addVehicle() {
  const list = state.tree.vehicle || [];
  const last = list[list.length - 1];
  const copy = last ? structuredClone(last) : { kind: "track", weight: 900, width: 3, length: 25, count: 2 };
  const names = new Set(list.map((v) => v.name));
  let k = list.length + 1;
  while (names.has(`vehicle ${k}`)) k += 1;
  copy.name = `vehicle ${k}`;
  list.push(copy);
  state.tree.vehicle = list;
  renderForm();
  schedule();
}

function removeVehicle(i) {
  state.tree.vehicle.splice(i, 1);
  renderForm();
  schedule();
}

// --- Evaluation ---------------------------------------------------------------------------

// The page's state for a reader (and the browser tests): `pending` while a change waits for
// its evaluation, `busy` while it runs, then `ok` or `error`; `data-redraw-ms` is the time
// from the last change to the new report in the page and the new charts decoded.
function schedule() {
  clearTimeout(state.timer);
  // An evaluation still under way is of an older scenario: its answer is dropped.
  state.sequence += 1;
  state.changed = performance.now();
  document.body.dataset.state = "pending";
  state.timer = setTimeout(update, DEBOUNCE_MS);
}

function clearErrors() {
  for (const node of document.querySelectorAll(".error[data-error-for]")) node.textContent = "";
  for (const node of document.querySelectorAll("[aria-invalid]")) node.removeAttribute("aria-invalid");
  const general = $("#general-error");
  general.hidden = true;
  general.textContent = "";
}

// Shows an error beside the field it names (the longest field path that is a prefix of it),
// or above the form.
function showErrors(reply, prefix = "") {
  const error = reply.json || { error: reply.text, field: "(file)" };
  const target = error.field || "";
  let best = null;
  for (const node of document.querySelectorAll(".error[data-error-for]")) {
    const path = node.dataset.errorFor;
    if ((target === path || target.startsWith(path + ".") || target.startsWith(path + "[")) &&
        (!best || path.length > best.dataset.errorFor.length)) {
      best = node;
    }
  }
  if (best) {
    best.textContent = error.error;
    const input = document.querySelector(`[data-path='${best.dataset.errorFor}']`);
    if (input) input.setAttribute("aria-invalid", "true");
  } else {
    const general = $("#general-error");
    general.textContent = prefix + error.error;
    general.hidden = false;
  }
  return error;
}

function evaluationTree() {
  const tree = structuredClone(state.tree);
  delete tree.uncertainty;
  return tree;
}

async function update() {
  const sequence = ++state.sequence;
  document.body.dataset.state = "busy";
  const body = JSON.stringify(evaluationTree());
  // The charts are asked for with the report: a scenario the report refuses, they refuse
  // too, and their errors are then not shown.
  const charts = CHARTS.map(([kind]) => fetchChart(kind, body));
  const reply = await api("/api/evaluate?format=html", body);
  if (sequence !== state.sequence) return;
  clearErrors();
  if (!reply.ok) {
    showProblem(showErrors(reply));
    $("#report").classList.add("stale");
    $("#summary").classList.add("stale");
    $("#status").textContent = "Not evaluated: see the error beside the field. The report shown is the last good one.";
    document.body.dataset.state = "error";
    return;
  }
  $("#report").innerHTML = reply.text;
  $("#report").classList.remove("stale");
  renderSummary();
  $("#status").textContent = "";
  saveInUrl();
  await Promise.all([
    ...CHARTS.map(([kind], k) => showChart(kind, charts[k], sequence)),
    runRisk(sequence),
  ]);
  if (sequence !== state.sequence) return;
  if (state.changed !== undefined) {
    document.body.dataset.redrawMs = (performance.now() - state.changed).toFixed(1);
  }
  const failed = document.querySelector("#risk.stale") !== null;
  if (!failed) showProblem(null);
  document.body.dataset.state = failed ? "error" : "ok";
}

// The message at the bottom of the window while the scenario has an error (`null`: none),
// with a button that brings its field into view: the field may be far down the form.
function showProblem(error) {
  const bar = $("#problem");
  if (!error) {
    bar.hidden = true;
    return;
  }
  // The server's messages name their field (and a vehicle by its name as well as its index).
  $("#problem-text").textContent = `Not evaluated: ${error.error}`;
  $("#problem-go").hidden = !problemTarget();
  bar.hidden = false;
}

// The input an error names, or its message when it names no input.
function problemTarget() {
  const input = document.querySelector("[aria-invalid='true']");
  if (input) return input;
  return [...document.querySelectorAll(".error[data-error-for]")].find((n) => n.textContent) ||
    (!$("#general-error").hidden ? $("#general-error") : null);
}

function goToProblem() {
  const target = problemTarget();
  if (!target) return;
  target.scrollIntoView({ block: "center" });
  if (typeof target.focus === "function") target.focus({ preventScroll: true });
}

// The verdict summary above the report: per vehicle its DP/W, every verdict the report gives
// (each labelled by its row), and P(GO) when uncertainty is given (filled in by runRisk). The
// values are read from the report the server rendered: nothing is computed here.
function renderSummary() {
  const report = $("#report");
  const names = [...report.querySelectorAll("table.report thead th")].slice(2).map((th) => th.textContent);
  const table = element("table", { class: "summary" });
  const head = ["Vehicle", "DP/W", "Verdicts", ...(state.tree.uncertainty ? ["P(GO)"] : [])];
  table.append(element("thead", {}, [element("tr", {}, head.map((t) => element("th", { scope: "col", text: t })))]));
  const body = element("tbody");
  names.forEach((name, i) => body.append(summaryRow(report, name, i)));
  table.append(body);
  const summary = $("#summary");
  summary.replaceChildren(table);
  summary.classList.remove("stale");
  // The drawbar-pull verdicts of the flat print and the wheel models, GO for one and NO-GO
  // for another: the report's warning says by how much and which model to trust.
  const pulls = ["drawbar_pull", "rigid_wheel", "rigid_wheel_janosi", "wong_reece"];
  const split = [...table.querySelectorAll("tbody tr")].filter((tr) => new Set(pulls
    .map((v) => tr.querySelector(`[data-verdict="${v}"]`)?.textContent.endsWith("NO-GO"))
    .filter((nogo) => nogo !== undefined)).size > 1);
  for (const tr of split) {
    const name = tr.querySelector("th").textContent;
    summary.append(element("p", {
      class: "disagree", "data-disagree": name,
      text: `${name}: the wheel models disagree; the warning under the report says by how much and which to trust.`,
    }));
  }
}

function summaryRow(report, name, i) {
  const row = element("tr", { "data-vehicle": i });
  row.append(element("th", { scope: "row", text: name }));
  const dpw = report.querySelector(`tr[data-row="dp_per_weight"] td[data-vehicle="${i}"]`);
  row.append(element("td", { class: "number", "data-summary": "dp_per_weight", text: dpw ? dpw.textContent : "-" }));
  const chips = element("div", { class: "chips" });
  for (const tr of report.querySelectorAll('tr[data-row^="verdict."]')) {
    const cell = tr.querySelector(`td[data-vehicle="${i}"]`);
    if (!cell || !["GO", "NO-GO"].includes(cell.textContent.trim())) continue;
    const label = tr.querySelector("th").textContent;
    chips.append(element("span", {
      class: `chip ${cell.className}`, "data-verdict": tr.dataset.row.slice(8),
      text: `${label}: ${cell.textContent}`,
    }));
  }
  row.append(element("td", {}, [chips]));
  if (state.tree.uncertainty) row.append(element("td", { class: "number", "data-summary": "p_go", text: "…" }));
  return row;
}

function fetchChart(kind, body, format = "svg") {
  const query = [
    ...(kind === "tractive-force" ? [`index=${state.forceVehicle}`] : []),
    ...(format === "svg" ? [] : [`format=${format}`]),
  ];
  return api(`/api/chart/${kind}${query.length ? "?" + query.join("&") : ""}`, body);
}

async function drawChart(kind, sequence) {
  await showChart(kind, fetchChart(kind, JSON.stringify(evaluationTree())), sequence);
}

// Shows a chart once its SVG has come and been decoded.
async function showChart(kind, pending, sequence) {
  const reply = await pending;
  if (sequence !== state.sequence) return;
  const figure = document.getElementById(`chart-${kind}`);
  const message = figure.querySelector(".chart-error");
  if (!reply.ok) {
    message.textContent = (reply.json && reply.json.error) || reply.text;
    return;
  }
  message.textContent = "";
  const blob = new Blob([reply.text], { type: "image/svg+xml" });
  if (state.chartUrls[kind]) URL.revokeObjectURL(state.chartUrls[kind]);
  state.chartUrls[kind] = URL.createObjectURL(blob);
  state.chartStems[kind] = reply.headers.get("X-Chart-Stem") || kind;
  const link = figure.querySelector("[data-svg]");
  link.href = state.chartUrls[kind];
  link.download = chartFileName(kind, "svg");
  const image = figure.querySelector("img");
  image.src = state.chartUrls[kind];
  // Decoded, so ready for the next paint (a page in the background is not painted, so this
  // waits for no frame).
  // (At most a second: a decoding that never ends must not hold the page's state.)
  await Promise.race([
    image.decode().catch(() => { /* A newer chart replaced this one. */ }),
    new Promise((resolve) => setTimeout(resolve, 1000)),
  ]);
  if (kind === "tractive-force") {
    const select = figure.querySelector("select");
    const names = (state.tree.vehicle || []).map((v) => v.name);
    select.replaceChildren(...names.map((name, i) => element("option", { value: i, text: name })));
    select.value = String(state.forceVehicle);
  }
}

// A probability as a percentage with one decimal, and more where that would round a
// probability that is not 1 up to 100 % (or one that is not 0 down to 0 %): 0.99996 is
// 99.996 %, never 100 %.
function percent(p) {
  if (p === null || p === undefined) return "-";
  if (p === 0 || p === 1) return `${100 * p} %`;
  for (let decimals = 1; decimals < 6; decimals += 1) {
    const text = (100 * p).toFixed(decimals);
    if (Number(text) !== 100 && Number(text) !== 0) return `${text} %`;
  }
  return p > 0.5 ? "> 99.999 %" : "< 0.001 %";
}

// A Sobol index as the table shows it: an estimate is a share in [0, 1], and sampling noise
// beyond it is shown at the bound (as bdtm risk does; the JSON keeps the estimate).
function share(index) {
  return Math.min(1, Math.max(0, index)).toFixed(2);
}

async function runRisk(sequence) {
  const panel = $("#risk");
  if (!state.tree.uncertainty) {
    panel.replaceChildren(element("p", {
      class: "hint",
      text: "Give a spread beside one or more soil values to see the probability of GO and the inputs that drive it.",
    }));
    return;
  }
  // Without a sample count, the server takes the most it answers quickly.
  const query = [["samples", $("#risk-samples").value.trim()], ["seed", $("#risk-seed").value.trim()]]
    .filter(([, value]) => value !== "")
    .map(([name, value]) => `${name}=${encodeURIComponent(value)}`)
    .join("&");
  const reply = await api(`/api/risk${query ? "?" + query : ""}`, JSON.stringify(state.tree));
  if (sequence !== state.sequence) return;
  if (!reply.ok) {
    showErrors(reply);
    panel.classList.add("stale");
    return;
  }
  panel.classList.remove("stale");
  const risk = reply.json;
  const table = element("table", { class: "risk" });
  const head = element("tr");
  for (const title of ["Vehicle", "P(GO)", "95 % interval", "P(CI > VCI1)", "P(CI > VCI50)", "DP/W 5 %", "DP/W 50 %", "DP/W 95 %", "Measure next (total Sobol index)"]) {
    head.append(element("th", { scope: "col", text: title }));
  }
  table.append(element("thead", {}, [head]));
  const body = element("tbody");
  for (const vehicle of risk.vehicles) {
    const row = element("tr", { "data-vehicle": vehicle.name });
    const q = vehicle.quantiles.dp_per_weight;
    const sobol = Object.entries(vehicle.sobol || {}).sort((a, b) => b[1].total - a[1].total);
    const drivers = sobol.slice(0, 3).map(([name, s]) => `${name} ${share(s.total)}`).join(", ");
    const go = vehicle.p_go;
    const cells = [
      vehicle.name, percent(go),
      `${percent(vehicle.p_go_interval[0])} – ${percent(vehicle.p_go_interval[1])}`,
      percent(vehicle.p_vci1), percent(vehicle.p_vci50),
      q["5"].toPrecision(4), q["50"].toPrecision(4), q["95"].toPrecision(4), drivers || "-",
    ];
    cells.forEach((text, k) => {
      const cell = element(k === 0 ? "th" : "td", { text });
      if (k === 0) cell.setAttribute("scope", "row");
      if (k === 1) cell.className = pGoClass(go);
      if (k === 1) cell.dataset.pGo = String(go);
      row.append(cell);
    });
    body.append(row);
  }
  table.append(body);
  const wrap = element("div", { class: "table-wrap" }, [table]);
  panel.replaceChildren(
    element("p", { text: riskLine(risk) }),
    riskCommand(risk),
    ...riskWarnings(risk),
    uncertainInputs(),
    wrap,
  );
  risk.vehicles.forEach((vehicle, i) => {
    const cell = document.querySelector(`#summary tr[data-vehicle="${i}"] [data-summary="p_go"]`);
    if (!cell) return;
    cell.textContent = percent(vehicle.p_go);
    cell.className = `number ${pGoClass(vehicle.p_go)}`;
  });
}

// How a P(GO) is coloured, in the risk table and the summary alike: GO from 0.9 (the
// README's reading of risk-p-go), marginal from 0.5, NO-GO below.
function pGoClass(p) {
  return p >= 0.9 ? "go" : p >= 0.5 ? "marginal" : "nogo";
}

// The run in words: its samples, seed and draws redrawn, and why they were redrawn.
function riskLine(risk) {
  const redrawn = Object.entries(risk.redrawn_by || {}).filter(([, count]) => count > 0);
  const why = redrawn.length
    ? `: ${redrawn.map(([input, count]) => `${input} outside its allowed range in ${count}`).join(", ")} (a draw outside is drawn again)`
    : "";
  return `${risk.samples} samples, seed ${risk.seed}; ${risk.redrawn} draw${risk.redrawn === 1 ? "" : "s"} redrawn${why}.`;
}

// The command that gives these numbers: the server takes as many samples as it answers
// quickly (fewer than bdtm risk's default), so the count is named.
function riskCommand(risk) {
  return element("p", { class: "command" }, [
    "The same numbers from the command line, with the downloaded TOML: ",
    element("code", { text: `bdtm risk scenario.toml --samples ${risk.samples} --seed ${risk.seed}` }),
    ". More samples narrow the intervals.",
  ]);
}

function riskWarnings(risk) {
  const warnings = risk.warnings || [];
  if (!warnings.length) return [];
  return [element("ul", { class: "warnings" }, warnings.map((w) => element("li", { text: `Warning: ${w}` })))];
}

// Every input the analysis draws, with its distribution, and the correlations: the ones
// without a control on this page (a vehicle's or the operating point's, from a file) too.
function uncertainInputs() {
  const table = state.tree.uncertainty || {};
  const list = element("ul", { class: "uncertain", "aria-label": "Uncertain inputs" });
  for (const [name, entry] of Object.entries(table)) {
    if (name === "correlation" || typeof entry !== "object") continue;
    const controlled = name.startsWith("soil.") && Boolean(schemaKey("soil", name.slice(5))?.uncertain);
    const text = `${name}: ${describeSpread(entry)}${controlled ? "" : " (from the file: edit it there)"}`;
    list.append(element("li", { "data-uncertain": name, text }));
  }
  for (const [a, b, rho] of Array.isArray(table.correlation) ? table.correlation : []) {
    list.append(element("li", { "data-correlation": `${a},${b}`, text: `correlation of ${a} and ${b}: ${rho}` }));
  }
  return list;
}

// --- The scenario in the URL ----------------------------------------------------------------

function encode(tree) {
  const bytes = new TextEncoder().encode(JSON.stringify(tree));
  let text = "";
  for (const b of bytes) text += String.fromCharCode(b);
  return btoa(text).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

function decode(text) {
  const base64 = text.replace(/-/g, "+").replace(/_/g, "/");
  const binary = atob(base64 + "===".slice((base64.length + 3) % 4));
  const bytes = Uint8Array.from(binary, (c) => c.charCodeAt(0));
  return JSON.parse(new TextDecoder().decode(bytes));
}

function saveInUrl() {
  history.replaceState(null, "", `#s=${encode(state.tree)}`);
}

function fromUrl() {
  const match = location.hash.match(/^#s=([A-Za-z0-9_-]+)$/);
  if (!match) return null;
  try {
    const tree = decode(match[1]);
    return tree && typeof tree === "object" && !Array.isArray(tree) ? tree : null;
  } catch {
    return null;
  }
}

// --- Start ----------------------------------------------------------------------------------

// The schema in the scenario's unit system: the form's fields and their units.
async function loadUnits() {
  const system = state.tree.units === "si" ? "si" : "imperial";
  const reply = await api(`/api/schema?system=${system}`);
  state.schema = reply.json;
}

// The default scenario's tracked and wheeled vehicles in both unit systems: what a vehicle
// switched to another kind, or given WES data, starts from.
async function loadModels(defaults) {
  const byKind = (tree) => Object.fromEntries(
    (tree.vehicle || []).map((v) => [v.kind === "wheeled" ? "wheeled" : "track", v]));
  const models = {};
  for (const system of ["imperial", "si"]) {
    const reply = await api(`/api/scenario?units=${system}`, JSON.stringify(defaults));
    models[system] = byKind(reply.json || defaults);
  }
  state.models = models;
}

function buildCharts() {
  const charts = $("#charts");
  for (const [kind, title] of CHARTS) {
    const figure = element("figure", { id: `chart-${kind}`, class: "chart" });
    const caption = element("figcaption", {}, [element("span", { text: title })]);
    if (kind === "tractive-force") {
      const id = "force-vehicle";
      const select = element("select", { id, "data-force-vehicle": "" });
      caption.append(element("span", {}, [element("label", { for: id, text: "for " }), select]));
    }
    caption.append(element("span", { class: "downloads" }, [
      element("a", { class: "button", "data-svg": kind, download: `${kind}.svg`, text: "SVG" }),
      element("button", { type: "button", "data-csv": kind, text: "CSV" }),
    ]));
    const image = element("img", { alt: title, "data-open": kind, tabindex: 0, role: "button",
      "aria-label": `${title}: open full size` });
    figure.append(caption, image, element("p", { class: "chart-error", role: "alert" }));
    charts.append(figure);
  }
  charts.addEventListener("click", (event) => {
    const open = event.target.closest("[data-open]");
    if (open) openChart(open.dataset.open);
    const csv = event.target.closest("[data-csv]");
    if (csv) downloadCsv(csv.dataset.csv);
  });
  charts.addEventListener("keydown", (event) => {
    const open = event.target.closest("[data-open]");
    if (open && (event.key === "Enter" || event.key === " ")) {
      event.preventDefault();
      openChart(open.dataset.open);
    }
  });
  const dialog = $("#chart-dialog");
  $("#chart-dialog-close").addEventListener("click", () => dialog.close());
  dialog.addEventListener("click", (event) => { if (event.target === dialog) dialog.close(); });
  $("#chart-dialog-csv").addEventListener("click", () => downloadCsv(dialog.dataset.kind));
}

// The chart `kind` full size, with its SVG and CSV.
function openChart(kind) {
  if (!state.chartUrls[kind]) return;
  const dialog = $("#chart-dialog");
  const title = CHARTS.find(([k]) => k === kind)[1];
  dialog.dataset.kind = kind;
  $("#chart-dialog-title").textContent = title;
  $("#chart-dialog-image").src = state.chartUrls[kind];
  $("#chart-dialog-image").alt = title;
  const svg = $("#chart-dialog-svg");
  svg.href = state.chartUrls[kind];
  svg.download = chartFileName(kind, "svg");
  dialog.showModal();
}

// The file name of a chart's download: the stem `bdtm chart` gives it.
function chartFileName(kind, extension) {
  return `${state.chartStems[kind] || kind}.${extension}`;
}

// The CSV of the chart's points, asked for when wanted (the page shows only the SVG).
async function downloadCsv(kind) {
  const reply = await fetchChart(kind, JSON.stringify(evaluationTree()), "csv");
  if (!reply.ok) return showErrors(reply);
  save(reply.text, "text/csv", chartFileName(kind, "csv"));
}

function save(text, type, name) {
  const blob = new Blob([text], { type });
  const link = element("a", { href: URL.createObjectURL(blob), download: name });
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(link.href), 10000);
}

async function start() {
  buildCharts();
  const soils = await api("/api/soils");
  for (const soil of soils.json || []) {
    $("#catalogue").append(element("option", { value: soil.name, text: `${soil.name}: ${soil.description}` }));
  }
  const defaults = (await api("/api/default")).json;
  await loadModels(defaults);
  state.tree = fromUrl() || defaults;
  await loadUnits();
  renderForm();
  const form = $("#form");
  form.addEventListener("input", onInput);
  form.addEventListener("change", onChange);
  form.addEventListener("click", (event) => {
    const remove = event.target.closest("[data-remove]");
    if (remove) removeVehicle(Number(remove.dataset.remove));
  });
  form.addEventListener("submit", (event) => event.preventDefault());
  $("#units").addEventListener("change", onChange);
  $("#upload").addEventListener("change", onChange);
  $("#charts").addEventListener("change", onChange);
  $("#add-vehicle").addEventListener("click", addVehicle);
  $("#problem-go").addEventListener("click", goToProblem);
  $("#download").addEventListener("click", download);
  $("#share").addEventListener("click", async () => {
    saveInUrl();
    try {
      await navigator.clipboard.writeText(location.href);
      $("#status").textContent = "Link copied: it opens this scenario.";
    } catch {
      $("#status").textContent = "The address bar holds the link to this scenario.";
    }
  });
  for (const id of ["#risk-samples", "#risk-seed"]) $(id).addEventListener("input", schedule);
  await update();
}

start();
