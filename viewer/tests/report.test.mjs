// SPDX-License-Identifier: BSD-3-Clause
// Browser test of an export's report: serves DIR with `wsm view DIR --port 0`, opens the report
// in Debian's chromium through playwright-core and checks that
//  - the server answers as a static file server should (types, lengths, 404, no way out of DIR,
//    an idle connection does not hold up the others);
//  - the page loads with no console error, page error or failed request, and says it is ready;
//  - the 3-D view is not blank, and hiding a layer changes it (and showing it again restores it);
//  - the layer checkboxes match the layers scene.glb has;
//  - the stage table shows every number of timings.csv as the viewer formats it (1 decimal);
//  - the objects, the plan status and the camera images (with their detection overlays) are shown;
//  - opened from file://, the page says to open it with wsm view DIR.
// Usage: node report.test.mjs DIR [WSM]   (WSM: the wsm executable; default $WSM, else wsm on PATH)
// Exit status: 0 passed, 1 failed, 77 skipped (no /usr/bin/chromium or no playwright-core).
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';

const CHROMIUM = process.env.WSM_CHROMIUM || '/usr/bin/chromium';
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run'];
const LAYERS = ['planes', 'objects', 'octree_occupied', 'octree_unknown', 'octree_empty', 'points', 'grasps',
  'path', 'robot'];
const DEFAULT_OFF = ['octree_unknown', 'octree_empty'];  // unknown space hides the rest when shown
const SKIP = 77;

const [dirArg, wsmArg] = process.argv.slice(2);
if (!dirArg) {
  console.error('usage: node report.test.mjs DIR [WSM]');
  process.exit(2);
}
const dir = path.resolve(dirArg);
const wsm = wsmArg || process.env.WSM || 'wsm';

let failures = 0;
let passes = 0;
function check(condition, what, detail = '') {
  if (condition) {
    passes += 1;
    console.log(`ok: ${what}`);
  } else {
    failures += 1;
    console.log(`FAILED: ${what}${detail ? `: ${detail}` : ''}`);
  }
  return condition;
}
class Fatal extends Error {}
function require_(condition, what, detail = '') {
  if (!check(condition, what, detail)) throw new Fatal(what);
}

// ---- inputs, read independently of the viewer ----------------------------------------------

/** timings.csv as [{scope, stage, ms}] (the header names the columns). */
function readTimings(file) {
  const lines = fs.readFileSync(file, 'utf8').split(/\r?\n/).filter((l) => l.trim());
  const header = lines[0].split(',').map((s) => s.trim());
  const [s, t, m] = ['scope', 'stage', 'ms'].map((n) => header.indexOf(n));
  if (s < 0 || t < 0 || m < 0) throw new Fatal(`timings.csv header is "${lines[0]}", not scope,stage,ms`);
  return lines.slice(1).map((l) => l.split(',').map((x) => x.trim())).map((f) => ({ scope: f[s], stage: f[t], ms: Number(f[m]) }));
}

/** The JSON chunk of a .glb (glTF 2.0 binary: 12-byte header, then chunks). */
function readGlbJson(file) {
  const b = fs.readFileSync(file);
  if (b.readUInt32LE(0) !== 0x46546c67) throw new Fatal(`${file} is not a .glb (magic)`);
  const length = b.readUInt32LE(12);
  if (b.readUInt32LE(16) !== 0x4e4f534a) throw new Fatal(`${file}: first chunk is not JSON`);
  return JSON.parse(b.subarray(20, 20 + length).toString('utf8'));
}

/** Decodes an 8-bit RGB or RGBA, non-interlaced PNG (what chromium's screenshots are). */
function decodePng(buf) {
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error('not a PNG');
  let pos = 8;
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('latin1', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      const [depth, colour, , , interlace] = data.subarray(8, 13);
      if (depth !== 8 || interlace !== 0 || (colour !== 2 && colour !== 6)) {
        throw new Error(`PNG depth ${depth} colour type ${colour} interlace ${interlace} not handled`);
      }
      channels = colour === 6 ? 4 : 3;
    } else if (type === 'IDAT') {
      idat.push(data);
    }
    pos += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = Buffer.alloc(width * height * 4);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? line[i - channels] : 0;
      const b = prev[i];
      const c = i >= channels ? prev[i - channels] : 0;
      let add = 0;
      if (filter === 1) add = a;
      else if (filter === 2) add = b;
      else if (filter === 3) add = (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        add = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      line[i] = (line[i] + add) & 0xff;
    }
    for (let x = 0; x < width; x++) {
      out[(y * width + x) * 4] = line[x * channels];
      out[(y * width + x) * 4 + 1] = line[x * channels + 1];
      out[(y * width + x) * 4 + 2] = line[x * channels + 2];
      out[(y * width + x) * 4 + 3] = channels === 4 ? line[x * channels + 3] : 255;
    }
    prev = line;
  }
  return { width, height, data: out };
}

const TOLERANCE = 12;  // per channel: antialiasing and rounding, not content

function countDiffering(img, rgb) {
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    if (Math.abs(img.data[i] - rgb[0]) > TOLERANCE || Math.abs(img.data[i + 1] - rgb[1]) > TOLERANCE ||
        Math.abs(img.data[i + 2] - rgb[2]) > TOLERANCE) n++;
  }
  return n;
}

function countChanged(a, b) {
  if (a.width !== b.width || a.height !== b.height) return a.width * a.height;
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    if (Math.abs(a.data[i] - b.data[i]) > TOLERANCE || Math.abs(a.data[i + 1] - b.data[i + 1]) > TOLERANCE ||
        Math.abs(a.data[i + 2] - b.data[i + 2]) > TOLERANCE) n++;
  }
  return n;
}

// ---- the server ------------------------------------------------------------------------------

/** Starts `wsm view DIR --port 0`; resolves with {child, url} once it printed its address. */
function startServer() {
  return new Promise((resolve, reject) => {
    const child = spawn(wsm, ['view', dir, '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    const timer = setTimeout(() => reject(new Fatal(`wsm view printed no address in 20 s (stderr: ${err})`)), 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/^(http:\/\/127\.0\.0\.1:\d+\/report\.html)\s*$/m);
      if (m) {
        clearTimeout(timer);
        resolve({ child, url: m[1] });
      }
    });
    child.stderr.on('data', (d) => { err += d; });
    child.on('error', (e) => { clearTimeout(timer); reject(new Fatal(`cannot run ${wsm}: ${e.message}`)); });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Fatal(`wsm view exited with ${code}: ${err.trim()}`)); });
  });
}

/** One raw HTTP/1.1 request (no URL normalization, so that "/../x" reaches the server as is). */
function rawRequest(port, method, target) {
  return new Promise((resolve, reject) => {
    const socket = net.connect(port, '127.0.0.1');
    const chunks = [];
    socket.setTimeout(10000, () => { socket.destroy(); reject(new Error(`${method} ${target}: timeout`)); });
    socket.on('connect', () => socket.write(`${method} ${target} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n`));
    socket.on('data', (d) => chunks.push(d));
    socket.on('error', reject);
    socket.on('end', () => {
      const text = Buffer.concat(chunks);
      const headEnd = text.indexOf('\r\n\r\n');
      const head = text.subarray(0, headEnd).toString('latin1').split('\r\n');
      const status = Number(head[0].split(' ')[1]);
      const headers = Object.fromEntries(head.slice(1).map((l) => [l.slice(0, l.indexOf(':')).toLowerCase(), l.slice(l.indexOf(':') + 1).trim()]));
      resolve({ status, headers, body: text.subarray(headEnd + 4) });
    });
  });
}

async function checkServer(port) {
  const glb = await rawRequest(port, 'HEAD', '/scene.glb');
  check(glb.status === 200 && glb.headers['content-type'] === 'model/gltf-binary' &&
        Number(glb.headers['content-length']) === fs.statSync(path.join(dir, 'scene.glb')).size && glb.body.length === 0,
  'HEAD /scene.glb: 200, model/gltf-binary, its size, no body', JSON.stringify(glb.headers));
  const csv = await rawRequest(port, 'GET', '/timings.csv');
  check(csv.status === 200 && csv.headers['content-type'].startsWith('text/csv') &&
        csv.body.equals(fs.readFileSync(path.join(dir, 'timings.csv'))), 'GET /timings.csv: 200, text/csv, the file');
  const js = await rawRequest(port, 'HEAD', '/viewer/wsm-viewer.js');
  check(js.status === 200 && js.headers['content-type'].startsWith('text/javascript'), 'viewer/wsm-viewer.js is text/javascript');
  check((await rawRequest(port, 'GET', '/no-such-file.json')).status === 404, 'a missing file is 404');
  for (const target of ['/../report.html', '/viewer/../../report.html', '/%2e%2e/report.html']) {
    check((await rawRequest(port, 'GET', target)).status === 403, `${target} is refused (403)`);
  }
  check((await rawRequest(port, 'POST', '/report.html')).status === 405, 'POST is 405');
}

// ---- the browser -----------------------------------------------------------------------------

async function screenshot(page) {
  return decodePng(await page.locator('#viewport canvas').screenshot());
}

async function main() {
  if (!fs.existsSync(CHROMIUM)) {
    console.log(`SKIP: ${CHROMIUM} is missing (apt-get install chromium; scripts/install-deps does)`);
    return SKIP;
  }
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch {
    console.log('SKIP: playwright-core is missing from viewer/node_modules (run npm ci in viewer/)');
    return SKIP;
  }
  for (const f of ['report.html', 'scene.glb', 'summary.json', 'timings.csv']) {
    require_(fs.existsSync(path.join(dir, f)), `${dir} has ${f}`);
  }
  const timings = readTimings(path.join(dir, 'timings.csv'));
  const summary = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8'));
  const gltf = readGlbJson(path.join(dir, 'scene.glb'));
  const glbLayers = new Set((gltf.nodes ?? []).map((n) => n.extras?.layer).filter(Boolean));

  const { child, url } = await startServer();
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'wsm-viewer-chromium-'));
  let context;
  // A connection that opens and says nothing must not hold up the page's requests.
  const idle = net.connect(Number(new URL(url).port), '127.0.0.1');
  idle.on('error', () => {});
  try {
    await checkServer(Number(new URL(url).port));
    context = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS,
      viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1,
    });
    const page = await context.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
    page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
    page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} ${r.failure()?.errorText ?? ''}`));
    page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`); });

    await page.goto(url, { waitUntil: 'load', timeout: 60000 });
    await page.waitForFunction(() => document.documentElement.dataset.ready, null, { timeout: 120000 });
    const ready = await page.evaluate(() => [document.documentElement.dataset.ready, document.documentElement.dataset.error]);
    require_(ready[0] === 'true', 'the report says it is ready (scene loaded, first frame drawn)', `data-ready=${ready[0]}: ${ready[1]}`);

    // Still pictures from here on: stop the marker on the path.
    await page.evaluate(() => { window.wsmViewer.setPlaying(false); return window.wsmViewer.afterRender(); });
    const background = await page.evaluate(() => window.wsmViewer.background);
    const bg = [1, 3, 5].map((i) => parseInt(background.slice(i, i + 2), 16));
    const first = await screenshot(page);
    const drawn = countDiffering(first, bg);
    const total = first.width * first.height;
    check(drawn > 0.01 * total, 'the 3-D view is not blank (> 1 % of its pixels are not the background)',
      `${drawn} of ${total} pixels`);
    console.log(`   ${(100 * drawn / total).toFixed(1)} % of ${first.width} x ${first.height} pixels drawn`);

    // The layer checkboxes: enabled exactly for the layers the glb has; empty cells off at first.
    const boxes = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#layers input[data-layer]')]
      .map((i) => [i.dataset.layer, { enabled: !i.disabled, checked: i.checked }])));
    for (const layer of LAYERS) {
      const present = glbLayers.has(layer);
      check(boxes[layer] && boxes[layer].enabled === present &&
            (!present || boxes[layer].checked === !DEFAULT_OFF.includes(layer)),
      `layer ${layer}: checkbox ${present ? `enabled, ${DEFAULT_OFF.includes(layer) ? 'off' : 'on'}` : 'disabled'}`,
      JSON.stringify(boxes[layer]));
    }
    // Hiding a layer changes the picture (objects, else planes: objects may sit inside the
    // occupied cells), and showing it again restores it.
    const toggles = ['objects', 'planes'].filter((l) => glbLayers.has(l));
    check(toggles.length > 0, 'scene.glb has an objects or planes layer to toggle');
    const results = [];
    for (const layer of toggles) {
      const box = page.locator(`input[data-layer=${layer}]`);
      const hide = page.evaluate(() => window.wsmViewer.afterRender());
      await box.click();
      await hide;
      const changed = countChanged(first, await screenshot(page));
      const show = page.evaluate(() => window.wsmViewer.afterRender());
      await box.click();
      await show;
      const back = countChanged(first, await screenshot(page));
      results.push({ layer, changed, back });
      console.log(`   hiding ${layer}: ${changed} pixels changed; shown again: ${back} differ`);
      if (changed >= Math.max(20, 0.0005 * total)) break;
    }
    const toggled = results.find((r) => r.changed >= Math.max(20, 0.0005 * total));
    if (toggles.length > 0) {
      check(toggled !== undefined, `hiding layer ${toggles.join(' or ')} changes the picture`, JSON.stringify(results));
      check(results.every((r) => r.back <= Math.max(r.changed / 10, 0.0005 * total)), 'showing the layer again restores the picture',
        JSON.stringify(results));
    }

    // The gripper's path: a marker that moves along it.
    if ((gltf.nodes ?? []).some((n) => n.name === 'path:tcp')) {
      check(await page.locator('#path-play').isEnabled(), 'path:tcp: the play/pause button is enabled');
      const start = await screenshot(page);
      await page.evaluate(() => { window.wsmViewer.setProgress(0.5); return window.wsmViewer.afterRender(); });
      const half = await screenshot(page);
      check(countChanged(start, half) > 0, 'the marker moves along path:tcp', 'the same picture at 0 and 0.5');
      await page.evaluate(() => { window.wsmViewer.setProgress(0); return window.wsmViewer.afterRender(); });
    }

    // The stage table: every number of timings.csv, formatted as the viewer does (1 decimal).
    const cells = await page.evaluate(() => [...document.querySelectorAll('#stage-table td[data-scope][data-stage]')]
      .map((td) => [td.dataset.scope, td.dataset.stage, td.textContent.trim()]));
    const shown = new Map(cells.map(([s, t, v]) => [`${s}\t${t}`, v]));
    let wrong = [];
    for (const { scope, stage, ms } of timings) {
      const want = ms.toFixed(1);
      const got = shown.get(`${scope}\t${stage}`);
      if (got !== want) wrong.push(`${scope}/${stage}: shows ${got === undefined ? 'nothing' : `"${got}"`}, timings.csv ${want}`);
    }
    check(timings.length > 0 && wrong.length === 0, `the stage table shows all ${timings.length} numbers of timings.csv`,
      wrong.slice(0, 5).join('; '));
    const scopes = [...new Set(timings.map((r) => r.scope))];
    const stages = [...new Set(timings.map((r) => r.stage))];
    check(cells.length === scopes.length * stages.length, 'the stage table has a cell per stage and scope',
      `${cells.length} cells, ${stages.length} stages x ${scopes.length} scopes`);
    const header = await page.evaluate(() => [...document.querySelectorAll('#stage-table thead th[data-scope]')].map((th) => th.dataset.scope));
    const tail = header.filter((s) => s === 'mean' || s === 'model');
    check(header.slice(header.length - tail.length).join() === tail.join() &&
          tail.join() === ['mean', 'model'].filter((s) => scopes.includes(s)).join(), 'the views come first, then mean, then model',
    header.join(' '));

    // Objects and the plan.
    const objects = Array.isArray(summary.objects) ? summary.objects : [];
    const rows = await page.locator('#objects-table tbody tr[data-object-id]').count();
    check(rows === objects.length, `the objects table has the ${objects.length} objects of summary.json`, `${rows} rows`);
    if (objects.some((o) => o.error_vs_truth)) {
      const errorsShown = await page.locator('#objects-table td.error').allTextContents();
      check(errorsShown.some((t) => t.trim() !== ''), 'the errors against the truth are shown');
    }
    if (summary.plan) {
      const status = await page.locator('#plan-status').textContent();
      check(status.includes(summary.plan.success ? 'success' : 'failed'), 'the plan status is shown', status);
    }

    // Camera views: images loaded, with the detection boxes on their canvas.
    const views = Array.isArray(summary.views) ? summary.views : [];
    const withImage = views.filter((v) => v.image);
    if (withImage.length) {
      const images = await page.evaluate(() => [...document.querySelectorAll('#views figure[data-view]')].map((f) => {
        const img = f.querySelector('img');
        const canvas = f.querySelector('canvas');
        return { view: f.dataset.view, loaded: Boolean(img && img.complete && img.naturalWidth > 0),
          canvas: Boolean(canvas && img && canvas.width === img.naturalWidth), boxes: canvas?.dataset.boxes };
      }));
      const loaded = images.filter((i) => i.loaded && i.canvas);
      check(loaded.length >= 1, 'at least one camera image loaded, with its detection overlay', JSON.stringify(images));
      for (const v of withImage) {
        const shownView = images.find((i) => i.view === v.name);
        const n = Array.isArray(v.detections) ? v.detections.length : 0;
        check(shownView && shownView.loaded && shownView.boxes === String(n), `view ${v.name}: image and ${n} boxes`, JSON.stringify(shownView));
      }
    } else {
      console.log('   (summary.json names no camera image)');
    }

    check(errors.length === 0, 'no console errors, page errors or failed requests', errors.join(' | '));

    // Opened as a file, the page says how to open it instead.
    const filePage = await context.newPage();
    await filePage.goto(`file://${path.join(dir, 'report.html')}`, { waitUntil: 'load' });
    await filePage.waitForFunction(() => !document.getElementById('message').hidden, null, { timeout: 10000 }).catch(() => {});
    const message = (await filePage.locator('#message').textContent()) ?? '';
    check(/open this report with: wsm view DIR/i.test(message), 'from file:// the page says: open this report with: wsm view DIR', message);
  } finally {
    idle.destroy();
    if (context) await context.close().catch(() => {});
    child.kill('SIGTERM');
    await new Promise((resolve) => { if (child.exitCode !== null) resolve(); else child.on('exit', resolve); });
    check(child.exitCode === 0, 'wsm view stops on SIGTERM with status 0', `exit ${child.exitCode} signal ${child.signalCode}`);
    fs.rmSync(profile, { recursive: true, force: true });
  }
  return failures === 0 ? 0 : 1;
}

let code;
try {
  code = await main();
} catch (e) {
  if (!(e instanceof Fatal)) console.log(`FAILED: ${e.stack ?? e}`);
  code = 1;
}
if (code !== SKIP) console.log(`report test: ${passes} passed, ${failures + (code !== 0 && failures === 0 ? 1 : 0)} failed`);
process.exit(code);
