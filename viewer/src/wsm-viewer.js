// SPDX-License-Identifier: BSD-3-Clause
// The report page of a wsm workspace export: the figures (stage timings from timings.csv, objects,
// planes, octree, plan and camera views from summary.json) and the 3-D scene (scene.glb, drawn by
// wsm-scene.js with three.js). The figures do not need three.js: the scene module is imported
// dynamically, so a report assembled without three still shows them and says what is missing.
//
// For tests and scripts: window.wsmViewer = {ready, frames, afterRender(), setLayer(), layers(),
// setPlaying(), setProgress(0..1), background}; <html data-ready="true"> once the figures are filled in and the first
// frame of the scene is drawn ("error" when the scene or the data could not load, with
// data-error naming which).

/** Stages in the order the pipeline runs them; others follow in the order timings.csv has them. */
export const STAGE_ORDER = ['keypoints', 'planes', 'recognition', 'masking', 'octree', 'registration',
  'view_total', 'octree_build', 'access', 'plan', 'total'];

/** How the stage table writes milliseconds (the browser test formats timings.csv the same way). */
export function formatMs(ms) {
  return Number.isFinite(ms) ? ms.toFixed(1) : '';
}

/**
 * timings.csv (header "scope,stage,ms", long format) as {scopes, stages, ms: Map "scope\tstage" -> ms}.
 * Scopes: the views in file order, then "mean", then "model".
 */
export function parseTimings(text) {
  const lines = text.split(/\r?\n/).filter((l) => l.trim() !== '');
  if (lines.length === 0) throw new Error('timings.csv is empty');
  const header = lines[0].split(',').map((h) => h.trim());
  const col = (name) => {
    const i = header.indexOf(name);
    if (i < 0) throw new Error(`timings.csv has no "${name}" column (header: ${lines[0]})`);
    return i;
  };
  const [iScope, iStage, iMs] = [col('scope'), col('stage'), col('ms')];
  const scopes = [];
  const stages = [];
  const ms = new Map();
  for (const line of lines.slice(1)) {
    const f = line.split(',').map((s) => s.trim());
    const [scope, stage, value] = [f[iScope], f[iStage], Number(f[iMs])];
    if (!scope || !stage) continue;
    if (!scopes.includes(scope)) scopes.push(scope);
    if (!stages.includes(stage)) stages.push(stage);
    ms.set(`${scope}\t${stage}`, value);
  }
  const special = ['mean', 'model'];
  const orderedScopes = [...scopes.filter((s) => !special.includes(s)),
    ...special.filter((s) => scopes.includes(s))];
  const orderedStages = [...STAGE_ORDER.filter((s) => stages.includes(s)),
    ...stages.filter((s) => !STAGE_ORDER.includes(s))];
  return { scopes: orderedScopes, stages: orderedStages, ms };
}

const $ = (selector) => document.querySelector(selector);

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'dataset') Object.assign(e.dataset, v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

function showMessage(text) {
  const m = $('#message');
  m.hidden = false;
  m.textContent = m.textContent ? `${m.textContent} ${text}` : text;
}

async function fetchOk(url, as) {
  const response = await fetch(url, { cache: 'no-cache' });
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return as === 'json' ? response.json() : response.text();
}

function fillStageTable(timings) {
  const table = $('#stage-table');
  table.replaceChildren();
  const head = el('tr', {}, el('th', { scope: 'col' }, 'stage'));
  for (const scope of timings.scopes) head.append(el('th', { scope: 'col', class: 'num', dataset: { scope } }, scope));
  table.append(el('thead', {}, head));
  const body = el('tbody');
  for (const stage of timings.stages) {
    const row = el('tr', { dataset: { stage } }, el('th', { scope: 'row' }, stage));
    for (const scope of timings.scopes) {
      const key = `${scope}\t${stage}`;
      const text = timings.ms.has(key) ? formatMs(timings.ms.get(key)) : '';
      row.append(el('td', { class: 'num', dataset: { scope, stage } }, text));
    }
    body.append(row);
  }
  table.append(body);
}

function number(v, digits = 2) {
  return typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) : v === undefined ? '' : String(v);
}

/** One error figure: metres as mm, degrees with °, other numbers to 3 significant digits. */
function errorText(error) {
  if (error === undefined || error === null) return '';
  if (typeof error !== 'object') return String(error);
  return Object.entries(error).map(([k, v]) => {
    if (typeof v !== 'number') return `${k}: ${JSON.stringify(v)}`;
    if (k.endsWith('_m')) return `${k.slice(0, -2)} ${(v * 1000).toFixed(1)} mm`;
    if (k.endsWith('_mm')) return `${k.slice(0, -3)} ${v.toFixed(1)} mm`;
    if (k.endsWith('_deg')) return `${k.slice(0, -4)} ${v.toFixed(1)}°`;
    if (k.endsWith('_rad')) return `${k.slice(0, -4)} ${(v * 180 / Math.PI).toFixed(1)}°`;
    return `${k} ${Number.isInteger(v) ? v : v.toPrecision(3)}`;
  }).join(', ');
}

/** A field of an object or plane, or of its provenance (where wsm's model keeps it). */
function field(o, key) {
  return o[key] !== undefined ? o[key] : o.provenance?.[key];
}

function viewsSeen(o) {
  const views = field(o, 'views');
  const v = Array.isArray(views) ? views.length : views;
  if (v === undefined) return '';
  const [first, last] = [field(o, 'first_view'), field(o, 'last_view')];
  const span = first !== undefined && last !== undefined ? ` (${first}–${last})` : '';
  return `${v}${span}`;
}

function fillObjects(objects) {
  const table = $('#objects-table');
  table.replaceChildren();
  if (!objects.length) {
    table.append(el('tbody', {}, el('tr', {}, el('td', { class: 'muted' }, 'no objects recognized'))));
    return;
  }
  const hasError = objects.some((o) => o.error_vs_truth !== undefined);
  const head = el('tr', {}, el('th', {}, 'object'), el('th', { class: 'num' }, 'confidence'),
    el('th', { class: 'num' }, 'views'));
  if (hasError) head.append(el('th', {}, 'error vs truth'));
  table.append(el('thead', {}, head));
  const body = el('tbody');
  for (const o of objects) {
    const row = el('tr', { dataset: { objectId: String(o.id ?? '') }, class: o.target ? 'target' : '' },
      el('td', {}, `${o.name ?? '?'}${o.id !== undefined ? ` #${o.id}` : ''}`),
      el('td', { class: 'num' }, number(field(o, 'confidence'))),
      el('td', { class: 'num' }, viewsSeen(o)));
    if (hasError) row.append(el('td', { class: 'error' }, errorText(o.error_vs_truth)));
    body.append(row);
  }
  table.append(body);
}

function fillPlanes(planes) {
  const table = $('#planes-table');
  table.replaceChildren();
  if (!planes.length) {
    table.append(el('tbody', {}, el('tr', {}, el('td', { class: 'muted' }, 'no planes'))));
    return;
  }
  table.append(el('thead', {}, el('tr', {}, el('th', {}, 'plane'), el('th', { class: 'num' }, 'area m²'),
    el('th', {}, 'normal, d'), el('th', { class: 'num' }, 'views'), el('th', { class: 'num' }, 'confidence'))));
  const body = el('tbody');
  for (const p of planes) {
    const normal = Array.isArray(p.normal) ? p.normal.map((x) => number(x, 3)).join(' ') : '';
    body.append(el('tr', { dataset: { plane: String(p.name ?? '') } }, el('td', {}, p.name ?? '?'),
      el('td', { class: 'num' }, number(p.area_m2, 3)), el('td', {}, `${normal}, ${number(p.d, 3)}`),
      el('td', { class: 'num' }, viewsSeen(p)),
      el('td', { class: 'num' }, number(field(p, 'confidence')))));
  }
  table.append(body);
}

/** One figure as text: metres as mm, radians and degrees as °, fractions as %. */
function valueText(key, v) {
  if (typeof v === 'boolean' || typeof v === 'string') return String(v);
  if (typeof v !== 'number') return JSON.stringify(v);
  if (Number.isInteger(v)) return String(v);
  if (key.endsWith('_m')) return `${(v * 1000).toFixed(1)} mm`;
  if (key.endsWith('_deg')) return `${v.toFixed(2)}°`;
  if (key.endsWith('_rad')) return `${(v * 180 / Math.PI).toFixed(2)}°`;
  if (key.endsWith('_ms')) return `${v.toFixed(1)} ms`;
  if (key.endsWith('fraction')) return `${(100 * v).toFixed(1)} %`;
  return v.toPrecision(4);
}

/** Nested objects as "a b" keys; matrices and long lists are left out (the JSON files have them). */
function flatten(facts, prefix = '', out = []) {
  for (const [k, v] of Object.entries(facts ?? {})) {
    const key = prefix ? `${prefix} ${k}` : k;
    if (v === undefined || v === null) continue;
    if (Array.isArray(v)) {
      if (v.length <= 4 && v.every((x) => typeof x !== 'object')) out.push([key, v.map((x) => valueText(k, x)).join(', ')]);
    } else if (typeof v === 'object') {
      flatten(v, key, out);
    } else {
      out.push([key, valueText(k, v)]);
    }
  }
  return out;
}

function fillFacts(dl, facts, prefix = '') {
  dl.replaceChildren();
  for (const [k, text] of flatten(facts, prefix)) dl.append(el('dt', {}, k), el('dd', { dataset: { key: k } }, text));
}

function fillPlan(plan) {
  const status = $('#plan-status');
  if (!plan) {
    status.textContent = 'plan: none';
    return;
  }
  status.textContent = `plan: ${plan.success ? 'success' : 'failed'}${plan.status ? ` (${plan.status})` : ''}`;
  status.classList.add(plan.success ? 'ok' : 'bad');
  status.dataset.success = String(Boolean(plan.success));
  fillFacts($('#plan-details'), plan, 'plan');
}

/** Draws a view's detection boxes (bbox_px in image pixels) on the canvas over its image. */
function drawDetections(canvas, img, detections) {
  canvas.width = img.naturalWidth;
  canvas.height = img.naturalHeight;
  const g = canvas.getContext('2d');
  const line = Math.max(2, Math.round(img.naturalWidth / 320));
  g.lineWidth = line;
  g.font = `${6 * line + 4}px sans-serif`;
  g.textBaseline = 'bottom';
  detections.forEach((d, i) => {
    if (!Array.isArray(d.bbox_px) || d.bbox_px.length !== 4) return;
    const [x0, y0, x1, y1] = d.bbox_px;
    const hue = (i * 67) % 360;
    g.strokeStyle = `hsl(${hue} 90% 55%)`;
    g.strokeRect(x0, y0, x1 - x0, y1 - y0);
    const label = `${d.model ?? '?'} ${number(d.score)}`;
    const w = g.measureText(label).width + 2 * line;
    const h = 6 * line + 8;
    const top = y0 - h < 0 ? y0 + h : y0;
    g.fillStyle = `hsl(${hue} 90% 55%)`;
    g.fillRect(x0, top - h, w, h);
    g.fillStyle = '#000';
    g.fillText(label, x0 + line, top - 2);
  });
  canvas.dataset.boxes = String(detections.length);
}

function fillViews(views) {
  const box = $('#views');
  box.replaceChildren();
  if (!views.length) box.append(el('p', { class: 'muted' }, 'no camera views'));
  const loads = [];
  for (const v of views) {
    const detections = Array.isArray(v.detections) ? v.detections : [];
    const caption = `${v.name}: ${v.registered === false ? 'not registered' : 'registered'}, ` +
      `${detections.length} detection${detections.length === 1 ? '' : 's'}`;
    const figure = el('figure', { class: 'view', dataset: { view: v.name } }, el('figcaption', {}, caption));
    if (v.image) {
      const img = el('img', { alt: `camera image of ${v.name}`, src: v.image });
      const canvas = el('canvas', { class: 'detections' });
      figure.append(el('div', { class: 'view-image' }, img, canvas));
      loads.push(new Promise((resolve) => {
        img.addEventListener('load', () => { drawDetections(canvas, img, detections); resolve(); });
        img.addEventListener('error', () => {
          img.replaceWith(el('p', { class: 'muted' }, `${v.image} did not load`));
          resolve();
        });
      }));
    }
    if (detections.length) {
      figure.append(el('ul', {}, ...detections.map((d) => el('li', {},
        `${d.model ?? '?'} ${number(d.score)}${Array.isArray(d.bbox_px) ? ` at [${d.bbox_px.map((x) => Math.round(x)).join(', ')}]` : ''}`))));
    }
    box.append(figure);
  }
  return Promise.all(loads);
}

async function loadFigures() {
  const results = await Promise.allSettled([fetchOk('timings.csv', 'text'), fetchOk('summary.json', 'json')]);
  const failures = [];
  if (results[0].status === 'fulfilled') {
    try {
      fillStageTable(parseTimings(results[0].value));
    } catch (e) {
      failures.push(String(e.message ?? e));
    }
  } else {
    failures.push(`timings.csv did not load (${results[0].reason.message})`);
  }
  let images = Promise.resolve();
  if (results[1].status === 'fulfilled') {
    const s = results[1].value;
    fillObjects(Array.isArray(s.objects) ? s.objects : []);
    fillPlanes(Array.isArray(s.planes) ? s.planes : []);
    fillPlan(s.plan);
    fillFacts($('#octree-counts'), s.octree ?? {}, 'octree');
    if (s.evaluation) fillFacts($('#evaluation'), s.evaluation);
    images = fillViews(Array.isArray(s.views) ? s.views : []);
  } else {
    failures.push(`summary.json did not load (${results[1].reason.message})`);
  }
  for (const f of failures) showMessage(f);
  await images;
  return failures;
}

function sceneMessage(text) {
  const m = $('#scene-message');
  m.hidden = false;
  m.textContent = text;
}

async function loadScene(api) {
  let sceneModule;
  try {
    sceneModule = await import('./wsm-scene.js');
  } catch (e) {
    sceneMessage('three.js is missing from this report (viewer/three/): the 3-D view needs it. ' +
      'Build wsm after running npm ci in viewer/ (scripts/install-deps does), then export again.');
    throw new Error(`three.js did not load: ${e.message ?? e}`);
  }
  const scene = await sceneModule.createScene($('#viewport'), { url: 'scene.glb' });
  Object.assign(api, {
    setLayer: scene.setLayer, layers: scene.layers, setPlaying: scene.setPlaying,
    afterRender: scene.afterRender, background: scene.background, setProgress: scene.setProgress,
  });
  Object.defineProperty(api, 'frames', { get: () => scene.frames(), enumerable: true });

  for (const input of document.querySelectorAll('#layers input[data-layer]')) {
    const layer = input.dataset.layer;
    const info = scene.layers()[layer];
    if (!info || !info.present) {
      input.disabled = true;
      input.checked = false;
      input.closest('label').classList.add('absent');
      input.closest('label').title = 'not in this export';
      continue;
    }
    input.disabled = false;
    input.closest('label').title = `${info.nodes} node${info.nodes === 1 ? '' : 's'}`;
    scene.setLayer(layer, input.checked);
    input.addEventListener('change', () => scene.setLayer(layer, input.checked));
  }
  const play = $('#path-play');
  const progress = $('#path-progress');
  if (scene.hasPath()) {
    play.disabled = false;
    progress.disabled = false;
    const sync = () => { play.textContent = scene.playing() ? 'pause' : 'play'; };
    play.addEventListener('click', () => { scene.setPlaying(!scene.playing()); sync(); });
    progress.addEventListener('input', () => { scene.setPlaying(false); sync(); scene.setProgress(progress.valueAsNumber / 1000); });
    scene.onProgress((t) => { progress.value = String(Math.round(t * 1000)); });
    api.setPlaying = (on) => { scene.setPlaying(on); sync(); };
    sync();
  } else {
    play.textContent = 'no path';
  }
  await scene.afterRender();
}

function main() {
  const api = {
    setLayer: () => false, layers: () => ({}), setPlaying: () => {}, setProgress: () => {},
    afterRender: () => Promise.resolve(), background: null, frames: 0,
  };
  const root = document.documentElement;
  api.ready = (async () => {
    if (location.protocol === 'file:') throw new Error('opened from file://: open this report with: wsm view DIR');
    $('#source').textContent = `served at ${location.host}`;
    const [figures, scene] = await Promise.allSettled([loadFigures(), loadScene(api)]);
    const errors = [];
    if (figures.status === 'rejected') errors.push(`figures: ${figures.reason.message ?? figures.reason}`);
    else if (figures.value.length) errors.push(...figures.value);
    if (scene.status === 'rejected') {
      errors.push(`scene: ${scene.reason.message ?? scene.reason}`);
      if ($('#scene-message').hidden) sceneMessage(`The 3-D view could not be shown: ${scene.reason.message ?? scene.reason}`);
    }
    if (errors.length) {
      root.dataset.error = errors.join('; ');
      throw new Error(errors.join('; '));
    }
    return api;
  })();
  api.ready.then(() => { root.dataset.ready = 'true'; }, (e) => {
    root.dataset.ready = 'error';
    console.warn(`wsm viewer: ${e.message}`);
  });
  window.wsmViewer = api;
}

main();
