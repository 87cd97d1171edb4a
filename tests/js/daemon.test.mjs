// The client against a live connect2d-server: every point form and option, GeoJSON, stages,
// answers without timings, images, the server's typed errors, and the token.

import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';

import {
  Connect2DError,
  createClient,
  polygons,
  reconstruct,
  reconstructImage,
  segments,
  toGeoJSON,
} from '../../client/js/connect2d.js';
import { startDaemon } from './daemon.mjs';
import { framePng, grayPng } from './png.mjs';

const MAX_POINTS = 1000;
const MAX_BODY_BYTES = 200000;

// Two concentric sampled circles: in components mode an outer curve and a hole.
const annulus = JSON.parse(readFileSync(new URL('../data/example-annulus.json', import.meta.url), 'utf8'));

/** n points on an ellipse, in a seeded shuffled order, as [x, y] pairs. */
function ellipse(n, seed = 7) {
  let state = seed;
  const random = () => {
    // LCG from Numerical Recipes: enough to shuffle deterministically.
    state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
    return state / 2 ** 32;
  };
  const points = [];
  for (let i = 0; i < n; ++i) {
    const a = (2 * Math.PI * i) / n;
    points.push([3 * Math.cos(a), 2 * Math.sin(a)]);
  }
  for (let i = n - 1; i > 0; --i) {
    const j = Math.floor(random() * (i + 1));
    [points[i], points[j]] = [points[j], points[i]];
  }
  return points;
}

function isError(code, status, check = () => {}) {
  return (e) => {
    assert.ok(e instanceof Connect2DError, `expected a Connect2DError, got ${e}`);
    assert.equal(e.code, code, e.message);
    assert.equal(e.status, status);
    check(e);
    return true;
  };
}

/** The cyclic sequence `ring` starting at its smallest index, so that rotations compare equal. */
function canonical(ring) {
  const k = ring.indexOf(Math.min(...ring));
  return [...ring.slice(k), ...ring.slice(0, k)];
}

describe('against connect2d-server', () => {
  let daemon;
  let client;

  before(async () => {
    daemon = await startDaemon({ args: ['--max-points', String(MAX_POINTS), '--max-body-bytes', String(MAX_BODY_BYTES)] });
    client = createClient({ baseUrl: daemon.url });
  });
  after(async () => {
    const { code } = await daemon.stop();
    assert.equal(code, 0, `the daemon did not drain cleanly; log:\n${daemon.log()}`);
  });

  test('every point form gives the same closed curve through all points', async () => {
    const pairs = ellipse(40);
    const forms = [
      pairs,
      pairs.map(([x, y]) => ({ x, y })),
      { x: pairs.map((p) => p[0]), y: pairs.map((p) => p[1]) },
      { x: Float64Array.from(pairs, (p) => p[0]), y: Float64Array.from(pairs, (p) => p[1]) },
    ];
    const results = [];
    for (const points of forms) results.push(await client.reconstruct(points, { times: false }));
    for (const r of results.slice(1)) assert.deepEqual(r, results[0]);
    const [r] = results;
    assert.equal(r.curves.length, 1);
    assert.equal(r.curves[0].closed, true);
    assert.deepEqual([...r.curves[0].indices].sort((a, b) => a - b), [...pairs.keys()]);
    assert.deepEqual(r.uncovered, []);
    // Points on an ellipse: the boundary visits them in angular order.
    const angles = r.curves[0].indices.map((i) => Math.atan2(pairs[i][1] / 2, pairs[i][0] / 3));
    let turns = 0;
    for (let i = 0; i < angles.length; ++i) {
      let d = angles[(i + 1) % angles.length] - angles[i];
      if (d < 0) d += 2 * Math.PI;
      turns += d;
    }
    assert.ok(Math.abs(turns - 2 * Math.PI) < 1e-9, 'one counter-clockwise turn');
    const [ring] = polygons(pairs, r);
    assert.equal(ring.length, pairs.length);
    assert.deepEqual(ring[0], pairs[r.curves[0].indices[0]]);
  });

  test('the standalone reconstruct() reaches the daemon from options.baseUrl', async () => {
    const r = await reconstruct(ellipse(12), { baseUrl: daemon.url, times: false, retries: 0 });
    assert.equal(r.curves.length, 1);
    assert.equal(r.curves[0].indices.length, 12);
  });

  test('mode components: an outer curve and a hole, one Polygon with an inner ring in GeoJSON', async () => {
    const single = await client.reconstruct(annulus, { times: false });
    assert.equal(single.curves.length, 1);
    const r = await client.reconstruct(annulus, { mode: 'components', times: false });
    assert.equal(r.curves.length, 2);
    const sizes = r.curves.map((c) => c.indices.length).sort((a, b) => a - b);
    assert.deepEqual(sizes, [16, 32]);

    const geo = await client.reconstruct(annulus, { mode: 'components', format: 'geojson' });
    assert.equal(geo.type, 'FeatureCollection');
    assert.deepEqual(geo.features.map((f) => f.properties.role), ['outer']);
    assert.equal(geo.features[0].geometry.coordinates.length, 2);
    // The client's conversion of the JSON answer is the server's GeoJSON answer. Through JSON,
    // because the server writes the input's -0.0 as 0.0, which deepEqual tells apart.
    assert.deepEqual(JSON.parse(JSON.stringify(toGeoJSON(annulus, r))), geo);
  });

  test('mode curves: open curves, whose GeoJSON from the client is the server\'s', async () => {
    // A quarter of a circle and a short segment far from it: neither closes.
    const arc = Array.from({ length: 12 }, (_, i) => {
      const a = (Math.PI / 2) * (i / 11);
      return [100 * Math.cos(a), 100 * Math.sin(a)];
    });
    const points = [...arc, [400, 400], [400, 380]];
    const r = await client.reconstruct(points, { mode: 'curves', times: false });
    assert.ok(r.curves.some((c) => c.closed === false), JSON.stringify(r.curves));
    assert.deepEqual(polygons(points, r).map((v) => v.length), r.curves.map((c) => c.indices.length), 'no vertex added to close a curve');
    const geo = await client.reconstruct(points, { mode: 'curves', format: 'geojson' });
    assert.deepEqual(JSON.parse(JSON.stringify(toGeoJSON(points, r))), geo);
  });

  test('delaunay engines: subdiv2d, and cgal where the server has it', async (t) => {
    const points = ellipse(30);
    const sub = await client.reconstruct(points, { delaunay: 'subdiv2d', times: false });
    assert.equal(sub.stats.engine, 'subdiv2d');
    const auto = await client.reconstruct(points, { delaunay: 'auto', times: false });
    assert.deepEqual(canonical(auto.curves[0].indices), canonical(sub.curves[0].indices));
    try {
      const cgal = await client.reconstruct(points, { delaunay: 'cgal', times: false });
      assert.equal(cgal.stats.engine, 'cgal');
      assert.deepEqual(canonical(cgal.curves[0].indices), canonical(sub.curves[0].indices));
    } catch (e) {
      if (!(e instanceof Connect2DError) || e.code !== 'engine_unavailable') throw e;
      assert.equal(e.status, 422);
      t.diagnostic('this server is built without CGAL');
    }
  });

  test('stages: the edges of each stage, drawable with segments()', async () => {
    const points = ellipse(20);
    const r = await client.reconstruct(points, { stages: true, times: false });
    assert.ok(r.stages, 'stages were asked for');
    for (const name of ['boundary_complex', 'enclosing_boundary', 'inflated_boundary', 'sculptured_boundary']) {
      const edges = r.stages[name];
      assert.ok(Array.isArray(edges) && edges.length >= points.length, name);
      const segs = segments(points, edges);
      assert.deepEqual(segs[0], [points[edges[0][0]], points[edges[0][1]]]);
    }
    const without = await client.reconstruct(points, { times: false });
    assert.equal(without.stages, undefined);
  });

  test('times: false leaves out times_ms and makes equal requests give equal answers', async () => {
    const points = ellipse(200);
    const texts = [];
    // Captures the raw answers: the client must not change what the server sent.
    const fetch = async (...args) => {
      const res = await globalThis.fetch(...args);
      texts.push(await res.clone().text());
      return res;
    };
    const quiet = createClient({ baseUrl: daemon.url, fetch });
    const a = await quiet.reconstruct(points, { times: false, stages: true });
    const b = await quiet.reconstruct(points, { times: false, stages: true });
    assert.equal(texts[0], texts[1]);
    assert.deepEqual(a, b);
    assert.equal(a.stats.times_ms, undefined);
    const timed = await quiet.reconstruct(points);
    assert.equal(typeof timed.stats.times_ms.total, 'number');
  });

  test('an image as Uint8Array, ArrayBuffer, Blob and File gives the frame and its hole', async () => {
    const png = framePng();
    const inputs = [png, png.buffer, new Blob([png]), new File([png], 'frame.png', { type: 'image/png' })];
    const results = [];
    for (const image of inputs) results.push(await client.reconstructImage(image, { times: false, seed: 3 }));
    for (const r of results.slice(1)) assert.deepEqual(r, results[0]);
    const [r] = results;
    assert.deepEqual(
      { width: r.image.width, height: r.image.height, format: r.image.format },
      { width: 64, height: 48, format: 'png' },
    );
    assert.equal(r.curves.length, 2);
    assert.equal(r.sampling.times_ms, undefined);
    for (const [x, y] of r.points) assert.ok(x >= 10 && x <= 53 && y >= 6 && y <= 41, `sample ${x},${y} off the frame`);
    const features = toGeoJSON(r).features;
    assert.deepEqual(features.map((f) => f.properties.role), ['outer']);
    assert.equal(features[0].properties.holes.length, 1);
    // The daemon's GeoJSON of the picture is the client's conversion of its JSON answer.
    const geo = await client.reconstructImage(inputs[0], { seed: 3, format: 'geojson' });
    assert.deepEqual(JSON.parse(JSON.stringify(toGeoJSON(r))), geo);
    const rings = polygons(r);
    assert.equal(rings.length, 2);
  });

  test('image parameters reach the server', async () => {
    const png = framePng();
    const largest = await client.reconstructImage(png, { largest_only: true, spacing: 4, mode: 'single', times: false });
    assert.equal(largest.spacing, 4);
    assert.equal(largest.curves.length, 1, 'mode single: one curve');
    // Inverted, the black background (with the hole) is the foreground.
    const inverted = await client.reconstructImage(png, { invert: true, times: false });
    assert.equal(inverted.sampling.method, 'silhouette');
    assert.notDeepEqual(inverted.points, (await client.reconstructImage(png, { times: false })).points);
    const edges = await client.reconstructImage(png, { method: 'edges', canny_low: 50, canny_high: 150, max_points: 500, times: false });
    assert.equal(edges.sampling.method, 'edges');
    assert.deepEqual(edges.sampling.canny, [50, 150]);
    // The camelCase spellings are the same parameters.
    const camel = await client.reconstructImage(png, { method: 'edges', cannyLow: 50, cannyHigh: 150, maxPoints: 500, times: false });
    assert.deepEqual(camel, edges);
    assert.deepEqual(await client.reconstructImage(png, { largestOnly: true, spacing: 4, mode: 'single', times: false }), largest);
    await assert.rejects(client.reconstructImage(png, { largestOnly: true, largest_only: false }),
      (e) => e.code === 'invalid_parameter' && /largestOnly and largest_only/.test(e.message));
    const thresholded = await reconstructImage(grayPng(32, 32, (x, y) => ((x - 16) ** 2 + (y - 16) ** 2 < 100 ? 200 : 40)), {
      baseUrl: daemon.url,
      threshold: 100,
      times: false,
    });
    assert.equal(thresholded.sampling.threshold, 100);
    assert.equal(thresholded.curves.length, 1);
    // stages: the edges of each stage, indexing the sampled points.
    const staged = await client.reconstructImage(png, { stages: true, times: false });
    assert.equal(largest.stages, undefined);
    assert.ok(staged.stages.boundary_complex.length > 0);
    for (const [a, b] of Object.values(staged.stages).flat()) assert.ok(a < staged.points.length && b < staged.points.length);
  });

  test('400: the server\'s codes and details for bad parameters and bad images', async () => {
    const png = framePng();
    await assert.rejects(client.reconstructImage(png, { threshold: 300 }),
      isError('invalid_parameter', 400, (e) => assert.equal(e.details.parameter, 'threshold')));
    await assert.rejects(client.reconstructImage(png, { canny_low: 9, canny_high: 3, method: 'edges' }),
      isError('invalid_parameter', 400, (e) => assert.equal(e.details.parameter, 'canny_low')));
    // A PNG signature followed by nothing useful.
    await assert.rejects(client.reconstructImage(png.subarray(0, 40)), (e) => {
      assert.ok(e instanceof Connect2DError);
      assert.equal(e.status, 400);
      assert.ok(['truncated', 'not_an_image'].includes(e.code), e.code);
      return true;
    });
    // Unknown bytes: the server names the formats it takes.
    await assert.rejects(client.reconstructImage(new TextEncoder().encode('GIF89a, not supported here')),
      isError('unsupported_media_type', 415, (e) => assert.ok(e.details.supported.includes('image/png'))));
  });

  test('404: a wrong base path gives not_found', async () => {
    const lost = createClient({ baseUrl: `${daemon.url}/api` });
    await assert.rejects(lost.reconstruct(ellipse(5)), isError('not_found', 404, (e) => assert.equal(e.details.path, '/api/v1/reconstruct')));
  });

  test('413: too many points, and a body over the limit', async () => {
    await assert.rejects(client.reconstruct(ellipse(MAX_POINTS + 1)),
      isError('too_many_points', 413, (e) => assert.equal(e.details.max_points, MAX_POINTS)));
    const big = new Uint8Array(MAX_BODY_BYTES + 1000);
    big.set(framePng());
    await assert.rejects(client.reconstructImage(big),
      isError('body_too_large', 413, (e) => assert.equal(e.details.max_body_bytes, MAX_BODY_BYTES)));
  });

  test('422: degenerate point sets', async () => {
    await assert.rejects(client.reconstruct([[0, 0], [1, 1], [2, 2], [3, 3]]), isError('collinear', 422));
    await assert.rejects(client.reconstruct([[0, 0], [1, 0], [0, 0]]), isError('too_few_points', 422));
    await assert.rejects(client.reconstruct([]), isError('too_few_points', 422));
  });

  test('health() answers ok, with the version and the engines of the build', async () => {
    const health = await client.health();
    assert.equal(health.status, 'ok');
    assert.equal(typeof health.version, 'string');
    assert.ok(health.engines.includes('subdiv2d'));
  });
});

describe('against connect2d-server with a token', () => {
  const TOKEN = 'correct-horse-battery-staple';
  let daemon;

  before(async () => {
    // Through the environment, as the daemon's help recommends for secrets.
    daemon = await startDaemon({ env: { CONNECT2D_TOKEN: TOKEN } });
  });
  after(() => daemon.stop());

  test('without the token or with a wrong one: unauthorized; with it: the answer', async () => {
    const points = ellipse(10);
    await assert.rejects(createClient({ baseUrl: daemon.url }).reconstruct(points), isError('unauthorized', 401));
    await assert.rejects(createClient({ baseUrl: daemon.url, token: 'wrong' }).reconstruct(points), isError('unauthorized', 401));
    await assert.rejects(reconstructImage(framePng(), { baseUrl: daemon.url }), isError('unauthorized', 401));
    const r = await createClient({ baseUrl: daemon.url, token: TOKEN }).reconstruct(points);
    assert.equal(r.curves[0].indices.length, 10);
    const image = await reconstructImage(framePng(), { baseUrl: daemon.url, token: TOKEN });
    assert.equal(image.curves.length, 2);
  });

  test('health() needs no token', async () => {
    assert.equal((await createClient({ baseUrl: daemon.url }).health()).status, 'ok');
  });
});
