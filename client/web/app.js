// The page served at / by connect2d-server: draw points, see the boundary the server finds
// through them. Everything goes through the JavaScript client in /js/connect2d.js.

import { createClient, Connect2DError, polygons, toGeoJSON } from '/js/connect2d.js';
import { examples, makeExample } from './shapes.js';
import { parsePoints, PointFileError } from './pointfile.js';
import { STAGES, curveElements, edgePath, holes, standaloneSvg, svgElement, thinned } from './drawing.js';
import { IDENTITY_FRAME, displayPositions, fitFrame, fromFrame, pointedAt, refitFrame, toFrame } from './frame.js';
import { Raster } from './raster.js';
import { attachTouch } from './touch.js';
import { STEPS, stepCaption } from './steps.js';
import { DELAUNAY_LIMIT, delaunayEdges } from './delaunay.js';

// Wait this long after the last change before asking the server: a drag sends a few requests per
// second rather than one per mouse event.
const DEBOUNCE_MS = 60;
// How close (in screen pixels) a click must be to a point to grab it.
const HIT_RADIUS_PX = 9;
const IMAGE_TYPES = /^image\/(png|jpeg|bmp|x-ms-bmp|tiff|webp)$/;
const IMAGE_NAMES = /\.(png|jpe?g|bmp|tiff?|webp)$/i;

const $ = (id) => document.getElementById(id);

const ui = {
  svg: $('canvas'),
  stageLayer: $('layer-stages'),
  curveLayer: $('layer-curves'),
  uncoveredLayer: $('layer-uncovered'),
  cursor: $('cursor'),
  selected: $('selected-point'),
  announce: $('announce'),
  empty: $('empty-state'),
  busy: $('busy'),
  hint: $('hint'),
  readout: $('readout'),
  undo: $('undo'),
  redo: $('redo'),
  stagePrev: $('stage-prev'),
  stageNext: $('stage-next'),
  stageCaption: $('stage-caption'),
  message: $('message'),
  messageText: $('message-text'),
  messageCode: $('message-code'),
  mode: $('mode'),
  delaunay: $('delaunay'),
  showPoints: $('show-points'),
  showUncovered: $('show-uncovered'),
  showDelaunay: $('show-delaunay'),
  delaunayNote: $('delaunay-note'),
  delaunayLayer: $('layer-delaunay'),
  stageToggles: Object.fromEntries(STAGES.map((s) => [s.key, $(`show-${s.cls}`)])),
  examples: $('examples'),
  fileInput: $('file-input'),
  imageMethod: $('image-method'),
  imageInvert: $('image-invert'),
  pointsText: $('points-text'),
  tokenSection: $('token-section'),
  panelToggle: $('panel-toggle'),
  panelBody: $('panel-body'),
  tokenForm: $('token-form'),
  tokenInput: $('token'),
  numbers: Object.fromEntries(
    ['points', 'curves', 'closed', 'open', 'uncovered', 'engine', 'server-ms', 'round-trip-ms', 'length'].map((k) => [k, $(`n-${k}`)]),
  ),
  stageTimes: $('stage-times'),
  server: $('server-status'),
};

const EMPTY_VIEW = { x: -400, y: -260, width: 800, height: 520 };
const raster = new Raster($('raster'));

// What the page shows. `points` are data coordinates: y up for point sets, y down (pixels) for a
// picture, drawn flipped accordingly.
const state = {
  points: [],
  flipY: true,
  picture: null,  // { blob, url, width, height, name } while a picture is the source
  pictureIsSource: false,  // true until the sampled points are edited
  result: null,
  sentPoints: [],  // the points the result is for
  resultMode: 'single',  // the mode the result was asked in
  frame: IDENTITY_FRAME,  // data to display units (frame.js)
  box: { ...EMPTY_VIEW },  // the view, in display units
  cursor: null,  // keyboard cursor, display coordinates
  selected: -1,  // the point picked up with the keyboard, moved by the arrow keys
  step: -1,  // the stage shown alone while stepping through them (STEPS), or -1
  token: sessionStorage.getItem('connect2d-token') ?? '',
};

let client = makeClient();
let pending = null;  // AbortController of the request in flight
let timer = 0;
let generation = 0;  // bumps with every change: answers to older states are dropped

function makeClient() {
  return createClient({
    baseUrl: '',
    token: state.token || undefined,
    timeoutMs: 60000,
    retries: 2,
    fetch: sendThenDraw,
  });
}

// A large point set is sent first and drawn while the server works on it: drawing 50,000 points
// before the request would add its time to the wait for the curve.
const DRAW_AFTER_SENDING = 5000;
let drawWhenSent = false;

const whenIdle = (task) => (window.requestIdleCallback ? requestIdleCallback(task, { timeout: 500 }) : setTimeout(task, 150));

function sendThenDraw(...request) {
  const answer = fetch(...request);
  if (drawWhenSent) {
    drawWhenSent = false;
    // Once the browser is idle: right after fetch() it is still handing the body over.
    whenIdle(renderPoints);
  }
  return answer;
}

// ---------------------------------------------------------------------------------------------
// Requests

function options() {
  return {
    delaunay: ui.delaunay.value,
    stages: state.step >= 0 || STAGES.some((s) => ui.stageToggles[s.key].checked),
  };
}

function schedule(immediately = false) {
  generation++;
  clearTimeout(timer);
  if (immediately) run();
  else timer = setTimeout(run, DEBOUNCE_MS);
}

// The view in the address, so that it can be shared: the points (up to URL_POINTS of them, every
// digit), the mode, the engine and which way y points. A picture is not put there.
const URL_POINTS = 2000;

// Written a while after the last change: the browser stores every address it is given, and one of
// 2,000 points costs its main thread about a tenth of a second, in the middle of the request.
const URL_SAVE_MS = 400;
let urlTimer = 0;

function saveToUrlSoon() {
  clearTimeout(urlTimer);
  urlTimer = setTimeout(saveToUrl, URL_SAVE_MS);
}

function saveToUrl() {
  const params = new URLSearchParams();
  if (!state.pictureIsSource && state.points.length > 0 && state.points.length <= URL_POINTS) {
    params.set('mode', ui.mode.value);
    if (ui.delaunay.value !== 'auto') params.set('delaunay', ui.delaunay.value);
    if (!state.flipY) params.set('y', 'down');
    params.set('points', state.points.map(([x, y]) => `${x},${y}`).join(';'));
  }
  const hash = params.toString();
  if (hash !== location.hash.slice(1)) history.replaceState(null, '', hash ? `#${hash}` : location.pathname + location.search);
}

// The view a shared address holds, or false when it holds none (or nothing that reads as one).
function loadFromUrl() {
  const params = new URLSearchParams(location.hash.slice(1));
  const text = params.get('points');
  if (!text) return false;
  const points = text.split(';').map((pair) => pair.split(',').map(Number));
  if (!points.every((p) => p.length === 2 && p.every(Number.isFinite))) {
    showMessage('The address holds points that are not numbers; they were left out', 'bad_url');
    return false;
  }
  const mode = params.get('mode');
  if ([...ui.mode.options].some((o) => o.value === mode)) ui.mode.value = mode;
  const engine = params.get('delaunay');
  if ([...ui.delaunay.options].some((o) => o.value === engine)) ui.delaunay.value = engine;
  setPoints(points, { flipY: params.get('y') !== 'down', record: false });
  return true;
}

async function run() {
  saveToUrlSoon();
  pending?.abort();
  const controller = new AbortController();
  pending = controller;
  const mine = generation;
  const points = state.points.slice();
  const mode = ui.mode.value;
  // One or two points are a curve only in curves mode; the other modes need three.
  const needed = mode === 'curves' ? 1 : 3;
  showHint(!state.pictureIsSource && points.length > 0 && points.length < needed
    ? `${points.length === 1 ? 'One point' : 'Two points'}: add ${needed - points.length} more for a closed curve (curves mode joins one or two)`
    : '');
  if (!state.pictureIsSource && points.length < needed) {
    state.result = null;
    state.sentPoints = points;
    ui.busy.hidden = true;
    render();
    showNumbers(null, null);
    if (points.length > 0) hideMessage();
    return;
  }
  ui.busy.hidden = false;
  const started = performance.now();
  try {
    let result;
    if (state.pictureIsSource) {
      result = await client.reconstructImage(state.picture.blob, {
        mode,
        method: ui.imageMethod.value,
        invert: ui.imageInvert.checked,
        stages: options().stages,
        signal: controller.signal,
      });
    } else {
      result = await client.reconstruct(points, { mode, ...options(), signal: controller.signal });
    }
    const roundTrip = performance.now() - started;
    if (mine !== generation) return;
    if (state.pictureIsSource) {
      state.points = result.points.map((p) => [p[0], p[1]]);
      state.picture.width = result.image.width;
      state.picture.height = result.image.height;
      setFrame(fitFrame([[-0.5, -0.5], [result.image.width - 0.5, result.image.height - 0.5]], false, 1));
      state.sentPoints = state.points.slice();
    } else {
      state.sentPoints = points;
    }
    state.result = result;
    state.resultMode = result.mode ?? mode;  // a picture's answer names the mode it used
    setServerState(true);
    hideMessage();
    // A point set's points are drawn already; a picture's arrive with the answer.
    if (state.pictureIsSource) {
      render();
    } else {
      renderResult();
      updateDownloads();
    }
    showNumbers(result, roundTrip);
    // After the curve is on the screen: the hint measures every edge.
    setTimeout(() => {
      if (state.result !== result) return;
      const hint = resultHint(result);
      showHint(hint);
      announce(`${describeResult(result)}${hint ? `. ${hint}` : ''}`);
    });
  } catch (error) {
    if (controller.signal.aborted || error?.code === 'aborted') return;
    if (mine !== generation) return;
    state.result = null;
    render();
    showNumbers(null, null);
    // No answer at all: the header says so instead of the last health check's "server ok".
    // A deadline rejects with a DOMException named TimeoutError (code timeout), as fetch's does.
    if ((error instanceof Connect2DError && error.status === 0 && error.code === 'network_error') || error?.code === 'timeout') {
      setServerState(false);
    } else if (error instanceof Connect2DError && error.status > 0) {
      setServerState(true);
    }
    showError(error);
  } finally {
    if (pending === controller) {
      pending = null;
      ui.busy.hidden = true;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Messages

function showError(error) {
  if (error instanceof Connect2DError) {
    if (error.status === 401) {
      ui.tokenSection.hidden = false;
      showControls(true);
      showMessage(
        state.token
          ? `The server refused the token: ${error.message}. Enter the right one below.`
          : `This server needs a bearer token: ${error.message}. Enter it below.`,
        error.code,
      );
      ui.tokenInput.focus();
      return;
    }
    const where = error.details && typeof error.details === 'object' ? describeDetails(error.details) : '';
    const status = error.status ? ` (HTTP ${error.status})` : '';
    showMessage(`${error.message}${where}${status}`, error.code);
    return;
  }
  if (error instanceof PointFileError) {
    showMessage(`Could not read the points: ${error.message}`, 'bad_file');
    return;
  }
  // The client's DOMExceptions (a deadline: TimeoutError) carry its code.
  showMessage(String(error?.message ?? error), typeof error?.code === 'string' ? error.code : 'error');
}

function describeDetails(details) {
  const parts = [];
  if (details.field !== undefined) parts.push(`field ${details.field}`);
  if (details.index !== undefined) parts.push(`point ${details.index}`);
  if (details.parameter !== undefined) parts.push(`parameter ${details.parameter}`);
  return parts.length ? ` — ${parts.join(', ')}` : '';
}

function showMessage(text, code, kind = 'error') {
  ui.messageText.textContent = text;
  ui.messageCode.textContent = code ?? '';
  ui.messageCode.hidden = !code;
  ui.message.dataset.kind = kind;
  ui.message.hidden = false;
}

function hideMessage() {
  ui.message.hidden = true;
}

// What the user should know about an answer that the drawing alone does not say.
function resultHint(result) {
  const parts = [];
  const uncovered = result.uncovered?.length ?? 0;
  const outliers = result.outliers?.length ?? 0;
  if (uncovered > 0) {
    parts.push(`${uncovered} point${uncovered === 1 ? '' : 's'} could not be put on a curve (ringed): the sampling may be too uneven there`);
  }
  if (outliers > 0) {
    parts.push(`${outliers} stray point${outliers === 1 ? '' : 's'} far from every curve left off the curves`);
  }
  const long = longEdges(result);
  if (long > 0) {
    parts.push(`${long} edge${long === 1 ? ' is' : 's are'} over ${LONG_EDGE} times the usual length: the sampling may be too uneven there`);
  }
  return parts.join('; ');
}

// An edge this many times the median edge of the answer is a jump over a gap in the samples.
const LONG_EDGE = 6;

// How many curve edges are that long, when there are enough points for a median to mean something.
// Measured in display units, which scale every length alike and cannot overflow as the
// differences of coordinates near 1e308 do.
function longEdges(result) {
  const { xy } = resultInFrame();
  const lengths = [];
  for (const curve of result.curves) {
    const n = curve.indices.length;
    for (let k = 0; k + (curve.closed ? 0 : 1) < n; ++k) {
      const a = curve.indices[k];
      const b = curve.indices[(k + 1) % n];
      if (2 * Math.max(a, b) >= xy.length) continue;
      const dx = xy[2 * a] - xy[2 * b];
      const dy = xy[2 * a + 1] - xy[2 * b + 1];
      lengths.push(Math.sqrt(dx * dx + dy * dy));
    }
  }
  if (lengths.length < 20) return 0;
  const sorted = Float64Array.from(lengths).sort();
  const median = sorted[Math.floor(sorted.length / 2)];
  return median > 0 ? lengths.filter((l) => l > LONG_EDGE * median).length : 0;
}

// The answer in words, for the live region that screen readers speak.
function describeResult(result) {
  const n = result.curves.length;
  const open = result.curves.filter((c) => c.closed === false).length;
  const kinds = open === 0 ? 'closed ' : open === n ? 'open ' : '';
  const split = kinds ? '' : ` (${n - open} closed, ${open} open)`;
  const points = result.stats?.points ?? state.sentPoints.length;
  const uncovered = result.uncovered?.length ?? 0;
  return `${n} ${kinds}curve${n === 1 ? '' : 's'}${split} through ${points} points`
    + (uncovered ? `, ${uncovered} not on any curve` : '');
}

function announce(text) {
  ui.announce.textContent = text;
}

function showHint(text) {
  ui.hint.textContent = text;
  ui.hint.hidden = !text;
}

function setServerState(answering) {
  ui.server.textContent = answering ? 'server ok' : 'server unreachable';
  ui.server.dataset.state = answering ? 'ok' : 'down';
}

// ---------------------------------------------------------------------------------------------
// Drawing

// The view: state.box (display units of state.frame) shown in the drawing area as the SVG's
// viewBox with preserveAspectRatio="xMidYMid meet", and the canvas under it painted the same way.
// Screen position (CSS px from the area's top left) = display * k + offset.
function viewTransform() {
  const b = state.box;
  const width = ui.svg.clientWidth || 1;
  const height = ui.svg.clientHeight || 1;
  const k = Math.min(width / b.width, height / b.height);
  return { k, ox: (width - b.width * k) / 2 - b.x * k, oy: (height - b.height * k) / 2 - b.y * k };
}

function pixelsPerUnit() {
  return viewTransform().k || 1;
}

// Display units that would be too coarse (zoomed far in) or too large (far out) for the browser's
// float32 geometry: draw in a frame fitted to the view instead.
function keepFrameFine() {
  const size = Math.max(state.box.width, state.box.height);
  if (size > 20 && size < 1e5) return;
  const old = state.frame;
  const next = refitFrame(old, state.box);
  if (state.cursor) state.cursor = toFrame(fromFrame(state.cursor, old), next.frame);
  state.frame = next.frame;
  state.box = next.box;
  renderResult();
}

function setFrame(fitted) {
  state.frame = fitted?.frame ?? { ...IDENTITY_FRAME, flipY: state.flipY };
  state.box = fitted?.box ?? { ...EMPTY_VIEW };
}

function shownAt(p) {
  return toFrame(p, state.frame);
}

/** Everything: the result's curves and stages, and the view (with the points unless told not to). */
function render({ points = true } = {}) {
  renderResult();
  renderView({ points });
  updateDownloads();
}

// Stepping through the stages (steps.js): each of the paper's stages alone over the final curve,
// faint, then the final curve.
function stepTo(step) {
  state.step = step >= 0 && step < STEPS.length ? step : -1;
  // The stages come with the answer only when asked for.
  if (state.step >= 0 && state.result && !state.result.stages) schedule(true);
  renderResult();
}

function renderStep() {
  const step = state.step;
  ui.svg.classList.toggle('stepping', step >= 0 && step < STAGES.length && Boolean(state.result?.stages));
  ui.stagePrev.disabled = step < 0;
  ui.stageNext.textContent = step < 0 ? 'Step through the stages ▶' : step === STEPS.length - 1 ? 'Done' : 'Next stage ▶';
  ui.stageCaption.hidden = step < 0;
  if (step >= 0) ui.stageCaption.textContent = stepCaption(step, state.result);
}

ui.stageNext.addEventListener('click', () => stepTo(state.step + 1));
ui.stagePrev.addEventListener('click', () => stepTo(state.step - 1));

function updateDownloads() {
  for (const id of ['download-json', 'download-geojson', 'download-svg']) $(id).disabled = state.result === null;
}

/** The points and the picture (after an edit of the points alone), and what follows their size. */
function renderPoints() {
  raster.draw({
    points: state.points,
    frame: state.frame,
    view: viewTransform(),
    picture: state.picture,
    showPoints: ui.showPoints.checked,
  });
  ui.empty.hidden = state.points.length > 0 || state.picture !== null;
}

/** After a zoom, a pan or a resize: the SVG's view box, the canvas and the marks sized in pixels. */
function renderView({ points = true } = {}) {
  const b = state.box;
  ui.svg.setAttribute('viewBox', `${b.x} ${b.y} ${b.width} ${b.height}`);
  const f = state.frame;
  ui.svg.dataset.frame = `${f.cx} ${f.cy} ${f.scale} ${f.flipY ? 'up' : 'down'}`;
  if (points) renderPoints();
  else ui.empty.hidden = true;
  if (state.result && pixelsPerUnit() !== drawn.k) renderCurves();
  else renderMarks();
}

// Marks whose size is in screen pixels (the ends of open curves, rings of uncovered points, the
// cross-hair): resized at every zoom, which their few elements make cheap.
function renderMarks() {
  const unit = 1 / pixelsPerUnit();
  for (const el of ui.curveLayer.querySelectorAll('[data-radius-px]')) el.setAttribute('r', String(Number(el.dataset.radiusPx) * unit));
  const ring = 2.5 * raster.pointRadiusPx * unit;
  for (const el of ui.uncoveredLayer.children) el.setAttribute('r', String(ring));
  if (state.cursor) {
    const [cx, cy] = state.cursor;
    const s = 8 * unit;
    ui.cursor.setAttribute('d', `M${cx - s} ${cy}H${cx + s}M${cx} ${cy - s}V${cy + s}`);
  }
  ui.cursor.classList.toggle('off', !state.cursor);
  const picked = state.points[state.selected];
  ui.selected.classList.toggle('off', !picked);
  if (picked) {
    const [x, y] = state.selectionMoved ? state.cursor : shownAt(picked);
    ui.selected.setAttribute('cx', String(x));
    ui.selected.setAttribute('cy', String(y));
    ui.selected.setAttribute('r', String(9 * unit));
  }
}

// The result in display units, computed once per result and frame: the points as drawn (xy, and
// as [u, v] pairs when a stage or the triangulation needs them), and which curves are holes
// (from their orientation in the frame without the flip, which keeps the data's orientation and
// cannot overflow as areas of 1e308 coordinates do).
const drawn = {
  result: null, frame: null, xy: new Float64Array(0), pairs: null, holes: [], k: 0, delaunay: null,
  get shown() {
    this.pairs ??= Array.from({ length: this.xy.length / 2 }, (_, i) => [this.xy[2 * i], this.xy[2 * i + 1]]);
    return this.pairs;
  },
};

function resultInFrame() {
  const { result, frame } = state;
  if (drawn.result === result && drawn.frame === frame) return drawn;
  const unflipped = { ...frame, flipY: false };
  drawn.xy = displayPositions(state.sentPoints, frame);
  drawn.pairs = null;
  // Single mode gives one outer curve: no hole to look for.
  const rings = state.resultMode === 'single' ? [] : result.curves.map((c) => c.indices.map((j) => toFrame(state.sentPoints[j], unflipped)));
  drawn.holes = holes(result.curves, rings, state.resultMode);
  drawn.delaunay = null;
  drawn.result = result;
  drawn.frame = frame;
  return drawn;
}

/**
 * The SVG of the result: its curves, the stages shown, the uncovered points. Rebuilt only when
 * the result, the frame or a toggle changes, never for a drag or a pan: at 50,000 points the
 * text of the stages alone takes longer than a frame.
 */
function renderResult() {
  ui.stageLayer.replaceChildren();
  ui.uncoveredLayer.replaceChildren();
  ui.delaunayLayer.replaceChildren();
  const result = state.result;
  renderStep();
  renderDelaunay();
  if (!result) {
    ui.curveLayer.replaceChildren();
    return;
  }
  const view = resultInFrame();
  for (const [i, s] of STAGES.entries()) {
    const edges = result.stages?.[s.key];
    const wanted = state.step >= 0 ? state.step === i : ui.stageToggles[s.key].checked;
    if (!edges || !wanted) continue;
    ui.stageLayer.append(svgElement('path', { class: `stage ${s.cls}`, d: edgePath(view.shown, edges) }));
  }
  ui.uncoveredLayer.classList.toggle('off', !ui.showUncovered.checked);
  for (const i of result.uncovered ?? []) {
    if (2 * i >= view.xy.length) continue;
    const x = view.xy[2 * i];
    const y = view.xy[2 * i + 1];
    ui.uncoveredLayer.append(svgElement('circle', { cx: x, cy: y, 'data-index': i }));
  }
  renderCurves();
}

// The triangulation the algorithm picks its edges from, of the answered points, computed once
// per answer and only when shown.
function renderDelaunay() {
  const on = ui.showDelaunay.checked && state.result !== null;
  const count = state.sentPoints.length;
  ui.delaunayNote.hidden = !on || count <= DELAUNAY_LIMIT;
  ui.delaunayNote.textContent = `The triangulation is drawn for up to ${DELAUNAY_LIMIT.toLocaleString('en')} points; these are ${count.toLocaleString('en')}.`;
  if (!on || count > DELAUNAY_LIMIT) return;
  const view = resultInFrame();
  view.delaunay ??= delaunayEdges(view.shown);
  ui.delaunayLayer.append(svgElement('path', { class: 'delaunay', d: edgePath(view.shown, view.delaunay) }));
}

// The curves, with the vertices that show at this zoom (thinned()): again after each zoom.
function renderCurves() {
  ui.curveLayer.replaceChildren();
  const result = state.result;
  if (!result) return;
  const { xy, holes: hole } = resultInFrame();
  drawn.k = pixelsPerUnit();
  const step = 0.5 / drawn.k;
  result.curves.forEach((curve, i) => {
    const vertices = thinned(curve.indices, xy, step);
    const [main, ...ends] = curveElements(curve, vertices, { hole: hole[i], unit: 1 });
    // Over a picture, a white casing under the line keeps it visible on dark pixels, where the
    // line alone has 2.6:1.
    if (state.picture && main.kind !== 'dot') {
      ui.curveLayer.append(svgElement(main.name, { class: 'casing', points: main.attributes.points }));
    }
    ui.curveLayer.append(
      svgElement(main.name, { ...main.attributes, 'data-curve': i, ...(main.kind === 'dot' ? { 'data-radius-px': main.attributes.r } : {}) }),
      ...ends.map((e) => svgElement(e.name, { ...e.attributes, 'data-curve': i, 'data-radius-px': e.attributes.r })),
    );
  });
  renderMarks();
}

function fmtMs(ms) {
  if (ms === undefined || ms === null || !Number.isFinite(ms)) return '–';
  return ms < 10 ? `${ms.toFixed(2)} ms` : `${ms.toFixed(0)} ms`;
}

function showNumbers(result, roundTrip) {
  const n = ui.numbers;
  const stats = result?.stats ?? {};
  n.points.textContent = result ? String(stats.points ?? state.sentPoints.length) : String(state.points.length);
  n.curves.textContent = result ? String(result.curves.length) : '–';
  const open = result ? result.curves.filter((c) => c.closed === false).length : 0;
  n.open.textContent = result ? String(open) : '–';
  n.closed.textContent = result ? String(result.curves.length - open) : '–';
  n.uncovered.textContent = result ? String(result.uncovered.length) : '–';
  n.engine.textContent = result ? String(stats.engine ?? '–') : '–';
  n.length.textContent = result && Number.isFinite(stats.boundary_length) ? stats.boundary_length.toFixed(1) : '–';
  const times = stats.times_ms ?? {};
  n['server-ms'].textContent = result ? fmtMs(times.total) : '–';
  n['round-trip-ms'].textContent = result ? fmtMs(roundTrip) : '–';
  ui.stageTimes.replaceChildren();
  const rows = Object.entries(times).filter(([k]) => k !== 'total');
  const sampling = result?.sampling?.times_ms ?? {};
  rows.push(...Object.entries(sampling).map(([k, v]) => [`picture: ${k}`, v]));
  for (const [k, v] of rows) {
    const dt = document.createElement('dt');
    dt.textContent = k.replaceAll('_', ' ');
    const dd = document.createElement('dd');
    dd.textContent = fmtMs(v);
    ui.stageTimes.append(dt, dd);
  }
}

// ---------------------------------------------------------------------------------------------
// Editing

function toData(displayPoint) {
  return fromFrame(displayPoint, state.frame);
}

// The point a click or a key puts at a display position: its data coordinates rounded to what
// the pointer can tell apart at this zoom.
function pointedData(displayPoint) {
  const unitsPerPixel = 1 / (pixelsPerUnit() * state.frame.scale);
  return toData(displayPoint).map((v) => pointedAt(v, unitsPerPixel));
}

// Computed from the view in float64 rather than through getScreenCTM(), which is float32.
function displayAtClient(x, y) {
  const rect = ui.svg.getBoundingClientRect();
  const { k, ox, oy } = viewTransform();
  return [(x - rect.left - ox) / k, (y - rect.top - oy) / k];
}

function eventDisplayPoint(event) {
  return displayAtClient(event.clientX, event.clientY);
}

function nearestPoint(display, radiusPx = HIT_RADIUS_PX) {
  const limit = radiusPx / pixelsPerUnit();
  let best = -1;
  let bestD = limit;
  state.points.forEach((p, i) => {
    const [x, y] = shownAt(p);
    const d = Math.hypot(x - display[0], y - display[1]);
    if (d <= bestD) {
      best = i;
      bestD = d;
    }
  });
  return best;
}

// Sampled points become editable points: from then on they go to /v1/reconstruct and the picture
// stays as the background.
function editing() {
  if (!state.pictureIsSource) return;
  state.pictureIsSource = false;
}

// Undo and redo: the points (and which way y points) before each edit. A picture is not kept: undo
// past loading one gives back the points that were there before, without it.
const HISTORY_LIMIT = 200;
const edits = { past: [], future: [] };

function snapshot() {
  return { points: state.points.map((p) => [p[0], p[1]]), flipY: state.flipY };
}

// Before an edit: what it changes can be given back.
function remember(before = snapshot()) {
  edits.past.push(before);
  if (edits.past.length > HISTORY_LIMIT) edits.past.shift();
  edits.future.length = 0;
  updateHistoryButtons();
}

function travel(from, to) {
  const step = from.pop();
  if (!step) return;
  to.push(snapshot());
  pending?.abort();
  setPoints(step.points, { flipY: step.flipY, fit: false, record: false });
  updateHistoryButtons();
}

const undo = () => travel(edits.past, edits.future);
const redo = () => travel(edits.future, edits.past);

function updateHistoryButtons() {
  ui.undo.disabled = edits.past.length === 0;
  ui.redo.disabled = edits.future.length === 0;
}

function setPoints(points, { flipY = true, fit = true, picture = null, record = true } = {}) {
  if (record && (state.points.length > 0 || picture)) remember();
  if (state.picture && state.picture !== picture) URL.revokeObjectURL(state.picture.url);
  state.picture = picture;
  state.pictureIsSource = picture !== null;
  state.points = points;
  state.flipY = flipY;
  state.result = null;
  state.cursor = null;
  state.selected = -1;
  if (fit) setFrame(fitFrame(points, flipY));
  else if (state.frame.flipY !== flipY) setFrame(fitFrame(points, flipY));
  drawWhenSent = points.length > DRAW_AFTER_SENDING;
  render({ points: !drawWhenSent });
  showNumbers(null, null);
  schedule(true);
}

let drag = null;

// The mouse and the pen; touch is touch.js's.
ui.svg.addEventListener('pointerdown', (event) => {
  if (event.button !== 0 || event.pointerType === 'touch') return;
  event.preventDefault();
  ui.svg.focus({ preventScroll: true });
  const at = eventDisplayPoint(event);
  const before = snapshot();
  let index = nearestPoint(at);
  const added = index < 0;
  if (added) {
    editing();
    state.points.push(pointedData(at));
    index = state.points.length - 1;
    renderPoints();
    schedule();
  }
  // An added point and the drag that may follow are one step to undo; a click on a point is none.
  if (added) remember(before);
  drag = { index, pointer: event.pointerId, moved: false, before: added ? null : before };
  ui.svg.setPointerCapture(event.pointerId);
});

ui.svg.addEventListener('pointermove', (event) => {
  if (!drag || event.pointerId !== drag.pointer) return;
  editing();
  if (!drag.moved && drag.before) remember(drag.before);
  state.points[drag.index] = pointedData(eventDisplayPoint(event));
  drag.moved = true;
  raster.drawDragged(drag.index, state.points[drag.index]);
  schedule();
});

// Zoom and pan. The wheel zooms about the pointer; Shift+drag or the middle button pans; the keys
// + and - zoom about the centre and 0 fits the points again. The points' coordinates never change.
function zoom(factor, [cx, cy]) {
  const b = state.box;
  const width = b.width * factor;
  const height = b.height * factor;
  if (!(width > 1e-300 && height > 1e-300 && Number.isFinite(width) && Number.isFinite(height))) return;
  state.box = { x: cx - (cx - b.x) * factor, y: cy - (cy - b.y) * factor, width, height };
  keepFrameFine();
  renderView();
}

function fitView() {
  const fitted = fitFrame(state.points, state.flipY);
  if (fitted) setFrame(fitted);
  render();
}

ui.svg.addEventListener('wheel', (event) => {
  event.preventDefault();
  zoom(Math.exp(Math.max(-1, Math.min(1, event.deltaY / 300))), eventDisplayPoint(event));
}, { passive: false });

let pan = null;
ui.svg.addEventListener('pointerdown', (event) => {
  if (event.pointerType === 'touch' || !(event.button === 1 || (event.button === 0 && event.shiftKey))) return;
  event.preventDefault();
  event.stopImmediatePropagation();
  pan = { pointer: event.pointerId, from: eventDisplayPoint(event) };
  ui.svg.setPointerCapture(event.pointerId);
}, { capture: true });
ui.svg.addEventListener('pointermove', (event) => {
  if (!pan || event.pointerId !== pan.pointer) return;
  event.stopImmediatePropagation();
  const at = eventDisplayPoint(event);
  state.box = { ...state.box, x: state.box.x - (at[0] - pan.from[0]), y: state.box.y - (at[1] - pan.from[1]) };
  renderView();
}, { capture: true });
for (const type of ['pointerup', 'pointercancel']) {
  ui.svg.addEventListener(type, (event) => {
    if (!pan || event.pointerId !== pan.pointer) return;
    event.stopImmediatePropagation();
    pan = null;
  }, { capture: true });
}

// Where the pointer is, in the points' coordinates.
ui.svg.addEventListener('pointermove', (event) => {
  if (event.pointerType === 'touch') return;
  const [x, y] = toData(eventDisplayPoint(event));
  ui.readout.textContent = `x ${x.toPrecision(6)}, y ${y.toPrecision(6)}`;
  ui.readout.hidden = false;
});
ui.svg.addEventListener('pointerleave', () => {
  ui.readout.hidden = true;
});

function endDrag(event) {
  if (!drag || event.pointerId !== drag.pointer) return;
  if (drag.moved) renderPoints();
  drag = null;
  if (ui.svg.hasPointerCapture(event.pointerId)) ui.svg.releasePointerCapture(event.pointerId);
}
ui.svg.addEventListener('pointerup', endDrag);
ui.svg.addEventListener('pointercancel', endDrag);

ui.svg.addEventListener('contextmenu', (event) => {
  event.preventDefault();
  // A long press of a finger: touch.js has deleted the point held, if any.
  if (event.pointerType === 'touch' || event.sourceCapabilities?.firesTouchEvents) return;
  const index = nearestPoint(eventDisplayPoint(event));
  if (index < 0) return;
  removePoint(index);
});

attachTouch(ui.svg, {
  pointAt: (x, y, radiusPx) => nearestPoint(displayAtClient(x, y), radiusPx),
  add(x, y) {
    remember();
    editing();
    state.points.push(pointedData(displayAtClient(x, y)));
    renderPoints();
    schedule();
  },
  startDrag() {
    remember();
    editing();
  },
  drag(index, x, y) {
    state.points[index] = pointedData(displayAtClient(x, y));
    raster.drawDragged(index, state.points[index]);
    schedule();
  },
  endDrag: () => renderPoints(),
  remove: (index) => removePoint(index),
  zoom: (factor, x, y) => zoom(factor, displayAtClient(x, y)),
  pan(dx, dy) {
    const k = pixelsPerUnit();
    state.box = { ...state.box, x: state.box.x - dx / k, y: state.box.y - dy / k };
    renderView();
  },
});

function removePoint(index) {
  state.selected = -1;
  remember();
  editing();
  state.points.splice(index, 1);
  renderPoints();
  schedule();
}

// Keyboard: arrows move a cross-hair (Shift: faster), Enter or Space adds a point there or, on a
// point, picks it up; [ and ] pick up the previous or the next point. A point picked up moves
// with the arrows (one step to undo however many presses) until Enter, Space or Escape puts it
// down. Delete removes the point picked up, or the nearest one; Escape hides the cross-hair.
const KEY_HIT_PX = 12;

function pick(index) {
  state.selected = index;
  state.selectionMoved = false;
  if (index < 0) return;
  state.cursor = shownAt(state.points[index]);
  const [x, y] = state.points[index];
  announce(`Point ${index + 1} of ${state.points.length} picked up, at x ${x.toPrecision(6)}, y ${y.toPrecision(6)}: the arrow keys move it, Enter puts it down`);
}

function moveSelected([dx, dy]) {
  const index = state.selected;
  if (!state.selectionMoved) {
    remember();
    editing();
    state.selectionMoved = true;
  }
  state.cursor = [state.cursor[0] + dx, state.cursor[1] + dy];
  state.points[index] = pointedData(state.cursor);
  raster.drawDragged(index, state.points[index]);
  schedule();
}

ui.svg.addEventListener('keydown', (event) => {
  const step = (event.shiftKey ? 40 : 8) / pixelsPerUnit();
  const b = state.box;
  if (!state.cursor) state.cursor = [b.x + b.width / 2, b.y + b.height / 2];
  const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step] };
  const picked = state.selected >= 0 && state.selected < state.points.length;
  if (moves[event.key] && picked) {
    moveSelected(moves[event.key]);
  } else if (moves[event.key]) {
    state.cursor = [state.cursor[0] + moves[event.key][0], state.cursor[1] + moves[event.key][1]];
  } else if ((event.key === 'Enter' || event.key === ' ') && picked) {
    putDown();
  } else if (event.key === 'Enter' || event.key === ' ') {
    const there = nearestPoint(state.cursor, KEY_HIT_PX);
    if (there >= 0) {
      pick(there);
    } else {
      remember();
      editing();
      state.points.push(pointedData(state.cursor));
      renderPoints();
      schedule();
    }
  } else if ((event.key === ']' || event.key === '[') && state.points.length > 0) {
    const from = picked ? state.selected : -1;
    if (picked) putDown();
    const n = state.points.length;
    pick(from < 0 ? (event.key === ']' ? 0 : n - 1) : (from + (event.key === ']' ? 1 : n - 1)) % n);
  } else if (event.key === 'Delete' || event.key === 'Backspace') {
    const index = picked ? state.selected : nearestPoint(state.cursor, 30);
    pick(-1);
    if (index >= 0) removePoint(index);
  } else if (event.key === '+' || event.key === '=') {
    zoom(1 / 1.25, [b.x + b.width / 2, b.y + b.height / 2]);
  } else if (event.key === '-') {
    zoom(1.25, [b.x + b.width / 2, b.y + b.height / 2]);
  } else if (event.key === '0') {
    fitView();
  } else if (event.key === 'Escape' && picked) {
    putDown();
  } else if (event.key === 'Escape') {
    state.cursor = null;
  } else {
    return;
  }
  event.preventDefault();
  renderMarks();
});

function putDown() {
  const index = state.selected;
  const moved = state.selectionMoved;
  pick(-1);
  if (moved) renderPoints();
  const [x, y] = state.points[index];
  announce(`Point ${index + 1} put down at x ${x.toPrecision(6)}, y ${y.toPrecision(6)}`);
}

ui.svg.addEventListener('blur', () => {
  if (state.selected >= 0) putDown();
  state.cursor = null;
  renderMarks();
});

// The skip link focuses the drawing without putting #canvas in the address, which holds the view.
$('skip-link').addEventListener('click', (event) => {
  event.preventDefault();
  ui.svg.focus();
});

new ResizeObserver(() => renderView()).observe(ui.svg);

// ---------------------------------------------------------------------------------------------
// Input: examples, files, drops, pastes, text

for (const example of examples) {
  const button = document.createElement('button');
  button.type = 'button';
  button.textContent = example.label;
  button.dataset.example = example.id;
  button.addEventListener('click', () => {
    const { points, mode } = makeExample(example.id, 1);
    ui.mode.value = mode;
    setPoints(points);
  });
  ui.examples.append(button);
}

ui.undo.addEventListener('click', undo);
ui.redo.addEventListener('click', redo);
// Ctrl+Z undoes, Ctrl+Shift+Z and Ctrl+Y redo (Cmd on a Mac), except while typing coordinates.
document.addEventListener('keydown', (event) => {
  if (!(event.ctrlKey || event.metaKey) || event.altKey) return;
  if (event.target instanceof HTMLElement && event.target.closest('textarea, input')) return;
  const key = event.key.toLowerCase();
  if (key === 'z' && !event.shiftKey) undo();
  else if ((key === 'z' && event.shiftKey) || key === 'y') redo();
  else return;
  event.preventDefault();
});

$('clear').addEventListener('click', () => {
  pending?.abort();
  setPoints([]);
  hideMessage();
});

function isImage(file) {
  return IMAGE_TYPES.test(file.type) || (!file.type && IMAGE_NAMES.test(file.name ?? ''));
}

// The image endpoint's default mode for each sampling method: a silhouette's outline closes, an
// edge that does not close stays a stroke.
function pictureMode() {
  return ui.imageMethod.value === 'edges' ? 'curves' : 'components';
}

function loadImage(file) {
  const picture = { blob: file, url: URL.createObjectURL(file), width: 0, height: 0, name: file.name || 'picture', image: new Image() };
  // Painted once decoded; a file that is no picture is the server's to say so.
  picture.image.src = picture.url;
  picture.image.decode().then(() => state.picture === picture && renderPoints(), () => {});
  ui.mode.value = pictureMode();
  setPoints([], { flipY: false, fit: false, picture });
}

// The first line of copied picture points: pixel coordinates, y down (see copy-points).
const Y_DOWN_COMMENT = '# pixel coordinates, y down';

function loadText(text) {
  try {
    const points = parsePoints(text);
    if (points.length === 0) throw new PointFileError('no points in it');
    setPoints(points, { flipY: !text.trimStart().startsWith(Y_DOWN_COMMENT) });
  } catch (error) {
    showError(error);
  }
}

// The first bytes of picture formats the server does not read, which would otherwise be read as
// a point file and reported as garbled text.
const OTHER_PICTURES = [
  ['GIF', [0x47, 0x49, 0x46, 0x38]],
  ['ICO', [0x00, 0x00, 0x01, 0x00]],
  ['HEIC or AVIF', [null, null, null, null, 0x66, 0x74, 0x79, 0x70]],
  ['PDF', [0x25, 0x50, 0x44, 0x46]],
];

async function loadFile(file) {
  if (isImage(file)) {
    loadImage(file);
    return;
  }
  const head = new Uint8Array(await file.slice(0, 16).arrayBuffer());
  const known = OTHER_PICTURES.find(([, magic]) => magic.every((b, i) => b === null || head[i] === b));
  const name = file.name || 'the file';
  if (known || /^image\//.test(file.type)) {
    const what = known ? `a ${known[0]} file` : `a ${file.type} picture`;
    showMessage(`${name} is ${what}, which is not read here: use a PNG, JPEG, BMP, TIFF or WebP picture, or a point file`,
      'unsupported_format');
    return;
  }
  // A point file is text: bytes that are not (NUL, other control characters) say it is something else.
  if (head.some((b) => b === 0 || (b < 0x09) || (b > 0x0d && b < 0x20 && b !== 0x1b))) {
    showMessage(`${name} is neither a point file (text or JSON) nor a picture this page reads (PNG, JPEG, BMP, TIFF, WebP)`,
      'bad_file');
    return;
  }
  loadText(await file.text());
}

ui.fileInput.addEventListener('change', () => {
  const file = ui.fileInput.files?.[0];
  if (file) loadFile(file);
  ui.fileInput.value = '';
});

const dropZone = $('drop-zone');
dropZone.addEventListener('dragover', (event) => {
  event.preventDefault();
  dropZone.classList.add('dragging');
});
dropZone.addEventListener('dragleave', () => dropZone.classList.remove('dragging'));
dropZone.addEventListener('drop', (event) => {
  event.preventDefault();
  dropZone.classList.remove('dragging');
  const file = event.dataTransfer?.files?.[0];
  if (file) {
    loadFile(file);
    return;
  }
  const text = event.dataTransfer?.getData('text/plain');
  if (text) loadText(text);
});

document.addEventListener('paste', (event) => {
  const target = event.target;
  if (target instanceof HTMLInputElement || target instanceof HTMLTextAreaElement) return;
  const file = [...(event.clipboardData?.files ?? [])].find(isImage);
  if (file) {
    event.preventDefault();
    loadImage(file);
    return;
  }
  const text = event.clipboardData?.getData('text/plain');
  if (text) {
    event.preventDefault();
    loadText(text);
  }
});

$('points-form').addEventListener('submit', (event) => {
  event.preventDefault();
  loadText(ui.pointsText.value);
});

// Every coordinate as the shortest decimal that reads back as the same number (rounding them would
// move points and change the curve); points of a picture carry the comment that says they are
// pixel coordinates with y down, so that loading the text back does not turn them upside down.
$('copy-points').addEventListener('click', () => {
  const lines = state.points.map(([x, y]) => `${x} ${y}`);
  if (!state.flipY) lines.unshift(Y_DOWN_COMMENT);
  ui.pointsText.value = lines.join('\n');
  ui.pointsText.focus();
});

// ---------------------------------------------------------------------------------------------
// Options and toggles

ui.mode.addEventListener('change', () => schedule(true));
ui.delaunay.addEventListener('change', () => schedule(true));
ui.imageMethod.addEventListener('change', () => {
  if (!state.picture || !state.pictureIsSource) return;
  ui.mode.value = pictureMode();
  schedule(true);
});
ui.imageInvert.addEventListener('change', () => state.picture && state.pictureIsSource && schedule(true));
for (const s of STAGES) {
  ui.stageToggles[s.key].addEventListener('change', () => {
    // The stages come with the answer only when asked for: ask again when one is turned on.
    if (ui.stageToggles[s.key].checked && state.result && !state.result.stages) schedule(true);
    else render();
  });
}
ui.showPoints.addEventListener('change', renderPoints);
ui.showUncovered.addEventListener('change', render);
ui.showDelaunay.addEventListener('change', () => renderResult());

ui.tokenForm.addEventListener('submit', (event) => {
  event.preventDefault();
  state.token = ui.tokenInput.value.trim();
  if (state.token) sessionStorage.setItem('connect2d-token', state.token);
  else sessionStorage.removeItem('connect2d-token');
  client = makeClient();
  hideMessage();
  schedule(true);
});

$('message-close').addEventListener('click', hideMessage);
document.addEventListener('keydown', (event) => {
  if (event.key === 'Escape' && !ui.message.hidden && document.activeElement !== ui.svg) hideMessage();
});

// ---------------------------------------------------------------------------------------------
// Downloads

function baseName() {
  return state.picture ? state.picture.name.replace(/\.[^.]*$/, '') || 'picture' : 'connect2d';
}

function save(text, type, name) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

$('download-json').addEventListener('click', () => {
  if (!state.result) return;
  const doc = { points: state.sentPoints, ...state.result };
  save(`${JSON.stringify(doc, null, 1)}\n`, 'application/json', `${baseName()}.json`);
});

$('download-geojson').addEventListener('click', () => {
  if (!state.result) return;
  save(`${JSON.stringify(toGeoJSON(state.sentPoints, state.result))}\n`, 'application/geo+json', `${baseName()}.geojson`);
});

$('download-svg').addEventListener('click', async () => {
  if (!state.result) return;
  let background = null;
  if (state.picture) {
    const href = await new Promise((resolve) => {
      const reader = new FileReader();
      reader.onload = () => resolve(reader.result);
      reader.readAsDataURL(state.picture.blob);
    });
    background = { href, width: state.picture.width, height: state.picture.height };
  }
  const vertices = polygons(state.sentPoints, state.result);
  const text = standaloneSvg({
    points: ui.showPoints.checked ? state.sentPoints : [],
    curves: state.result.curves,
    vertices,
    holes: holes(state.result.curves, vertices, state.resultMode),
    uncovered: ui.showUncovered.checked ? state.result.uncovered ?? [] : [],
    stages: STAGES.filter((s) => ui.stageToggles[s.key].checked && state.result.stages?.[s.key]).map((s) => ({
      cls: s.cls,
      edges: state.result.stages[s.key],
    })),
    flipY: state.flipY,
    background,
  });
  save(text, 'image/svg+xml', `${baseName()}.svg`);
});

// ---------------------------------------------------------------------------------------------
// The controls panel: on narrow screens folded under its toggle until asked for, so that the
// drawing and its numbers fill the screen; on wide ones always open.

const narrow = window.matchMedia('(max-width: 760px)');

function showControls(open) {
  const shown = open || !narrow.matches;
  ui.panelToggle.setAttribute('aria-expanded', String(shown));
  ui.panelBody.hidden = !shown;
}

ui.panelToggle.addEventListener('click', () => showControls(ui.panelBody.hidden));
narrow.addEventListener('change', () => showControls(false));
showControls(false);

// ---------------------------------------------------------------------------------------------
// Start

async function checkServer() {
  try {
    const health = await client.health();
    setServerState(health.status === 'ok');
  } catch (error) {
    setServerState(false);
    showError(error);
  }
}

if (state.token) ui.tokenInput.value = state.token;
if (!loadFromUrl()) {
  render();
  showNumbers(null, null);
}
checkServer();
document.body.dataset.ready = 'true';
