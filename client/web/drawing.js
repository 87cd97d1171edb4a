// Draws points, curves and the paper's stages into the page's <svg>, and writes the same picture
// as a standalone SVG file. Point sets are y up (drawn flipped); pictures are y down, like pixels.

const SVG_NS = 'http://www.w3.org/2000/svg';

export function svgElement(name, attributes = {}) {
  const el = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attributes)) el.setAttribute(k, String(v));
  return el;
}

// Rounded for the attribute text; the geometry itself stays in full precision.
const fmt = (v) => String(Math.round(v * 1000) / 1000);

/** Screen position of a data point in the SVG's user units. */
export function toDisplay([x, y], flipY) {
  return [x, flipY ? -y : y];
}

export function fromDisplay([x, y], flipY) {
  return [x, flipY ? -y : y];
}

/** The bounding box of `points` in display units with a margin, at least `minSize` across. */
export function fitBox(points, flipY, minSize = 50) {
  if (points.length === 0) return null;
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const p of points) {
    const [x, y] = toDisplay(p, flipY);
    x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
  }
  const size = Math.max(x1 - x0, y1 - y0, minSize);
  const margin = size * 0.08;
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const w = Math.max(x1 - x0, minSize) + 2 * margin, h = Math.max(y1 - y0, minSize) + 2 * margin;
  return { x: cx - w / 2, y: cy - h / 2, width: w, height: h };
}

/** The path data of the edges `[[a, b], ...]` between `points`. */
export function edgePath(points, edges, flipY) {
  let d = '';
  for (const [a, b] of edges) {
    const pa = points[a], pb = points[b];
    if (!pa || !pb) continue;
    const [ax, ay] = toDisplay(pa, flipY), [bx, by] = toDisplay(pb, flipY);
    d += `M${fmt(ax)} ${fmt(ay)}L${fmt(bx)} ${fmt(by)}`;
  }
  return d;
}

export function ringPoints(ring, flipY) {
  return ring.map((p) => toDisplay(p, flipY).map(fmt).join(',')).join(' ');
}

// The stage layers in drawing order (under the boundary): name in the answer, CSS class, label.
export const STAGES = [
  { key: 'boundary_complex', cls: 'stage-bc0', label: 'BC0 (boundary complex)' },
  { key: 'enclosing_boundary', cls: 'stage-enclosing', label: 'Enclosing boundary' },
  { key: 'inflated_boundary', cls: 'stage-inflated', label: 'Inflated boundary' },
];

// Colours of the downloaded SVG, which cannot use the page's style sheet.
const FILE_STYLE = {
  curve: 'fill="#2563eb" fill-opacity="0.12" stroke="#1d4ed8" stroke-width="2" stroke-linejoin="round"',
  hole: 'fill="#ffffff" fill-opacity="0.6" stroke="#1d4ed8" stroke-width="2" stroke-linejoin="round"',
  point: 'fill="#111827"',
  uncovered: 'fill="none" stroke="#dc2626" stroke-width="2"',
  stage_bc0: 'fill="none" stroke="#f59e0b" stroke-width="1.5"',
  stage_enclosing: 'fill="none" stroke="#10b981" stroke-width="1.5" stroke-dasharray="6 4"',
  stage_inflated: 'fill="none" stroke="#8b5cf6" stroke-width="1.5" stroke-dasharray="2 3"',
};

const escapeXml = (s) => s.replace(/[<>&"]/g, (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;' })[c]);

/**
 * A standalone SVG document of what the page shows: `rings` (from polygons()), the points, the
 * uncovered points and the visible stages. `background`: { href (a data: URL), width, height }.
 */
export function standaloneSvg({ points, rings, holes, uncovered, stages, flipY, background }) {
  const all = background ? [[0, 0], [background.width, background.height], ...points] : points;
  const box = fitBox(all, flipY) ?? { x: 0, y: 0, width: 100, height: 100 };
  const unit = Math.max(box.width, box.height) / 800;  // line widths as on an 800 px view
  const out = [];
  out.push(`<svg xmlns="http://www.w3.org/2000/svg" viewBox="${fmt(box.x)} ${fmt(box.y)} ${fmt(box.width)} ${fmt(box.height)}" width="800" height="${Math.round((800 * box.height) / box.width)}">`);
  if (background) {
    out.push(`<image href="${escapeXml(background.href)}" x="-0.5" y="-0.5" width="${background.width}" height="${background.height}"/>`);
  }
  for (const s of stages) {
    const style = FILE_STYLE[s.cls.replace('-', '_')];
    out.push(`<path class="${s.cls}" ${style} vector-effect="non-scaling-stroke" d="${edgePath(points, s.edges, flipY)}"/>`);
  }
  rings.forEach((ring, i) => {
    const style = holes[i] ? FILE_STYLE.hole : FILE_STYLE.curve;
    out.push(`<polygon class="curve" ${style} vector-effect="non-scaling-stroke" points="${ringPoints(ring, flipY)}"/>`);
  });
  for (const p of points) {
    const [x, y] = toDisplay(p, flipY);
    out.push(`<circle class="point" ${FILE_STYLE.point} cx="${fmt(x)}" cy="${fmt(y)}" r="${fmt(3 * unit)}"/>`);
  }
  for (const i of uncovered) {
    if (!points[i]) continue;
    const [x, y] = toDisplay(points[i], flipY);
    out.push(`<circle class="uncovered" ${FILE_STYLE.uncovered} vector-effect="non-scaling-stroke" cx="${fmt(x)}" cy="${fmt(y)}" r="${fmt(8 * unit)}"/>`);
  }
  out.push('</svg>', '');
  return out.join('\n');
}

/** Signed area of a ring in data coordinates (y up: positive is counter-clockwise). */
export function signedArea(ring) {
  let a = 0;
  for (let i = 0; i < ring.length; i++) {
    const [x0, y0] = ring[i];
    const [x1, y1] = ring[(i + 1) % ring.length];
    a += x0 * y1 - x1 * y0;
  }
  return a / 2;
}
