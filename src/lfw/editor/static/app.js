/* lfw setup: the flare editor page. Plain JS, no build step, no network but this server.
 *
 * State: S.spec is the spec as canonical JSON (what `lfw gen --lf_params` reads);
 * a missing key means the default from the property table (/api/schema).
 * Every edit updates S.spec, records history and asks for a preview; only one
 * preview request is in flight, and only the latest pending state is sent next.
 */
"use strict";

const $ = (id) => document.getElementById(id);
const S = {
  schema: null, server: null, spec: null, selected: 0, seed: 0, light: [0, 0],
  mode: "linear", flareOnly: false, uploads: [], problems: [],
  history: [], hIndex: -1, lastKey: null, lastTime: 0,
};
const P = { inFlight: false, pending: false, seq: 0, shown: 0, url: null };

/* ---------- small helpers ---------- */

function el(tag, attrs, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === "class") node.className = v;
    else if (k === "text") node.textContent = v;
    else if (k.startsWith("on")) node.addEventListener(k.slice(2), v);
    else if (v !== undefined && v !== null && v !== false) node.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children) if (c !== null && c !== undefined) node.append(c);
  return node;
}
const isNum = (v) => typeof v === "number" && Number.isFinite(v);
const fmt = (v) => (isNum(v) ? String(+v.toFixed(4)) : "");
const clone = (v) => JSON.parse(JSON.stringify(v));
const post = (url, body, signal) => fetch(url, {
  method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body), signal,
});
function status(text, kind) {
  const s = $("status");
  s.textContent = text;
  s.className = kind || "";
}

/* colour: linear <-> sRGB, hex, HSV (HSV is a display colour, like the server reads it) */
const s2l = (c) => (c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4));
const l2s = (c) => { c = Math.min(1, Math.max(0, c)); return c <= 0.0031308 ? c * 12.92 : 1.055 * Math.pow(c, 1 / 2.4) - 0.055; };
const hex2 = (c) => Math.round(Math.min(1, Math.max(0, c)) * 255).toString(16).padStart(2, "0");
const srgbHex = (rgb) => "#" + rgb.map(hex2).join("");
const hexSrgb = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16) / 255);
function rgb2hsv([r, g, b]) {
  const mx = Math.max(r, g, b), mn = Math.min(r, g, b), d = mx - mn;
  let h = 0;
  if (d > 0) h = mx === r ? ((g - b) / d) % 6 : mx === g ? (b - r) / d + 2 : (r - g) / d + 4;
  return [((h * 60) + 360) % 360, mx > 0 ? d / mx : 0, mx];
}
function hsv2rgb([h, s, v]) {
  const f = (n) => { const k = (n + h / 60) % 6; return v - v * s * Math.max(0, Math.min(k, 4 - k, 1)); };
  return [f(5), f(3), f(1)];
}

/* template values: number | {uniform|randint:[lo,hi]} | {choice:[...]} | legacy [lo,hi] */
function rangeOf(v) {
  if (v && typeof v === "object" && !Array.isArray(v)) {
    const r = v.uniform || v.randint;
    if (Array.isArray(r) && r.length === 2) return r.slice();
  }
  if (Array.isArray(v) && v.length === 2 && v.every(isNum)) return v.slice();
  return null;
}
const mid = (v) => { const r = rangeOf(v); return r ? (r[0] + r[1]) / 2 : v; };

/* ---------- spec access ---------- */

const GLOBAL_TARGET = -1;
const targetObj = (t) => (t === GLOBAL_TARGET ? S.spec : S.spec.elements[t]);
// tooltip: doc, unit and the settings under which the property shows
const propTitle = (p) => (p.doc || p.name) + (p.unit ? ` (${p.unit})` : "") +
  ((p.needs || []).length ? "; shows e.g. with " + p.needs.map(([n, v]) => `${n} = ${v}`).join(", ") : "");
const LABEL_KEYS = ["type", "name", "ui_name", "flare"];  // not property rows
const propsFor = (t) => (t === GLOBAL_TARGET ? S.schema.global : S.schema.elements[S.spec.elements[t].type.toUpperCase()]);
const rowKey = (t, name) => (t === GLOBAL_TARGET ? `g.${name}` : `e${t}.${name}`);
const label = (e) => e.ui_name || e.name || e.type;

function setProp(t, name, value, historyKey) {
  const obj = targetObj(t);
  if (value === undefined) delete obj[name];
  else obj[name] = value;
  const row = document.querySelector(`[data-key="${rowKey(t, name)}"]`);
  if (row) row.classList.toggle("set", value !== undefined);
  if (name === "hide" || name === "ui_name") buildElementList();
  changed(historyKey || rowKey(t, name));
}

function changed(historyKey) {
  commit(historyKey);
  requestPreview();
}

/* ---------- history (undo/redo) ---------- */

function commit(key) {
  const snap = JSON.stringify({ spec: S.spec, selected: S.selected });
  if (S.history[S.hIndex] === snap) return;
  const now = Date.now();
  if (key && key === S.lastKey && now - S.lastTime < 1000 && S.hIndex > 0) {
    S.history[S.hIndex] = snap; // one drag of one slider is one step
  } else {
    S.history = S.history.slice(0, S.hIndex + 1);
    S.history.push(snap);
    if (S.history.length > 300) S.history.shift();
    S.hIndex = S.history.length - 1;
  }
  S.lastKey = key; S.lastTime = now;
  updateUndoButtons();
}

function travel(step) {
  const i = S.hIndex + step;
  if (i < 0 || i >= S.history.length) return;
  S.hIndex = i;
  const snap = JSON.parse(S.history[i]);
  S.spec = snap.spec; S.selected = snap.selected;
  S.lastKey = null;
  rebuild();
  requestPreview();
  updateUndoButtons();
}

function updateUndoButtons() {
  $("undo-btn").disabled = S.hIndex <= 0;
  $("redo-btn").disabled = S.hIndex >= S.history.length - 1;
}

/* ---------- preview: one request in flight, latest pending state wins ---------- */

function viewBody(extra) {
  return Object.assign({ spec: S.spec, seed: S.seed, light: S.light, mode: S.mode,
                         flare_only: S.flareOnly, width: Math.min(960, S.server.width) }, extra || {});
}

function requestPreview() {
  P.pending = true;
  pump();
}

async function pump() {
  if (P.inFlight || !P.pending) return;
  P.pending = false;
  P.inFlight = true;
  const seq = ++P.seq;
  document.body.dataset.busy = "1";
  try {
    const r = await post("/api/preview", viewBody());
    if (r.ok) {
      const blob = await r.blob();
      if (seq > P.shown) {
        P.shown = seq;
        const url = URL.createObjectURL(blob);
        const img = $("preview");
        await new Promise((ok) => { img.onload = ok; img.onerror = ok; img.src = url; });
        if (P.url) URL.revokeObjectURL(P.url);
        P.url = url;
        img.dataset.seq = String(seq);
        showProblems([]);
      }
    } else {
      showProblems(await problemsOf(r));
    }
  } catch (err) {
    status("preview failed: server unreachable", "error");
  } finally {
    P.inFlight = false;
    if (!P.pending) delete document.body.dataset.busy;
    pump();
  }
}

async function problemsOf(response) {
  try {
    const data = await response.json();
    if (Array.isArray(data.problems)) return data.problems;
  } catch (err) { /* not JSON */ }
  return [{ path: "", message: `server error (HTTP ${response.status})` }];
}

/* ---------- problems shown next to the fields ---------- */

function problemKey(path) {
  let m = /^elements\[(\d+)\](?: \(\w+\))?\.(\w+)/.exec(path);
  if (m) return { el: +m[1], key: `e${m[1]}.${m[2]}` };
  m = /^elements\[(\d+)\]/.exec(path);
  if (m) return { el: +m[1], key: null };
  m = /^(\w+)/.exec(path);
  if (m && S.schema.global.some((p) => p.name === m[1])) return { el: null, key: `g.${m[1]}` };
  return { el: null, key: null };
}

function showProblems(problems) {
  S.problems = problems;
  const list = $("problems");
  list.replaceChildren(...problems.map((p) => {
    const where = problemKey(p.path);
    return el("li", {
      class: "problem", title: "show this field",
      onclick: () => { if (where.el !== null && where.el !== S.selected) select(where.el); },
    }, p.path ? el("code", { text: p.path }) : null, " " + p.message);
  }));
  markProblems();
}

function markProblems() {
  document.querySelectorAll(".prop.invalid").forEach((r) => {
    r.classList.remove("invalid");
    const e = r.querySelector(".err");
    if (e) e.textContent = "";
  });
  document.querySelectorAll("#element-list li.invalid").forEach((li) => li.classList.remove("invalid"));
  for (const p of S.problems) {
    const where = problemKey(p.path);
    if (where.el !== null) {
      const li = document.querySelector(`#element-list li[data-index="${where.el}"]`);
      if (li) li.classList.add("invalid");
    }
    const row = where.key && document.querySelector(`[data-key="${where.key}"]`);
    if (row) {
      row.classList.add("invalid");
      const e = row.querySelector(".err");
      e.textContent = (e.textContent ? e.textContent + "; " : "") + p.message;
    }
  }
}

/* ---------- controls, generated from the property table ---------- */

function sliderNum(prop, value, onInput, cls) {
  const lo = Math.min(prop.ui[0], isNum(value) ? value : prop.ui[0]);
  const hi = Math.max(prop.ui[1], isNum(value) ? value : prop.ui[1]);
  const int = prop.kind === "int";
  const slider = el("input", { type: "range", min: lo, max: hi, step: prop.step, value: value, "aria-label": prop.name });
  const num = el("input", { type: "number", step: int ? 1 : "any", value: fmt(value), class: "num", "aria-label": prop.name });
  if (prop.lo !== null) num.min = prop.lo;
  if (prop.hi !== null) num.max = prop.hi;
  slider.addEventListener("input", () => { num.value = fmt(+slider.value); onInput(+slider.value); });
  num.addEventListener("input", () => {
    const x = parseFloat(num.value);
    if (!Number.isFinite(x)) return;
    if (x >= +slider.min && x <= +slider.max) slider.value = x;
    onInput(x);
  });
  const box = el("div", { class: "slider " + (cls || "") }, slider, num);
  box.setValue = (x) => { num.value = fmt(x); slider.value = x; };
  if (int && !cls) { // steppers for a single value; a min/max pair keeps the row narrow (the boxes still step)
    const stepBy = (d) => { const x = (parseFloat(num.value) || 0) + d; num.value = x; slider.value = x; onInput(x); };
    box.prepend(el("button", { class: "step", text: "−", title: "one less", onclick: () => stepBy(-1) }));
    box.append(el("button", { class: "step", text: "+", title: "one more", onclick: () => stepBy(1) }));
  }
  return box;
}

function enumSelect(prop, value, onInput) {
  const sel = el("select", { "aria-label": prop.name, onchange: () => onInput(+sel.value) },
    ...prop.options.map(([v, text]) => el("option", { value: v, text })));
  sel.value = String(value);
  return sel;
}

function lensSelect(prop, raw, set) {
  const sel = el("select", { "aria-label": prop.name, onchange: () => set(sel.value) },
    ...prop.options.map((name) => el("option", { value: name, text: name })));
  sel.value = raw === undefined ? prop.default : raw;
  return sel;
}

/* a set of choices {choice: [...]}: one row per value (number or enum), removable, and "+ value" */
function choicesOf(v) {
  return v && typeof v === "object" && !Array.isArray(v) && Array.isArray(v.choice) && v.choice.length &&
    v.choice.every(isNum) ? v.choice.slice() : null;
}

function choiceControl(prop, options, set) {
  const cur = options.slice();
  const put = () => set({ choice: cur.slice() });
  const rows = cur.map((v, i) => {
    const edit = prop.kind === "enum" ? enumSelect(prop, v, (x) => { cur[i] = x; put(); })
      : sliderNum(prop, v, (x) => { cur[i] = prop.kind === "int" ? Math.round(x) : x; put(); }, "choice");
    const drop = el("button", { class: "mini", text: "✕", title: "remove this value", "aria-label": "remove " + fmt(v),
      onclick: () => { cur.splice(i, 1); put(); rebuildProps(); } });
    if (cur.length < 2) drop.disabled = true;
    return el("div", { class: "choice-row" }, edit, drop);
  });
  const add = el("button", { class: "mini add-choice", text: "+ value", title: "add a value to choose from",
    onclick: () => { cur.push(cur[cur.length - 1]); put(); rebuildProps(); } });
  return el("div", { class: "choices", "aria-label": prop.name + ": one of" },
    el("span", { class: "tag", text: "one of" }), ...rows, add);
}

function numericControl(prop, raw, set) {
  const value = raw === undefined ? prop.default : raw;
  const options = choicesOf(value);
  if (options) return choiceControl(prop, options, set);
  const range = rangeOf(value);
  const rangeKey = prop.kind === "float" ? "uniform" : "randint";
  if (range) {
    const cur = range.slice();
    const put = (i) => (x) => { cur[i] = x; set({ [rangeKey]: cur.slice() }); };
    if (prop.kind === "bool") return el("span", { class: "note", text: "random: 0 or 1 (" + rangeKey + ")" });
    if (prop.kind === "enum") {
      return el("div", { class: "pair" }, "min ", enumSelect(prop, cur[0], put(0)), " max ", enumSelect(prop, cur[1], put(1)));
    }
    return el("div", { class: "pair" },
      el("span", { class: "tag", text: "min" }), sliderNum(prop, cur[0], put(0), "min"),
      el("span", { class: "tag", text: "max" }), sliderNum(prop, cur[1], put(1), "max"));
  }
  if (!isNum(value)) return null;
  if (prop.kind === "bool") {
    const box = el("input", { type: "checkbox", "aria-label": prop.name, onchange: () => set(box.checked ? 1 : 0) });
    box.checked = !!value;
    return box;
  }
  if (prop.kind === "enum") return enumSelect(prop, value, set);
  return sliderNum(prop, value, set);
}

function toggleNumericRange(prop, raw) {
  const value = raw === undefined ? prop.default : raw;
  const options = choicesOf(value);
  if (options) return options[0];
  const range = rangeOf(value);
  if (range) return prop.kind === "float" ? (range[0] + range[1]) / 2 : range[0];
  if (prop.kind === "bool") return { randint: [0, 1] };
  const lo = prop.lo === null ? -Infinity : prop.lo, hi = prop.hi === null ? Infinity : prop.hi;
  if (prop.kind === "float") {
    const d = (prop.ui[1] - prop.ui[0]) * 0.1;
    const a = Math.max(lo, value - d / 2), b = Math.min(hi, value + d / 2);
    return { uniform: [+a.toFixed(4), +b.toFixed(4)] };
  }
  return value + 1 <= hi ? { randint: [value, value + 1] } : { randint: [Math.max(lo, value - 1), value] };
}

/* colours: RGB (linear, with a picker) or HSV (hue degrees); each component may be [min, max] */
function colorParts(value) {
  if (value && !Array.isArray(value) && Array.isArray(value.hsv)) {
    return { model: "hsv", comps: value.hsv.map((c) => rangeOf(c) || [c, c]), range: value.hsv.some((c) => rangeOf(c)) };
  }
  if (Array.isArray(value) && (value.length === 3 || value.length === 4)) {
    const comps = value.slice(0, 3).map((c) => rangeOf(c) || [c, c]);
    if (comps.every((c) => c.every(isNum))) return { model: "rgb", comps, range: value.slice(0, 3).some((c) => rangeOf(c)) };
  }
  return null;
}

function colorValue(model, comps, range) {
  const one = (c, i) => (range ? (model === "hsv" && i === 0 ? c.slice() : { uniform: c.slice() }) : c[0]);
  const list = comps.map(one);
  return model === "hsv" ? { hsv: list } : list;
}

function colorDisplay(model, comps) {
  const m = comps.map((c) => (c[0] + c[1]) / 2);
  return model === "hsv" ? hsv2rgb(m) : m.map(l2s);
}

function colorControl(prop, raw, set) {
  const parts = colorParts(raw === undefined ? prop.default : raw);
  if (!parts) return null;
  const { model, range, comps } = parts;
  const swatch = el("input", { type: "color", value: srgbHex(colorDisplay(model, comps)), "aria-label": prop.name });
  const send = () => { swatch.value = srgbHex(colorDisplay(model, comps)); set(colorValue(model, comps, range)); };
  const names = model === "hsv" ? ["H", "S", "V"] : ["R", "G", "B"];
  const unit = { ui: [0, 1], step: 0.001, lo: 0, hi: 1 };
  const specs = model === "hsv" ? [{ ui: [0, 360], step: 1, lo: 0, hi: 360 }, unit, unit]
    : [0, 1, 2].map(() => Object.assign({}, unit, { hi: 1000 }));
  const sliders = [];
  const rows = comps.map((c, i) => {
    const p = Object.assign({ kind: "float", name: `${prop.name} ${names[i]}` }, specs[i]);
    const tag = el("span", { class: "tag", text: names[i] });
    if (!range) {
      const s = sliderNum(p, c[0], (x) => { c[0] = c[1] = x; send(); });
      sliders.push(s);
      return el("div", { class: "comp" }, tag, s);
    }
    return el("div", { class: "comp" }, tag, el("div", { class: "pair" },
      el("span", { class: "tag", text: "min" }), sliderNum(p, c[0], (x) => { c[0] = x; send(); }, "min"),
      el("span", { class: "tag", text: "max" }), sliderNum(p, c[1], (x) => { c[1] = x; send(); }, "max")));
  });
  swatch.addEventListener("input", () => {
    const srgb = hexSrgb(swatch.value);
    const next = model === "hsv" ? rgb2hsv(srgb) : srgb.map(s2l);
    comps.forEach((c, i) => { c[0] = c[1] = +next[i].toFixed(4); if (sliders[i]) sliders[i].setValue(c[0]); });
    set(colorValue(model, comps, range));
  });
  swatch.disabled = range;
  const modelSel = el("select", { "aria-label": prop.name + " colour model", onchange: () => {
    const disp = colorDisplay(model, comps);
    const next = modelSel.value === "hsv" ? rgb2hsv(disp) : disp.map(s2l);
    set(colorValue(modelSel.value, next.map((x) => [+x.toFixed(4), +x.toFixed(4)]), false));
    rebuildProps();
  } }, el("option", { value: "rgb", text: "RGB (linear)" }), el("option", { value: "hsv", text: "HSV" }));
  modelSel.value = model;
  return el("div", { class: "color" }, el("div", { class: "color-head" }, swatch, modelSel), ...rows);
}

/* textures: built-in thumbnails + uploads; range mode = a set of choices */
function textureNames(value) {
  if (typeof value === "string") return [value];
  if (Array.isArray(value) && value.every((v) => typeof v === "string")) return value;
  if (value && Array.isArray(value.choice) && value.choice.every((v) => typeof v === "string")) return value.choice;
  return null;
}

function textureControl(prop, raw, set) {
  const value = raw === undefined ? prop.default : raw;
  const names = textureNames(value);
  if (!names) return null;
  const multi = !!(value && value.choice) || names.length > 1;
  const chosen = new Set(names);
  const all = [...S.schema.textures, ...S.uploads, ...names.filter((n) => !S.schema.textures.includes(n) && !S.uploads.includes(n))];
  const grid = el("div", { class: "textures" });
  for (const name of all) {
    const short = name.split("/").pop();
    const tile = el("button", { class: "tex" + (chosen.has(name) ? " on" : ""), title: name, "data-name": name,
      onclick: () => {
        if (!multi) { set(name); rebuildProps(); return; }
        if (chosen.has(name) && chosen.size > 1) chosen.delete(name); else chosen.add(name);
        set({ choice: all.filter((n) => chosen.has(n)) });
        rebuildProps();
      } },
    el("img", { src: "/api/texture_thumb?name=" + encodeURIComponent(name), alt: short, loading: "lazy" }),
    el("span", { text: short.replace(/^upload-(\w{6})\w*/, "upload $1") }));
    grid.append(tile);
  }
  const file = el("input", { type: "file", accept: "image/*", hidden: true });
  file.addEventListener("change", async () => {
    const f = file.files[0];
    if (!f) return;
    if (f.size > 8 * 1024 * 1024) { status(`${f.name}: larger than 8 MB`, "error"); return; }
    status(`uploading ${f.name}…`);
    const r = await fetch("/api/upload", { method: "POST", body: f, headers: { "Content-Type": "application/octet-stream" } });
    if (!r.ok) { status(`${f.name}: ` + (await problemsOf(r)).map((p) => p.message).join("; "), "error"); return; }
    const { name } = await r.json();
    if (!S.uploads.includes(name)) S.uploads.push(name);
    status(`uploaded ${f.name}`);
    if (multi) { chosen.add(name); set({ choice: [...chosen] }); } else set(name);
    rebuildProps();
  });
  const up = el("button", { class: "upload", text: "Upload texture…", onclick: () => file.click() });
  return el("div", {}, grid, up, file);
}

function jsonControl(prop, raw, set) {
  const box = el("textarea", { rows: 2, class: "json", "aria-label": prop.name });
  box.value = JSON.stringify(raw);
  box.addEventListener("change", () => { try { set(JSON.parse(box.value)); } catch (err) { status("not valid JSON", "error"); } });
  return box;
}

function propRow(t, prop) {
  const obj = targetObj(t);
  const raw = obj[prop.name];
  const set = (v) => setProp(t, prop.name, v);
  let control = null;
  if (["float", "int", "bool", "enum"].includes(prop.kind)) control = numericControl(prop, raw, set);
  else if (prop.kind === "color") control = colorControl(prop, raw, set);
  else if (prop.kind === "texture") control = textureControl(prop, raw, set);
  else if (prop.kind === "lens" && (raw === undefined || typeof raw === "string")) control = lensSelect(prop, raw, set);
  if (!control) control = jsonControl(prop, raw, set);
  const ranged = isRanged(prop, raw);
  const rangeBtn = el("button", {
    class: "rng" + (ranged ? " on" : ""), text: "range", "aria-pressed": ranged ? "true" : "false",
    title: ranged ? "use one fixed value" : "randomise: a range (or a set of choices) sampled per image",
    onclick: () => { setProp(t, prop.name, toggleRange(prop, raw)); rebuildProps(); },
  });
  const reset = el("button", { class: "reset", text: "↺", title: "reset to default",
    onclick: () => { setProp(t, prop.name, undefined); rebuildProps(); } });
  return el("div", { class: "prop" + (raw !== undefined ? " set" : ""), "data-key": rowKey(t, prop.name), "data-prop": prop.name },
    el("label", { text: prop.name, title: propTitle(prop) }),
    el("div", { class: "ctl" }, control),
    el("div", { class: "btns" }, rangeBtn, reset),
    el("div", { class: "err" }));
}

function isRanged(prop, raw) {
  const value = raw === undefined ? prop.default : raw;
  if (prop.kind === "color") { const c = colorParts(value); return !!(c && c.range); }
  if (prop.kind === "texture") { const n = textureNames(value); return !!(value && value.choice) || (!!n && n.length > 1); }
  return !!rangeOf(value) || !!choicesOf(value);
}

function toggleRange(prop, raw) {
  const value = raw === undefined ? prop.default : raw;
  if (prop.kind === "color") {
    const c = colorParts(value);
    if (!c) return prop.default;
    if (c.range) return colorValue(c.model, c.comps.map((x) => [(x[0] + x[1]) / 2, 0]), false);
    const r4 = (x) => +x.toFixed(4);
    const spread = (x, i) => {
      if (c.model === "hsv" && i === 0) return [r4((x + 340) % 360), r4((x + 20) % 360)]; // hue wraps
      if (c.model === "hsv") return [r4(Math.max(0, x - 0.1)), r4(Math.min(1, x + 0.1))];
      return [r4(x * 0.8), r4(Math.max(x * 1.2, 0.1))];
    };
    return colorValue(c.model, c.comps.map((x, i) => spread(x[0], i)), true);
  }
  if (prop.kind === "texture") {
    const n = textureNames(value) || [prop.default];
    return isRanged(prop, raw) ? n[0] : { choice: n.slice(0, 1) };
  }
  return toggleNumericRange(prop, raw);
}

/* ---------- panels ---------- */

function rebuild() {
  buildElementList();
  rebuildProps();
  $("seed-label").textContent = `seed ${S.seed}`;
}

function rebuildProps() {
  const n = S.spec.elements.length;
  if (S.selected >= n) S.selected = n - 1;
  $("global-props").replaceChildren(...S.schema.global.map((p) => propRow(GLOBAL_TARGET, p)));
  const head = $("element-head"), box = $("element-props");
  if (S.selected < 0) {
    head.replaceChildren(el("h2", { text: "No element" }), el("p", { class: "hint", text: "Add an element on the left." }));
    box.replaceChildren();
  } else {
    const t = S.selected, e = S.spec.elements[t];
    const type = e.type.toUpperCase();
    const nameBox = el("input", { type: "text", id: "ui-name", value: label(e), "aria-label": "element name (ui_name)" });
    nameBox.addEventListener("input", () => {
      e.ui_name = nameBox.value;
      const li = document.querySelector(`#element-list li[data-index="${t}"] .name`);
      if (li) li.textContent = label(e);
      commit(`e${t}.ui_name`);
    });
    head.replaceChildren(el("h2", {}, el("span", { class: "badge", text: type }), " element ", String(t + 1)),
      el("label", { class: "rename" }, "Name ", nameBox),
      ...(S.schema.renderable.includes(type) ? [] : [el("p", { class: "warn", text: `${type} has no renderer yet: hide or remove it to preview.` })]));
    const shown = new Set(propsFor(t).map((p) => p.name));
    const ignored = Object.keys(e).filter((k) => !shown.has(k) && !LABEL_KEYS.includes(k));
    box.replaceChildren(...propsFor(t).map((p) => propRow(t, p)),
      ...(ignored.length ? [el("p", { class: "hint ignored", text: `Kept in the file, ignored by ${type}: ${ignored.join(", ")}` })] : []));
  }
  markProblems();
}

function buildElementList() {
  const list = $("element-list");
  list.replaceChildren(...S.spec.elements.map((e, i) => {
    const type = e.type.toUpperCase();
    const vis = el("input", { type: "checkbox", class: "vis", title: "show / hide (hide)", "aria-label": "show " + label(e) });
    vis.checked = !e.hide;
    vis.addEventListener("click", (ev) => ev.stopPropagation());
    vis.addEventListener("change", () => {
      if (vis.checked) delete e.hide; else e.hide = 1;
      li.classList.toggle("hidden-el", !vis.checked);
      changed(`e${i}.hide`);
      if (i === S.selected) rebuildProps();
    });
    const btn = (text, title, fn) => el("button", { class: "mini", text, title, onclick: (ev) => { ev.stopPropagation(); fn(); } });
    const li = el("li", { "data-index": i, class: (i === S.selected ? "selected " : "") + (e.hide ? "hidden-el" : ""),
      onclick: () => select(i) },
    vis, el("span", { class: "name", text: label(e) }), el("small", { text: type }),
    el("span", { class: "ops" },
      btn("▲", "move up", () => move(i, -1)), btn("▼", "move down", () => move(i, 1)),
      btn("dup", "duplicate", () => duplicate(i)), btn("✕", "remove", () => removeEl(i))));
    return li;
  }));
}

function select(i) {
  S.selected = i;
  document.querySelectorAll("#element-list li").forEach((li) => li.classList.toggle("selected", +li.dataset.index === i));
  rebuildProps();
}

function structural(key) {
  rebuild();
  changed(key);
  S.lastKey = null;
}

function move(i, d) {
  const j = i + d, els = S.spec.elements;
  if (j < 0 || j >= els.length) return;
  [els[i], els[j]] = [els[j], els[i]];
  if (S.selected === i) S.selected = j; else if (S.selected === j) S.selected = i;
  structural("move");
}

function duplicate(i) {
  const copy = clone(S.spec.elements[i]);
  copy.ui_name = label(copy) + " copy";
  copy.name = freshName();
  S.spec.elements.splice(i + 1, 0, copy);
  S.selected = i + 1;
  structural("duplicate");
}

function removeEl(i) {
  S.spec.elements.splice(i, 1);
  if (S.selected >= i) S.selected = Math.max(S.spec.elements.length ? 0 : -1, S.selected - 1);
  structural("remove");
}

function freshName() {
  const used = new Set(S.spec.elements.map((e) => e.name));
  let n = S.spec.elements.length + 1;
  while (used.has("ELEMENT" + n)) n++;
  return "ELEMENT" + n;
}

function addElement(type) {
  const title = type.charAt(0) + type.slice(1).toLowerCase().replace("_", " ");
  S.spec.elements.push({ type, name: freshName(), ui_name: title });
  S.selected = S.spec.elements.length - 1;
  structural("add");
}

/* ---------- light origin ---------- */

function placeMarker() {
  const m = $("light-marker");
  const x = S.light[0] / S.server.width, y = S.light[1] / S.server.height;
  m.style.left = (x * 100) + "%";
  m.style.top = (y * 100) + "%";
  m.hidden = x < 0 || x > 1 || y < 0 || y > 1;
  $("light-label").textContent = `Light at ${Math.round(S.light[0])}, ${Math.round(S.light[1])} px.`;
}

function bindLightDrag() {
  const img = $("preview");
  let dragging = false;
  const at = (ev) => {
    const r = img.getBoundingClientRect();
    const fx = (ev.clientX - r.left) / r.width, fy = (ev.clientY - r.top) / r.height;
    const clampF = (f) => Math.min(1.5, Math.max(-0.5, f));
    S.light = [clampF(fx) * S.server.width, clampF(fy) * S.server.height];
    placeMarker();
    requestPreview();
  };
  img.addEventListener("pointerdown", (ev) => { dragging = true; img.setPointerCapture(ev.pointerId); at(ev); });
  img.addEventListener("pointermove", (ev) => { if (dragging) at(ev); });
  img.addEventListener("pointerup", () => { dragging = false; });
  img.addEventListener("pointercancel", () => { dragging = false; });
}

/* ---------- contact sheet ---------- */

let sheetAbort = null;
async function showSheet() {
  $("sheet-overlay").hidden = false;
  if (sheetAbort) sheetAbort.abort();
  sheetAbort = new AbortController();
  const count = +$("sheet-count").value;
  $("sheet-label").textContent = `rendering ${count} samples…`;
  try {
    const r = await post("/api/contact_sheet", viewBody({ count }), sheetAbort.signal);
    const img = $("sheet-img");
    img.hidden = !r.ok;
    if (!r.ok) { $("sheet-label").textContent = (await problemsOf(r)).map((p) => `${p.path} ${p.message}`).join("; "); return; }
    if (img.src.startsWith("blob:")) URL.revokeObjectURL(img.src);
    img.src = URL.createObjectURL(await r.blob());
    $("sheet-label").textContent = `${count} samples, seeds ${S.seed}–${S.seed + count - 1}`;
  } catch (err) {
    if (err.name !== "AbortError") $("sheet-label").textContent = "contact sheet failed";
  }
}

function closeSheet() {
  if (sheetAbort) sheetAbort.abort();
  $("sheet-overlay").hidden = true;
}

/* ---------- open / save / download ---------- */

async function save() {
  status("saving…");
  const r = await post("/api/save", { spec: S.spec });
  if (!r.ok) { const p = await problemsOf(r); showProblems(p); status("not saved: fix the marked fields", "error"); return; }
  const data = await r.json();
  status(`saved ${data.path}` + (data.warnings.length ? ` (${data.warnings.join("; ")})` : ""), "ok");
}

async function download() {
  const r = await post("/api/export", { spec: S.spec });
  if (!r.ok) { showProblems(await problemsOf(r)); status("cannot download: fix the marked fields", "error"); return; }
  const url = URL.createObjectURL(await r.blob());
  const a = el("a", { href: url, download: S.server.save_path.split(/[\\/]/).pop() || "flare.json" });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

async function openFile(file) {
  const text = await file.text();
  const r = await post("/api/open", { text });
  if (!r.ok) {
    const p = await problemsOf(r);
    status(`${file.name}: ` + p.map((x) => (x.path ? x.path + ": " : "") + x.message).join("; "), "error");
    return;
  }
  const data = await r.json();
  S.spec = data.spec;
  S.selected = S.spec.elements.length ? 0 : -1;
  structural("open");
  status(`opened ${file.name}` + (data.legacy ? " (paper's list form)" : "") + (data.warnings.length ? ` — ${data.warnings.join("; ")}` : ""), "ok");
}

/* ---------- start ---------- */

async function init() {
  const [schema, server] = await Promise.all([fetch("/api/schema").then((r) => r.json()), fetch("/api/state").then((r) => r.json())]);
  S.schema = schema; S.server = server; S.spec = server.spec; S.light = server.light; S.uploads = server.uploads;
  S.selected = S.spec.elements.length ? 0 : -1;
  $("mode-select").replaceChildren(...schema.modes.map((m) => el("option", { value: m, text: m })));
  $("add-type").replaceChildren(...schema.renderable.map((t) => el("option", { value: t, text: t })));
  $("save-path").textContent = `Save writes ${server.save_path}.`;
  $("stage").style.aspectRatio = `${server.width} / ${server.height}`;
  if (server.warnings.length) status(server.warnings.join("; "));

  $("undo-btn").onclick = () => travel(-1);
  $("redo-btn").onclick = () => travel(1);
  $("mode-select").onchange = (e) => { S.mode = e.target.value; requestPreview(); };
  $("flare-only").onchange = (e) => { S.flareOnly = e.target.checked; requestPreview(); };
  $("new-sample").onclick = () => { S.seed += 1; $("seed-label").textContent = `seed ${S.seed}`; requestPreview(); };
  $("sheet-btn").onclick = showSheet;
  $("sheet-refresh").onclick = showSheet;
  $("sheet-close").onclick = closeSheet;
  $("add-btn").onclick = () => addElement($("add-type").value);
  $("save-btn").onclick = save;
  $("download-btn").onclick = download;
  $("open-btn").onclick = () => $("open-file").click();
  $("open-file").onchange = (e) => { if (e.target.files[0]) openFile(e.target.files[0]); e.target.value = ""; };
  document.addEventListener("keydown", (ev) => {
    if (!(ev.ctrlKey || ev.metaKey)) { if (ev.key === "Escape") closeSheet(); return; }
    const k = ev.key.toLowerCase();
    if (k === "z" && !ev.shiftKey) { ev.preventDefault(); travel(-1); }
    else if (k === "y" || (k === "z" && ev.shiftKey)) { ev.preventDefault(); travel(1); }
    else if (k === "s") { ev.preventDefault(); save(); }
  });
  bindLightDrag();
  placeMarker();
  commit("init");
  rebuild();
  requestPreview();
}

window.lfwEditor = { S, P };
init().catch((err) => status("could not start the editor: " + err, "error"));
