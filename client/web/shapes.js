// Example point sets, generated from a seed so that every visit (and every test) sees the same
// points. Coordinates are y up, around the origin, a few hundred units across.

// Mulberry32: small, fast, and good enough to scatter points; Math.random() cannot be seeded.
export function seededRandom(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// Points in random order: the algorithm takes unorganised points, and an ordered list would hide
// that it does not need the order.
function shuffled(points, random) {
  const out = points.slice();
  for (let i = out.length - 1; i > 0; i--) {
    const j = Math.floor(random() * (i + 1));
    [out[i], out[j]] = [out[j], out[i]];
  }
  return out;
}

const round = (v) => Math.round(v * 100) / 100;

function ring(n, radius, cx = 0, cy = 0, phase = 0) {
  const out = [];
  for (let i = 0; i < n; i++) {
    const a = phase + (2 * Math.PI * i) / n;
    out.push([round(cx + radius * Math.cos(a)), round(cy + radius * Math.sin(a))]);
  }
  return out;
}

// Samples the closed polyline `corners` every `step` units along its length; with `random`, each
// sample is moved along its side by up to `jitter` / 2 of a step.
function along(corners, step, random = null, jitter = 0) {
  const out = [];
  for (let i = 0; i < corners.length; i++) {
    const [ax, ay] = corners[i];
    const [bx, by] = corners[(i + 1) % corners.length];
    const n = Math.max(1, Math.round(Math.hypot(bx - ax, by - ay) / step));
    for (let k = 0; k < n; k++) {
      const t = (k + (random ? jitter * (random() - 0.5) : 0)) / n;
      out.push([round(ax + (bx - ax) * t), round(ay + (by - ay) * t)]);
    }
  }
  return out;
}

function star(random) {
  const corners = [];
  for (let i = 0; i < 10; i++) {
    const a = Math.PI / 2 + (Math.PI * i) / 5;
    const r = i % 2 === 0 ? 220 : 90;
    corners.push([r * Math.cos(a), r * Math.sin(a)]);
  }
  return shuffled(along(corners, 26), random);
}

// The outline of a band wound twice around the centre: deep, narrow concavities.
function spiral(random) {
  const turns = 2.25 * 2 * Math.PI;
  const width = 34;
  const radius = (t) => 30 + 22 * t;
  const outer = [];
  const inner = [];
  for (let t = 0; t <= turns; ) {
    const r = radius(t);
    outer.push([r * Math.cos(t), r * Math.sin(t)]);
    inner.push([(r - width) * Math.cos(t), (r - width) * Math.sin(t)]);
    t += 14 / r;  // about 14 units between samples on the outer side
  }
  return shuffled(along([...outer, ...inner.reverse()], 12), random);
}

function circle(random) {
  return shuffled(ring(36, 200), random);
}

// `n` samples of a three-lobed ring, each moved along it by up to `along` of a spacing and
// off it by up to `across` / 2 units.
function lobes(random, n, along, across) {
  const out = [];
  for (let i = 0; i < n; i++) {
    const a = (2 * Math.PI * (i + along * random())) / n;
    const r = 180 + 40 * Math.sin(3 * a) + across * (random() - 0.5);
    out.push([round(r * Math.cos(a)), round(r * Math.sin(a))]);
  }
  return shuffled(out, random);
}

function noisy(random) {
  return lobes(random, 90, 0.6, 10);
}

// Examples where the stages of the algorithm differ, to step through. A slot narrower than the
// spacing of the samples: BC0 bridges it, the enclosing boundary leaves it out, and sculpturing
// carves it back in.
function slot(random) {
  const corners = [[-200, -150], [200, -150], [200, 150], [5, 150], [5, -60], [-5, -60], [-5, 150], [-200, 150]];
  return shuffled(along(corners, 15, random, 0.3), random);
}

// Samples scattered a third of their spacing off the curve: BC0 branches, inflating adds
// triangles, sculpturing removes many, and repairs follow.
function scattered(random) {
  return lobes(random, 120, 0.8, 60);
}

// `n` samples, evenly spaced by length, of the closed polyline `corners`.
function evenly(corners, n) {
  const lengths = corners.map((a, i) => Math.hypot(...corners[(i + 1) % corners.length].map((v, k) => v - a[k])));
  const total = lengths.reduce((s, l) => s + l, 0);
  const out = [];
  let side = 0;
  let start = 0;  // the length along the outline where `side` starts
  for (let k = 0; k < n; k++) {
    const at = (k * total) / n;
    while (start + lengths[side] < at) start += lengths[side++];
    const [ax, ay] = corners[side];
    const [bx, by] = corners[(side + 1) % corners.length];
    const t = (at - start) / lengths[side];
    out.push([round(ax + (bx - ax) * t), round(ay + (by - ay) * t)]);
  }
  return out;
}

// The situation of the paper's section 4 (its figure 8): two diamonds of samples that share one
// corner, sampled closer there than elsewhere. BC0 takes the four short edges at that corner
// first, so that the enclosing boundary passes it twice (two umbrellas): it does not conform,
// and inflating adds a triangle there that makes it manifold. BC0 and the final curve differ at
// that vertex.
function nonConforming(random) {
  const a = 110;
  const left = along([[0, 0], [-a, a], [-2 * a, 0], [-a, -a]], 20);
  const right = along([[0, 0], [a, -a], [2 * a, 0], [a, a]], 20).slice(1);  // the shared corner once
  const near = [[-7, 7], [7, 7], [7, -7], [-7, -7]];
  return shuffled([...left, ...right, ...near], random);
}

// A band 3 turns long around r = 0.25 + w / 2 + theta / (2 pi) (width w = 0.5, one unit between
// the turns), closed by straight caps, sampled by 140 evenly spaced points: about 0.55 apart,
// more than the 0.5 between the arms. The shortest boundary zigzags from arm to arm there, and
// the server reads the curve that turns least instead.
function sparseSpiral() {
  const scale = 60;
  const turns = 3 * 2 * Math.PI;
  const outer = [];
  const inner = [];
  for (let k = 0; k <= 600; k++) {
    const t = (turns * k) / 600;
    const r = 0.5 + t / (2 * Math.PI);  // the middle of the band
    outer.push([scale * (r + 0.25) * Math.cos(t), scale * (r + 0.25) * Math.sin(t)]);
    inner.push([scale * (r - 0.25) * Math.cos(t), scale * (r - 0.25) * Math.sin(t)]);
  }
  return evenly([...outer, ...inner.reverse()], 140);
}

function twoObjects(random) {
  const square = along([[-320, -110], [-100, -110], [-100, 110], [-320, 110]], 24);
  return shuffled([...square, ...ring(30, 120, 170, 0)], random);
}

function hole(random) {
  return shuffled([...ring(48, 220), ...ring(24, 90, 0, 0, 0.13)], random);
}

// Samples of the circle around (cx, cy) of `radius`, from angle `from` to `to` (degrees, either
// way round), about `step` units apart, in order along the arc.
function arc(cx, cy, radius, from, to, step = 14) {
  const a0 = (from * Math.PI) / 180, a1 = (to * Math.PI) / 180;
  const n = Math.max(1, Math.round((Math.abs(a1 - a0) * radius) / step));
  const out = [];
  for (let k = 0; k <= n; k++) {
    const a = a0 + ((a1 - a0) * k) / n;
    out.push([round(cx + radius * Math.cos(a)), round(cy + radius * Math.sin(a))]);
  }
  return out;
}

/**
 * The strokes of the example for the curves mode, each in order from one end to the other: an S
 * between two brackets, and a bowl under them. None closes, and they stay well apart (more
 * than four times the spacing), so that each is one open curve.
 */
export function strokes() {
  const upper = arc(0, 62, 62, 0, 270);
  const lower = arc(0, -62, 62, 90, -180).slice(1);  // starts where the upper half ends
  return [
    arc(-170, 10, 120, 120, 240),
    arc(170, 10, 120, -60, 60),
    arc(0, 80, 300, 240, 300),
    [...upper, ...lower],
  ];
}

function strokeDrawing(random) {
  return shuffled(strokes().flat(), random);
}

// The buttons on the page, in order. `mode` is the reconstruction mode the example needs.
export const examples = [
  { id: 'circle', label: 'Circle', mode: 'single', make: circle },
  { id: 'star', label: 'Star', mode: 'single', make: star },
  { id: 'spiral', label: 'Spiral', mode: 'single', make: spiral },
  { id: 'noisy', label: 'Noisy samples', mode: 'single', make: noisy },
  { id: 'two', label: 'Two objects', mode: 'components', make: twoObjects },
  { id: 'hole', label: 'With a hole', mode: 'components', make: hole },
  { id: 'strokes', label: 'Open strokes', mode: 'curves', make: strokeDrawing },
  { id: 'slot', label: 'Narrow slot', mode: 'single', make: slot },
  { id: 'scattered', label: 'Scattered', mode: 'single', make: scattered },
  { id: 'nonconforming', label: 'Non-conforming vertex', mode: 'single', make: nonConforming },
  { id: 'sparse-spiral', label: 'Sparse spiral', mode: 'single', make: sparseSpiral },
];

export function makeExample(id, seed = 1) {
  const example = examples.find((e) => e.id === id);
  if (!example) throw new Error(`no example ${id}`);
  return { points: example.make(seededRandom(seed)), mode: example.mode };
}
