// What the browser tests of the page share: a daemon and Debian's Chromium driven by
// playwright-core, started once per test file, and probes of what the page draws and says.
//
//   CONNECT2D_SERVER_BINARY=build/release/bin/connect2d-server \
//   CONNECT2D_BROWSER_DEPS=build/release/tests/browser/node node tests/browser/page.test.mjs
//
// (ctest sets these, and installs the packages first: `ctest -L browser`.) With
// CONNECT2D_PAGE_DIR=client/web the page's files are served from that folder instead of the ones
// built into the daemon, to try a change to the page without building the daemon again.
//
// The page draws in display units (client/web/frame.js), which the SVG's data-frame attribute
// relates to the data: the probes take and give data coordinates where a test speaks of points,
// display units where it compares with the SVG.

import assert from 'node:assert/strict';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { after, before } from 'node:test';

import { toFrame } from '../../client/web/frame.js';
import { startDaemon } from '../js/daemon.mjs';

const SKIP = 77;  // SKIP_RETURN_CODE in CMakeLists.txt
const CHROMIUM = '/usr/bin/chromium';

if (!existsSync(CHROMIUM)) {
  console.log(`SKIP: ${CHROMIUM} not found; install Debian's chromium package (scripts/setup.sh does) to run the browser tests`);
  process.exit(SKIP);
}
let chromium;
try {
  const deps = process.env.CONNECT2D_BROWSER_DEPS ?? path.join(process.cwd(), 'node');
  chromium = createRequire(path.join(deps, 'package.json'))('playwright-core').chromium;
} catch (error) {
  console.log(`SKIP: playwright-core is not installed (${error.message}); ctest's browser.install puts it in the build tree`);
  process.exit(SKIP);
}

export const OUT = process.env.CONNECT2D_BROWSER_OUT ?? path.join(tmpdir(), 'connect2d-browser');
mkdirSync(OUT, { recursive: true });

// Waits for the page's asynchronous work (debounce, request, drawing): long enough on a loaded
// shared machine, and only ever a limit, never a measurement.
const SETTLE_MS = 30000;
// A sanitizer build of the daemon on a busy machine can take a while to start.
export const START_TIMEOUT_MS = 60000;

/** The daemon and the browser of the test file, once `useBrowser()` has started them. */
export const env = { daemon: null, context: null };
let profile;

/**
 * Starts the daemon and the browser before the file's tests and stops them after. `device`:
 * playwright context options (viewport, hasTouch, isMobile, deviceScaleFactor).
 */
export function useBrowser(device = {}) {
  before(async () => {
    env.daemon = await startDaemon({ startTimeoutMs: START_TIMEOUT_MS });
    profile = mkdtempSync(path.join(tmpdir(), 'connect2d-chromium-'));
    env.context = await launch(profile, device);
  });
  after(async () => {
    await env.context?.close();
    await env.daemon?.stop();
    if (profile) rmSync(profile, { recursive: true, force: true });
  });
}

function launch(folder, device) {
  return chromium.launchPersistentContext(folder, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1280, height: 860 },
    acceptDownloads: true,
    ...device,
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
}

// ---- helpers

/**
 * Opens the page and records what happens on it: console errors, uncaught exceptions, CSP
 * violations, requests to other origins, and every finished /v1/reconstruct* exchange.
 */
export async function open(url = env.daemon.url) {
  const page = await env.context.newPage();
  const seen = { errors: [], foreign: [], exchanges: [] };
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') seen.errors.push(`${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => seen.errors.push(e.message));
  // Exchanges are kept in the order of their requests, whatever order their bodies are read in:
  // the page draws the answer to its latest request, and an earlier one may finish later.
  const order = new Map();
  page.on('request', (r) => {
    if (!r.url().startsWith(new URL(url).origin) && !/^(data|blob):/.test(r.url())) seen.foreign.push(r.url());
    order.set(r, order.size);
  });
  page.on('response', async (r) => {
    if (!new URL(r.url()).pathname.startsWith('/v1/reconstruct')) return;
    try {
      const body = await r.json();
      const request = r.request().postData() && !r.url().includes('/image') ? r.request().postDataJSON() : null;
      seen.exchanges.push({ seq: order.get(r.request()), status: r.status(), url: r.url(), request, body });
      seen.exchanges.sort((a, b) => a.seq - b.seq);
    } catch {
      // aborted by the page (a newer change replaced it): no body
    }
  });
  const pageDir = process.env.CONNECT2D_PAGE_DIR;
  if (pageDir) {
    const files = new Set(readdirSync(pageDir));
    const types = { js: 'text/javascript', css: 'text/css', html: 'text/html' };
    await page.route((u) => files.has(u.pathname.slice(1) || 'index.html'), async (route) => {
      const name = new URL(route.request().url()).pathname.slice(1) || 'index.html';
      // The daemon's headers (its Content-Security-Policy) with the folder's file, which the
      // daemon may not have yet.
      const { headers } = await route.fetch({ url: new URL('/', route.request().url()).href }).then((r) => ({ headers: r.headers() }));
      delete headers['content-length'];
      delete headers['content-encoding'];
      await route.fulfill({ status: 200, headers, body: readFileSync(path.join(pageDir, name)), contentType: types[name.split('.').pop()] });
    });
  }
  await page.addInitScript(() => {
    window.__cspViolations = [];
    document.addEventListener('securitypolicyviolation', (e) => window.__cspViolations.push(e.violatedDirective));
  });
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]');
  return { page, seen };
}

/** Polls `probe` until it returns a truthy value; fails with `what` after SETTLE_MS. */
export async function until(probe, what) {
  const deadline = Date.now() + SETTLE_MS;
  let last;
  for (;;) {
    try {
      last = await probe();
      if (last) return last;
    } catch (error) {
      last = error;
    }
    if (Date.now() > deadline) assert.fail(`${what} (last: ${last instanceof Error ? last.message : JSON.stringify(last)})`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

/** The page's frame (data to display units), from the SVG's data-frame attribute. */
export async function frameOf(page) {
  const [cx, cy, scale, y] = (await page.getAttribute('#canvas', 'data-frame')).split(' ');
  return { cx: Number(cx), cy: Number(cy), scale: Number(scale), flipY: y === 'up' };
}

/** Display units of data point `p`. */
export async function displayOf(page, p) {
  return toFrame(p, await frameOf(page));
}

/**
 * The points drawn (display units) and the curves: for each, the element that draws it, its
 * vertices, whether it is a hole, its computed fill, and the marks of its ends. The points are
 * those the canvas last painted, each checked to have ink on the canvas at its place or in the
 * pixels next to it (up to 200 of them), so that a point listed but not painted fails.
 */
export async function drawing(page) {
  const frame = await frameOf(page);
  const d = await page.evaluate(() => {
    const pairs = (s) => s.trim().split(/\s+/).filter(Boolean).map((p) => p.split(',').map(Number));
    const centre = (c) => [Number(c.getAttribute('cx')), Number(c.getAttribute('cy'))];
    return {
      points: document.getElementById('raster').drawnPoints.map((p) => [p[0], p[1]]),
      curves: [...document.querySelectorAll('#layer-curves [data-curve]:not(.curve-end)')].map((el) => ({
        element: el.tagName,
        vertices: el.tagName === 'circle' ? [centre(el)] : pairs(el.getAttribute('points')),
        hole: el.classList.contains('hole'),
        fill: getComputedStyle(el).fill,
        ends: [...document.querySelectorAll(`#layer-curves .curve-end[data-curve="${el.dataset.curve}"]`)].map(centre),
      })),
      busy: !document.getElementById('busy').hidden,
    };
  });
  d.points = d.points.map((p) => toFrame(p, frame));
  const step = Math.max(1, Math.ceil(d.points.length / 200));
  const sample = d.points.filter((_, i) => i % step === 0);
  await copyRaster(page);
  const inked = await page.evaluate((display) => display.map((p) => {
    const svg = document.getElementById('canvas');
    const raster = document.getElementById('raster');
    const q = new DOMPoint(p[0], p[1]).matrixTransform(svg.getScreenCTM());
    const r = raster.getBoundingClientRect();
    const ratio = raster.width / r.width;
    const x = Math.floor((q.x - r.left) * ratio);
    const y = Math.floor((q.y - r.top) * ratio);
    if (x < 0 || y < 0 || x >= raster.width || y >= raster.height) return true;  // off the screen
    // Ink in the pixel or next to it: the probe's position goes through float32 layout.
    const around = window.__rasterCopy.getImageData(x - 1, y - 1, 3, 3).data;
    return around.some((v, i) => i % 4 === 3 && v > 0);
  }), sample);
  const missing = inked.indexOf(false);
  assert.equal(missing, -1, `point ${missing * step} is listed as drawn but not painted`);
  return d;
}

/**
 * Copies the page's canvas into one made for reading back (window.__rasterCopy): reading the
 * page's own canvas again and again makes Chromium warn that it was not made for that.
 */
function copyRaster(page) {
  return page.evaluate(() => {
    const raster = document.getElementById('raster');
    const copy = document.createElement('canvas');
    copy.width = raster.width;
    copy.height = raster.height;
    window.__rasterCopy = copy.getContext('2d', { willReadFrequently: true });
    window.__rasterCopy.drawImage(raster, 0, 0);
  });
}

/** The colour [r, g, b, a] the canvas paints at data point `p`. */
export async function rasterAt(page, p) {
  const [u, v] = await displayOf(page, p);
  await copyRaster(page);
  return page.evaluate(([x, y]) => {
    const svg = document.getElementById('canvas');
    const raster = document.getElementById('raster');
    const q = new DOMPoint(x, y).matrixTransform(svg.getScreenCTM());
    const r = raster.getBoundingClientRect();
    const ratio = raster.width / r.width;
    return [...window.__rasterCopy.getImageData(Math.floor((q.x - r.left) * ratio), Math.floor((q.y - r.top) * ratio), 1, 1).data];
  }, [u, v]);
}

/**
 * What the page paints in its SVG at data point `p`: the layer and the element on top there, or
 * null where no curve, stage or mark is. Hit testing follows what is painted, so a fill or a
 * segment that should not be there shows up here whatever element draws it.
 */
export async function paintedAt(page, p) {
  const [x, y] = await displayOf(page, p);
  return page.evaluate(([px, py]) => {
    const svg = document.getElementById('canvas');
    const q = new DOMPoint(px, py).matrixTransform(svg.getScreenCTM());
    // The page lets the pointer through its drawing to the SVG; the probe hit-tests what is
    // painted, as the SVG's default pointer-events do.
    const drawn = [...svg.querySelectorAll('*')];
    for (const e of drawn) e.style.pointerEvents = 'visiblePainted';
    const el = document.elementFromPoint(q.x, q.y);
    for (const e of drawn) e.style.pointerEvents = '';
    const layer = el?.closest('g[id^="layer-"]');
    return layer ? { layer: layer.id, element: el.tagName, class: el.getAttribute('class') } : null;
  }, [x, y]);
}

/**
 * Answers the page's /v1/reconstruct requests with `answer(request)` instead of the daemon, so that
 * what a test draws does not depend on the algorithm.
 */
export function stubReconstruct(page, answer) {
  return page.route((url) => url.pathname === '/v1/reconstruct', (route) => {
    const body = answer(route.request().postDataJSON());
    return route.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify(body) });
  });
}

/** An answer as the daemon gives it, for `curves` through `points`; with the stages when asked. */
export function answerOf(points, curves, request) {
  const edges = curves.flatMap((c) => {
    const ix = c.indices;
    const path = ix.slice(1).map((b, k) => [ix[k], b]);
    return c.closed ? [...path, [ix.at(-1), ix[0]]] : path;
  });
  const stages = { boundary_complex: edges, enclosing_boundary: edges, inflated_boundary: edges, sculptured_boundary: edges };
  return {
    curves,
    uncovered: [],
    duplicates: [],
    stats: { points: points.length, engine: 'cgal', times_ms: { total: 0.5 } },
    ...(request.options?.stages ? { stages } : {}),
  };
}

export const close = (a, b, eps = 2e-3) => Math.abs(a - b) <= eps;

/**
 * Waits until the page shows the answer of the last successful exchange for the points it draws,
 * and checks it vertex by vertex: each polygon has the curve's vertices, in the server's order,
 * compared in display units, where 2e-3 is far below a pixel.
 */
export async function expectDrawnAsAnswered(page, seen, { points } = {}) {
  return until(async () => {
    const d = await drawing(page);
    if (d.busy) return false;
    const last = seen.exchanges.filter((e) => e.status === 200).at(-1);
    if (!last) return false;
    const sent = points ?? last.request?.points ?? last.body.points;
    const frame = await frameOf(page);
    const shown = sent.map((p) => toFrame(p, frame));
    if (shown.length !== d.points.length || !shown.every((p, i) => close(p[0], d.points[i][0]) && close(p[1], d.points[i][1]))) {
      return false;
    }
    if (d.curves.length !== last.body.curves.length) return false;
    const unit = 1 / (await page.evaluate(() => document.getElementById('canvas').getScreenCTM().a));
    last.body.curves.forEach((curve, k) => {
      const { element, vertices, fill, ends } = d.curves[k];
      expectThinned(vertices, curve.indices.map((i) => shown[i]), unit, `curve ${k}`);
      // A closed curve is a polygon; an open one a polyline (no closing segment), unfilled, its
      // two ends marked; an open curve of one point a dot.
      if (curve.closed) {
        assert.equal(element, 'polygon', `closed curve ${k}`);
        assert.deepEqual(ends, [], `closed curve ${k} has no ends`);
      } else if (curve.indices.length === 1) {
        assert.equal(element, 'circle', `one-point curve ${k}`);
      } else {
        assert.equal(element, 'polyline', `open curve ${k}`);
        assert.equal(fill, 'none', `open curve ${k} is not filled`);
        assert.deepEqual(ends, [vertices[0], vertices.at(-1)], `open curve ${k}: its ends are marked`);
      }
    });
    return { drawn: d, answer: last.body, sent };
  }, 'the drawing never matched the last answer');
}

/**
 * Checks that `vertices` (display units) draw the curve through `points` (display units, in the
 * curve's order) as the page thins it at `unit` display units per pixel: every vertex drawn, in
 * order, the first and the last always; a point left out only where it lies within a pixel of
 * the vertex drawn before it. A curve whose points are a pixel or more apart has them all.
 */
function expectThinned(vertices, points, unit, what) {
  assert.ok(vertices.length <= points.length, `${what}: ${vertices.length} vertices for ${points.length} points`);
  let j = 0;
  let last = null;
  points.forEach((p, i) => {
    const v = vertices[j];
    const isDrawn = v && close(v[0], p[0]) && close(v[1], p[1]);
    const mustBe = i === 0 || i === points.length - 1 || points.length <= 3;
    if (isDrawn) {
      last = p;
      ++j;
      return;
    }
    assert.ok(!mustBe, `${what}: point ${i} (${p}) is not drawn, the vertex there is ${v}`);
    assert.ok(Math.abs(p[0] - last[0]) < unit && Math.abs(p[1] - last[1]) < unit, `${what}: point ${i} (${p}) left out, ${last} drawn before it`);
  });
  assert.equal(j, vertices.length, `${what}: every vertex is a point of the curve, in order`);
}

/** Waits until point `index` of the answered drawing is within 1.5 px of screen place `to`. */
export function untilPointAt(page, seen, index, to, what) {
  return until(async () => {
    const r = await expectDrawnAsAnswered(page, seen);
    const [sx, sy] = await screenOf(page, r.drawn.points[index]);
    return Math.hypot(sx - to[0], sy - to[1]) < 1.5 ? r : false;
  }, what);
}

export async function numbers(page) {
  return page.evaluate(() => Object.fromEntries([...document.querySelectorAll('.numbers [id^="n-"]')].map((el) => [el.id.replace(/^n-/, ''), el.textContent])));
}

/** The screen position of display point `p` of the drawing area (see displayOf()). */
export function screenOf(page, [x, y]) {
  return page.evaluate(([px, py]) => {
    const svg = document.getElementById('canvas');
    const q = new DOMPoint(px, py).matrixTransform(svg.getScreenCTM());
    return [q.x, q.y];
  }, [x, y]);
}

export async function canvasBox(page) {
  const box = await page.locator('#canvas').boundingBox();
  assert.ok(box && box.width > 300 && box.height > 300, `drawing area too small: ${JSON.stringify(box)}`);
  return box;
}

export async function clickPoints(page, fractions) {
  const box = await canvasBox(page);
  const clicked = [];
  for (const [fx, fy] of fractions) {
    const at = [box.x + fx * box.width, box.y + fy * box.height];
    await page.mouse.click(at[0], at[1]);
    clicked.push(at);
  }
  return clicked;
}

export function dropFile(page, { bytes, name, type }) {
  return page.evaluate(({ bytes, name, type }) => {
    const file = new File([new Uint8Array(bytes)], name, { type });
    const data = new DataTransfer();
    data.items.add(file);
    const zone = document.getElementById('drop-zone');
    zone.dispatchEvent(new DragEvent('dragover', { dataTransfer: data, bubbles: true, cancelable: true }));
    zone.dispatchEvent(new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }));
  }, { bytes: [...bytes], name, type });
}

export function paste(page, text) {
  return page.evaluate((t) => {
    const data = new DataTransfer();
    data.setData('text/plain', t);
    document.body.dispatchEvent(new ClipboardEvent('paste', { clipboardData: data, bubbles: true, cancelable: true }));
  }, text);
}

/** Clicks a download button and reads the file the page saved: { name, text }. */
export async function download(page, button) {
  const [file] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
  const where = path.join(OUT, file.suggestedFilename());
  await file.saveAs(where);
  return { name: file.suggestedFilename(), text: readFileSync(where, 'utf8') };
}

export function svgParses(page, text) {
  return page.evaluate((t) => !new DOMParser().parseFromString(t, 'image/svg+xml').querySelector('parsererror'), text);
}

export async function expectClean(page, seen) {
  assert.deepEqual(seen.errors, [], 'console errors and warnings');
  assert.deepEqual(seen.foreign, [], 'requests to other origins');
  assert.deepEqual(await page.evaluate(() => window.__cspViolations), [], 'Content-Security-Policy violations');
}

