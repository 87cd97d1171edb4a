// Draws curves and the paper's stages into the page's <svg>, and writes the same picture with its
// points as a standalone SVG file. Both draw in display units (frame.js): point sets are y up
// (drawn flipped), pictures y down, like pixels.

import { fitFrame, toFrame } from './frame.js';

const SVG_NS = 'http://www.w3.org/2000/svg';

export function svgElement(name, attributes = {}) {
  const el = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attributes)) el.setAttribute(k, String(v));
  return el;
}

// Rounded for the attribute text: display units (frame.js) are about 1,000 across the drawing, so
// a thousandth is finer than a pixel; the geometry itself stays in full precision.
const fmt = (v) => String(Math.round(v * 1000) / 1000);

/** The path data of the edges `[[a, b], ...]` between `points` (display units). */
export function edgePath(points, edges) {
  let d = '';
  for (const [a, b] of edges) {
    const pa = points[a], pb = points[b];
    if (!pa || !pb) continue;
    d += `M${fmt(pa[0])} ${fmt(pa[1])}L${fmt(pb[0])} ${fmt(pb[1])}`;
  }
  return d;
}

export function ringPoints(ring) {
  return ring.map((p) => `${fmt(p[0])},${fmt(p[1])}`).join(' ');
}

/**
 * The vertices worth drawing of the curve through points `indices` of `xy` ([u0, v0, u1, ...],
 * display units), as [u, v] pairs, when `step` display units are half a screen pixel: each vertex
 * less than `step` from the last one kept (in u and in v) is left out, the first and the last
 * always kept. 50,000 vertices around a curve a few thousand pixels long become a few thousand;
 * a zoom in gives them back.
 */
export function thinned(indices, xy, step) {
  const at = (j) => [xy[2 * j], xy[2 * j + 1]];
  if (indices.length <= 3) return indices.map(at);
  const out = [at(indices[0])];
  let lu = xy[2 * indices[0]];
  let lv = xy[2 * indices[0] + 1];
  for (let i = 1; i < indices.length - 1; i++) {
    const u = xy[2 * indices[i]];
    const v = xy[2 * indices[i] + 1];
    if (Math.abs(u - lu) < step && Math.abs(v - lv) < step) continue;
    out.push([u, v]);
    lu = u;
    lv = v;
  }
  out.push(at(indices.at(-1)));
  return out;
}

// Sizes of the marks of open curves, in screen pixels: an end is a ring around the point, wider
// than the point's dot, so that a stroke's two ends show where it stops; a curve of one point is a
// disc that the point's dot sits on.
const END_RADIUS_PX = 7;
const DOT_RADIUS_PX = 6;

/**
 * How a curve is drawn: 'ring', a closed curve, as a filled polygon; 'stroke', an open curve, as a
 * polyline from its first vertex to its last with both ends marked, never closed or filled; 'dot',
 * an open curve of one point.
 */
export function curveShape(curve) {
  if (curve.closed !== false) return 'ring';
  return curve.indices.length === 1 ? 'dot' : 'stroke';
}

/**
 * Whether each curve is drawn as a hole: closed, clockwise, and from a mode that reports holes
 * (single gives one outer curve). `vertices` are polygons(points, result).
 */
export function holes(curves, vertices, mode) {
  return curves.map((c, i) => mode !== 'single' && curveShape(c) === 'ring' && signedArea(vertices[i]) < 0);
}

/**
 * The SVG elements that draw one curve through `vertices` (display units), as
 * { name, kind, attributes }; the first is the curve itself, the others mark its ends. `kind`
 * picks the style: curve, hole, open, end or dot. `unit`: display units per screen pixel.
 */
export function curveElements(curve, vertices, { hole = false, unit }) {
  const shape = curveShape(curve);
  const at = (p) => p.map(fmt);
  if (shape === 'ring') {
    return [{ name: 'polygon', kind: hole ? 'hole' : 'curve', attributes: { class: hole ? 'curve hole' : 'curve', points: ringPoints(vertices) } }];
  }
  if (shape === 'dot') {
    const [cx, cy] = at(vertices[0]);
    return [{ name: 'circle', kind: 'dot', attributes: { class: 'curve dot', cx, cy, r: fmt(DOT_RADIUS_PX * unit) } }];
  }
  const end = (p, which) => {
    const [cx, cy] = at(p);
    return { name: 'circle', kind: 'end', attributes: { class: 'curve-end', 'data-end': which, cx, cy, r: fmt(END_RADIUS_PX * unit) } };
  };
  return [
    { name: 'polyline', kind: 'open', attributes: { class: 'curve open', points: ringPoints(vertices) } },
    end(vertices[0], 'start'),
    end(vertices.at(-1), 'end'),
  ];
}

// The stage layers in drawing order (under the boundary): name in the answer, CSS class, label.
export const STAGES = [
  { key: 'boundary_complex', cls: 'stage-bc0', label: 'BC0 (boundary complex)' },
  { key: 'enclosing_boundary', cls: 'stage-enclosing', label: 'Enclosing boundary' },
  { key: 'inflated_boundary', cls: 'stage-inflated', label: 'Inflated boundary' },
  { key: 'sculptured_boundary', cls: 'stage-sculptured', label: 'Sculptured boundary' },
];

// Colours of the downloaded SVG, which cannot use the page's style sheet.
const FILE_STYLE = {
  curve: 'fill="#2563eb" fill-opacity="0.12" stroke="#1d4ed8" stroke-width="2" stroke-linejoin="round"',
  hole: 'fill="#ffffff" fill-opacity="0.6" stroke="#1d4ed8" stroke-width="2" stroke-linejoin="round"',
  open: 'fill="none" stroke="#1d4ed8" stroke-width="2" stroke-linejoin="round" stroke-linecap="round"',
  end: 'fill="#ffffff" stroke="#1d4ed8" stroke-width="2"',
  dot: 'fill="#2563eb" stroke="#1d4ed8" stroke-width="1.5"',
  point: 'fill="#111827"',
  uncovered: 'fill="none" stroke="#dc2626" stroke-width="2"',
  stage_bc0: 'fill="none" stroke="#b45309" stroke-width="1.5"',
  stage_enclosing: 'fill="none" stroke="#047857" stroke-width="1.5" stroke-dasharray="6 4"',
  stage_inflated: 'fill="none" stroke="#8b5cf6" stroke-width="1.5" stroke-dasharray="2 3"',
  stage_sculptured: 'fill="none" stroke="#be185d" stroke-width="1.5" stroke-dasharray="10 3 2 3"',
};

const escapeXml = (s) => s.replace(/[<>&"]/g, (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;' })[c]);

/**
 * A standalone SVG document of what the page shows: the curves (`vertices` from polygons(), and
 * whether each is a hole), the points, the uncovered points and the visible stages. `background`:
 * { href (a data: URL), width, height }.
 */
export function standaloneSvg({ points, curves, vertices, holes, uncovered, stages, flipY, background }) {
  const all = background ? [[0, 0], [background.width, background.height], ...points] : points;
  const fitted = fitFrame(all, flipY);
  const box = fitted?.box ?? { x: 0, y: 0, width: 100, height: 100 };
  const at = (p) => (fitted ? toFrame(p, fitted.frame) : p);
  const shown = points.map(at);
  const unit = Math.max(box.width, box.height) / 800;  // line widths as on an 800 px view
  const out = [];
  out.push(`<svg xmlns="http://www.w3.org/2000/svg" viewBox="${fmt(box.x)} ${fmt(box.y)} ${fmt(box.width)} ${fmt(box.height)}" width="800" height="${Math.round((800 * box.height) / box.width)}">`);
  if (background) {
    const [x0, y0] = at([-0.5, -0.5]);
    const [x1, y1] = at([background.width - 0.5, background.height - 0.5]);
    out.push(`<image href="${escapeXml(background.href)}" x="${fmt(x0)}" y="${fmt(y0)}" width="${fmt(x1 - x0)}" height="${fmt(y1 - y0)}" preserveAspectRatio="none"/>`);
  }
  for (const s of stages) {
    const style = FILE_STYLE[s.cls.replace('-', '_')];
    out.push(`<path class="${s.cls}" ${style} vector-effect="non-scaling-stroke" d="${edgePath(shown, s.edges)}"/>`);
  }
  curves.forEach((curve, i) => {
    for (const { name, kind, attributes } of curveElements(curve, vertices[i].map(at), { hole: holes[i], unit })) {
      const text = Object.entries(attributes).map(([k, v]) => `${k}="${escapeXml(String(v))}"`).join(' ');
      out.push(`<${name} ${text} ${FILE_STYLE[kind]} vector-effect="non-scaling-stroke"/>`);
    }
  });
  for (const [x, y] of shown) {
    out.push(`<circle class="point" ${FILE_STYLE.point} cx="${fmt(x)}" cy="${fmt(y)}" r="${fmt(3 * unit)}"/>`);
  }
  for (const i of uncovered) {
    if (!shown[i]) continue;
    const [x, y] = shown[i];
    out.push(`<circle class="uncovered" ${FILE_STYLE.uncovered} vector-effect="non-scaling-stroke" cx="${fmt(x)}" cy="${fmt(y)}" r="${fmt(8 * unit)}"/>`);
  }
  out.push('</svg>', '');
  return out.join('\n');
}

/** Signed area of a ring in data coordinates (y up: positive is counter-clockwise). */
export function signedArea(ring) {
  let a = 0;
  for (let i = 0; i < ring.length; i++) {
    const p = ring[i];
    const q = ring[(i + 1) % ring.length];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a / 2;
}
