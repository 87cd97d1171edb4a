// The Delaunay triangulation of the points, for the page's overlay: the mesh whose edges the
// algorithm chooses from (BC0 is made of its edges, the curve of BC0's and the mesh's). Computed
// here by Bowyer and Watson's insertion, which is quadratic at worst: the page draws it for up to
// DELAUNAY_LIMIT points. Where four or more points lie on one circle several triangulations are
// Delaunay, and the server's engine may have chosen another.

export const DELAUNAY_LIMIT = 3000;

/**
 * The edges [[a, b], ...] (a < b, indices into `points`) of the Delaunay triangulation of
 * `points` ([x, y] in units of similar size, such as the page's display units). Repeated points
 * get no edges of their own.
 */
export function delaunayEdges(points) {
  const n = points.length;
  if (n < 2) return [];
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const p of points) {
    x0 = Math.min(x0, p[0]); y0 = Math.min(y0, p[1]); x1 = Math.max(x1, p[0]); y1 = Math.max(y1, p[1]);
  }
  const size = Math.max(x1 - x0, y1 - y0) || 1;
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  // Moved by a billionth of their spread, in a fixed pattern: points exactly on one line or one
  // circle (a straight side sampled evenly, a circle) would make the triangles degenerate. A
  // triangle far around every point, its corners n, n + 1 and n + 2, is removed at the end; far
  // enough that its circles are as good as half-planes where the hull is.
  const nudge = size * 1e-9;
  const xy = points.map((p, i) => [p[0] + nudge * Math.sin(i * 12.9898), p[1] + nudge * Math.cos(i * 78.233)]);
  const far = 1e5 * size;
  xy.push([cx - far, cy - far], [cx + far, cy - far], [cx, cy + far]);
  let triangles = [circumscribed(xy, n, n + 1, n + 2)];
  // Sorted along x, each point's cavity is mostly among the triangles made last.
  const order = [...points.keys()].sort((a, b) => points[a][0] - points[b][0] || points[a][1] - points[b][1]);
  let last = -1;
  for (const i of order) {
    if (last >= 0 && points[last][0] === points[i][0] && points[last][1] === points[i][1]) continue;
    last = i;
    const [px, py] = xy[i];
    const kept = [];
    const rim = new Map();  // edges of the cavity, counted: those seen once bound it
    for (const t of triangles) {
      const dx = px - t.x, dy = py - t.y;
      if (dx * dx + dy * dy < t.r2) {
        for (const [a, b] of [[t.a, t.b], [t.b, t.c], [t.c, t.a]]) {
          const key = a < b ? `${a} ${b}` : `${b} ${a}`;
          rim.set(key, rim.has(key) ? null : [a, b]);
        }
      } else {
        kept.push(t);
      }
    }
    for (const edge of rim.values()) if (edge) kept.push(circumscribed(xy, edge[0], edge[1], i));
    triangles = kept;
  }
  const edges = new Map();
  for (const t of triangles) {
    for (const [a, b] of [[t.a, t.b], [t.b, t.c], [t.c, t.a]]) {
      if (a >= n || b >= n) continue;
      const lo = Math.min(a, b), hi = Math.max(a, b);
      edges.set(`${lo} ${hi}`, [lo, hi]);
    }
  }
  return [...edges.values()];
}

function circumscribed(xy, a, b, c) {
  const [ax, ay] = xy[a], [bx, by] = xy[b], [cx, cy] = xy[c];
  const d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
  const aa = ax * ax + ay * ay, bb = bx * bx + by * by, cc = cx * cx + cy * cy;
  // Collinear corners (a sliver at the rim of a cavity): a circle that contains nothing.
  if (d === 0) return { a, b, c, x: 0, y: 0, r2: -1 };
  const x = (aa * (by - cy) + bb * (cy - ay) + cc * (ay - by)) / d;
  const y = (aa * (cx - bx) + bb * (ax - cx) + cc * (bx - ax)) / d;
  return { a, b, c, x, y, r2: (ax - x) ** 2 + (ay - y) ** 2 };
}
