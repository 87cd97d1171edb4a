// The frame the page draws in: data coordinates mapped, in float64, to display units about 1,000
// across the points, before any of them reaches the browser's single-precision layout, SVG and
// canvas geometry. Drawn as they are, coordinates of 1e308 overflow float32 (nothing is drawn and
// the SVG attributes are errors), and points 0.001 apart near 1e6 fall on the same float32.
//
// display x = (x - cx) * scale, display y = ±(y - cy) * scale (minus for y up, drawn flipped),
// computed on halves so that x - cx cannot overflow when x and cx are both near the largest double.

/** Half the size, in display units, that a fitted view gives the points' longer side. */
export const FRAME_HALF = 500;

/** The frame of an empty page: display units are data units, y up. */
export const IDENTITY_FRAME = Object.freeze({ cx: 0, cy: 0, scale: 1, flipY: true });

// Indexed rather than destructured: these run for every point, and destructuring an array
// goes through its iterator.
export function toFrame(p, frame) {
  const s2 = 2 * frame.scale;
  const v = (p[1] / 2 - frame.cy / 2) * s2;
  return [(p[0] / 2 - frame.cx / 2) * s2, frame.flipY ? -v : v];
}

export function fromFrame(q, frame) {
  const s2 = 2 * frame.scale;
  const v = frame.flipY ? -q[1] : q[1];
  return [(frame.cx / 2 + q[0] / s2) * 2, (frame.cy / 2 + v / s2) * 2];
}

/**
 * The display units of `points` as [u0, v0, u1, v1, ...]: one typed array rather than an array
 * per point, which at 50,000 points is most of the cost of drawing an answer.
 */
export function displayPositions(points, frame) {
  const out = new Float64Array(2 * points.length);
  const s2 = 2 * frame.scale;
  const sv = frame.flipY ? -s2 : s2;
  const hx = frame.cx / 2;
  const hy = frame.cy / 2;
  for (let i = 0; i < points.length; i++) {
    out[2 * i] = (points[i][0] / 2 - hx) * s2;
    out[2 * i + 1] = (points[i][1] / 2 - hy) * sv;
  }
  return out;
}

/**
 * The frame centred on `points` and the view box (display units) that shows them with a margin.
 * A side shorter than `minSize` data units is drawn `minSize` long, unless every side is shorter
 * (points packed near each other are the whole picture, not a speck in it). Null for no points.
 */
export function fitFrame(points, flipY, minSize = 50) {
  if (points.length === 0) return null;
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (let i = 0; i < points.length; i++) {
    const x = points[i][0];
    const y = points[i][1];
    if (x < x0) x0 = x;
    if (x > x1) x1 = x;
    if (y < y0) y0 = y;
    if (y > y1) y1 = y;
  }
  const cx = x0 / 2 + x1 / 2;
  const cy = y0 / 2 + y1 / 2;
  const spread = Math.max(x1 / 2 - x0 / 2, y1 / 2 - y0 / 2);
  // A single place (one point, or all the same): a view a little wider than its magnitude's last digits.
  const least = spread > 0 ? Math.min(minSize / 2, spread) : Math.max(minSize / 2, Math.abs(cx) * 1e-9, Math.abs(cy) * 1e-9);
  const hw = Math.max(x1 / 2 - x0 / 2, least);
  const hh = Math.max(y1 / 2 - y0 / 2, least);
  const scale = FRAME_HALF / Math.max(hw, hh);
  const width = 2 * (hw * scale);
  const height = 2 * (hh * scale);
  const margin = 0.08 * Math.max(width, height);
  return {
    frame: { cx, cy, scale, flipY },
    box: { x: -width / 2 - margin, y: -height / 2 - margin, width: width + 2 * margin, height: height + 2 * margin },
  };
}

/**
 * The frame that draws what `box` (display units of `frame`) shows as a fitted view would: used
 * when zooming has gone so far that display units would be too coarse or too large for float32.
 * Returns the new frame and the same view in its units.
 */
export function refitFrame(frame, box) {
  const centre = fromFrame([box.x + box.width / 2, box.y + box.height / 2], frame);
  const grow = (2 * FRAME_HALF) / Math.max(box.width, box.height);
  const next = { cx: centre[0], cy: centre[1], scale: frame.scale * grow, flipY: frame.flipY };
  const width = box.width * grow;
  const height = box.height * grow;
  return { frame: next, box: { x: -width / 2, y: -height / 2, width, height } };
}

/**
 * The number a pointer at data coordinate `v` points at, where one screen pixel is `unitsPerPixel`
 * data units: rounded to a hundredth of a pixel, to the shortest decimal there. Finer digits
 * are the layout's arithmetic, not anything the user chose.
 */
export function pointedAt(v, unitsPerPixel) {
  if (!Number.isFinite(v) || !(unitsPerPixel > 0) || !Number.isFinite(unitsPerPixel)) return v;
  const exponent = Math.floor(Math.log10(unitsPerPixel)) - 2;
  const rounded = exponent < 0
    ? Math.round(v * 10 ** -exponent) / 10 ** -exponent
    : Math.round(v / 10 ** exponent) * 10 ** exponent;
  if (!Number.isFinite(rounded)) return v;
  return Number(rounded.toPrecision(15)) || 0;
}
