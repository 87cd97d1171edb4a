// What the client checks and computes without a server: point sets, options and parameters
// refused before sending, the request it builds, the Content-Type it picks, and the drawing
// helpers.

import { test } from 'node:test';
import assert from 'node:assert/strict';

import {
  Connect2DError,
  createClient,
  polygons,
  reconstruct,
  reconstructImage,
  segments,
  toGeoJSON,
} from '../../client/js/connect2d.js';
import { framePng } from './png.mjs';

/** A fetch that records each request and answers `answer` (JSON). */
function recordingFetch(answer = { curves: [], uncovered: [], duplicates: [], stats: {} }) {
  const calls = [];
  const fetch = async (url, init) => {
    calls.push({ url, init });
    return new Response(JSON.stringify(answer), { status: 200, headers: { 'Content-Type': 'application/json' } });
  };
  return { calls, fetch };
}

async function rejectsWith(promise, code, check = () => {}) {
  await assert.rejects(promise, (e) => {
    assert.ok(e instanceof Connect2DError, `expected a Connect2DError, got ${e}`);
    assert.equal(e.code, code, e.message);
    assert.equal(e.status, 0);
    check(e);
    return true;
  });
}

const square = [[0, 0], [1, 0], [1, 1], [0, 1]];

test('points with non-finite or non-number coordinates are refused before sending', async () => {
  const { calls, fetch } = recordingFetch();
  const client = createClient({ baseUrl: 'http://unused.invalid', fetch });
  const cases = [
    [[[0, 0], [1, NaN], [1, 1]], 'points[1][1]', 1],
    [[[0, 0], [1, 0], [Infinity, 1]], 'points[2][0]', 2],
    [[[0, 0], ['1', 0], [1, 1]], 'points[1][0]', 1],
    [[[0, 0], [1, 0], [1, null]], 'points[2][1]', 2],
    [[{ x: 0, y: 0 }, { x: 1, y: -Infinity }, { x: 1, y: 1 }], 'points[1].y', 1],
    [[{ x: 0, y: 0 }, { x: 1 }, { x: 1, y: 1 }], 'points[1].y', 1],
    [{ x: [0, 1, 1], y: [0, 0, NaN] }, 'y[2]', 2],
    [{ x: new Float64Array([0, 1, NaN]), y: [0, 0, 1] }, 'x[2]', 2],
  ];
  for (const [points, field, index] of cases) {
    await rejectsWith(client.reconstruct(points), 'invalid_points', (e) => {
      assert.equal(e.details.field, field);
      assert.equal(e.details.index, index);
    });
  }
  assert.equal(calls.length, 0, 'nothing may be sent');
});

test('point sets of the wrong shape are refused before sending', async () => {
  const { calls, fetch } = recordingFetch();
  const client = createClient({ baseUrl: 'http://unused.invalid', fetch });
  const cases = [
    [[[0, 0], [1, 0, 2], [1, 1]], 'points[1]'],
    [[[0, 0], new Float64Array(3), [1, 1]], 'points[1]'],
    [[[0, 0], [1], [1, 1]], 'points[1]'],
    [[[0, 0], 5, [1, 1]], 'points[1]'],
    [[[0, 0], null, [1, 1]], 'points[1]'],
    [{ x: [0, 1, 1], y: [0, 0] }, 'y'],
    [{ x: 'abc', y: [0, 0, 1] }, 'x'],
    [{ x: [0, 1, 1] }, 'y'],
    ['0 0\n1 0\n1 1', 'points'],
    [null, 'points'],
    [undefined, 'points'],
    [new Float64Array([0, 0, 1, 0, 1, 1]), 'points'],
  ];
  for (const [points, field] of cases) {
    await rejectsWith(client.reconstruct(points), 'invalid_points', (e) => assert.equal(e.details.field, field));
  }
  assert.equal(calls.length, 0);
});

test('options are checked: unknown names and wrong values are refused', async () => {
  const { calls, fetch } = recordingFetch();
  const client = createClient({ baseUrl: 'http://unused.invalid', fetch });
  const cases = [
    [{ mode: 'component' }, 'options.mode'],
    [{ mode: 'curve' }, 'options.mode'],
    [{ delaunay: 'qhull' }, 'options.delaunay'],
    [{ stages: 'yes' }, 'options.stages'],
    [{ times: 0 }, 'options.times'],
    [{ format: 'svg' }, 'options.format'],
    [{ mdoe: 'components' }, 'options.mdoe'],
    // A client setting belongs to createClient(), not to a bound client's call.
    [{ baseUrl: 'http://elsewhere.invalid' }, 'options.baseUrl'],
  ];
  for (const [options, field] of cases) {
    await rejectsWith(client.reconstruct(square, options), 'invalid_option', (e) => assert.equal(e.details.field, field));
  }
  await rejectsWith(client.reconstruct(square, 'components'), 'invalid_option');
  await rejectsWith(client.reconstruct(square, { mode: 'open' }), 'invalid_option', (e) => {
    assert.deepEqual(e.details.allowed, ['single', 'components', 'curves']);
    assert.match(e.message, /"curves"/);
  });
  assert.equal(calls.length, 0);
});

test('every mode is sent as options.mode, curves included', async () => {
  const { calls, fetch } = recordingFetch();
  const client = createClient({ fetch });
  for (const mode of ['single', 'components', 'curves']) await client.reconstruct(square, { mode });
  await reconstruct(square, { fetch, mode: 'curves', stages: true });
  assert.deepEqual(calls.map((c) => JSON.parse(c.init.body).options), [
    { mode: 'single' },
    { mode: 'components' },
    { mode: 'curves' },
    { mode: 'curves', stages: true },
  ]);
});

test('image parameters are checked by name and type', async () => {
  const { calls, fetch } = recordingFetch();
  const client = createClient({ baseUrl: 'http://unused.invalid', fetch });
  const png = framePng();
  const cases = [
    [{ method: 'contour' }, 'method'],
    [{ mode: 'all' }, 'mode'],
    [{ threshold: '128' }, 'threshold'],
    [{ spacing: NaN }, 'spacing'],
    [{ max_points: 2.5 }, 'max_points'],
    [{ invert: 'true' }, 'invert'],
    [{ seed: -1 }, 'seed'],
    [{ seed: '12a' }, 'seed'],
    [{ largest: true }, 'largest'],
    [{ largestOnly: 'yes' }, 'largestOnly'],
    [{ maxPoints: 2.5 }, 'maxPoints'],
  ];
  for (const [params, field] of cases) {
    await rejectsWith(client.reconstructImage(png, params), 'invalid_parameter', (e) => assert.equal(e.details.field, field));
  }
  await rejectsWith(client.reconstructImage('shape.png'), 'invalid_image');
  await rejectsWith(client.reconstructImage({ width: 3, height: 3 }), 'invalid_image');
  assert.equal(calls.length, 0);
});

test('client settings are checked when the client is made', () => {
  const bad = [
    { baseUrl: 8080 },
    { timeoutMs: -1 },
    { timeoutMs: '5s' },
    { retries: 1.5 },
    { retries: -1 },
    { token: 42 },
    { fetch: 'fetch' },
  ];
  for (const settings of bad) {
    assert.throws(() => createClient(settings), (e) => e instanceof Connect2DError && e.code === 'invalid_option');
  }
});

test('the request: path, body for each point form, options, format and token', async () => {
  const { calls, fetch } = recordingFetch();
  const client = createClient({ baseUrl: 'http://example.invalid:8080/', token: 's3cret', fetch });

  await client.reconstruct(square);
  await client.reconstruct(square.map(([x, y]) => ({ x, y })), { mode: 'components', stages: true, times: false });
  await client.reconstruct({ x: new Float32Array([0, 1, 1, 0]), y: [0, 0, 1, 1] }, { format: 'geojson', delaunay: 'subdiv2d' });
  await client.reconstruct(square.map((p) => Float64Array.from(p)));

  assert.equal(calls.length, 4);
  const [first, second, third, fourth] = calls;
  assert.equal(first.url, 'http://example.invalid:8080/v1/reconstruct');
  assert.equal(first.init.method, 'POST');
  assert.equal(first.init.headers['Content-Type'], 'application/json');
  assert.equal(first.init.headers.Authorization, 'Bearer s3cret');
  assert.deepEqual(JSON.parse(first.init.body), { points: square });

  assert.deepEqual(JSON.parse(second.init.body), {
    x: [0, 1, 1, 0],
    y: [0, 0, 1, 1],
    options: { mode: 'components', stages: true, times: false },
  });

  assert.equal(third.url, 'http://example.invalid:8080/v1/reconstruct?format=geojson');
  assert.equal(third.init.headers.Accept, 'application/geo+json');
  // A typed array is sent as a JSON array, not as an object with numbered keys.
  assert.deepEqual(JSON.parse(third.init.body), { x: [0, 1, 1, 0], y: [0, 0, 1, 1], options: { delaunay: 'subdiv2d' } });
  assert.deepEqual(JSON.parse(fourth.init.body), { x: [0, 1, 1, 0], y: [0, 0, 1, 1] });
});

test('fetch is called as a plain function, as browsers require of window.fetch', async () => {
  // A browser's fetch throws "Illegal invocation" when called with another object as `this`.
  let receivers = 0;
  const strictFetch = function (url, init) {
    if (this !== undefined && this !== globalThis) throw new TypeError('Illegal invocation');
    receivers += 1;
    return recordingFetch().fetch(url, init);
  };
  const client = createClient({ baseUrl: 'http://example.invalid', fetch: strictFetch, retries: 0 });
  await client.reconstruct(square);
  await client.health();
  assert.equal(receivers, 2);
});

test('the standalone functions take the client settings from the options', async () => {
  const { calls, fetch } = recordingFetch();
  await reconstruct(square, { baseUrl: 'http://a.invalid', token: 't', fetch, mode: 'single', retries: 0, timeoutMs: 1000 });
  await reconstructImage(framePng(), { baseUrl: 'http://b.invalid', fetch, invert: true, seed: 9223372036854775807n, times: false });
  assert.equal(calls[0].url, 'http://a.invalid/v1/reconstruct');
  assert.equal(calls[0].init.headers.Authorization, 'Bearer t');
  assert.deepEqual(JSON.parse(calls[0].init.body), { points: square, options: { mode: 'single' } });
  assert.equal(calls[1].url, 'http://b.invalid/v1/reconstruct/image?invert=true&seed=9223372036854775807&times=false');
  assert.equal(calls[1].init.headers.Authorization, undefined);
});

test('the image Content-Type comes from the blob, else from the magic bytes', async () => {
  const { calls, fetch } = recordingFetch();
  const client = createClient({ fetch });
  const bytes = (...b) => new Uint8Array([...b, ...new Array(16).fill(0)]);
  const riff = bytes(0x52, 0x49, 0x46, 0x46, 1, 2, 3, 4, 0x57, 0x45, 0x42, 0x50);
  const cases = [
    [framePng(), 'image/png'],
    [framePng().buffer, 'image/png'],
    [bytes(0xff, 0xd8, 0xff, 0xe0), 'image/jpeg'],
    [bytes(0x42, 0x4d), 'image/bmp'],
    [bytes(0x49, 0x49, 0x2a, 0x00), 'image/tiff'],
    [bytes(0x4d, 0x4d, 0x00, 0x2a), 'image/tiff'],
    [riff, 'image/webp'],
    [new DataView(riff.buffer), 'image/webp'],
    [bytes(0x47, 0x49, 0x46, 0x38), 'application/octet-stream'],
    [new Blob([framePng()]), 'image/png'],
    [new Blob([framePng()], { type: 'application/octet-stream' }), 'image/png'],
    [new Blob([bytes(0xff, 0xd8, 0xff)], { type: 'image/jpeg' }), 'image/jpeg'],
    [new Blob([bytes(0x47, 0x49, 0x46, 0x38)], { type: 'image/gif' }), 'image/gif'],
    [new File([framePng()], 'drop', { type: '' }), 'image/png'],
  ];
  for (const [image] of cases) await client.reconstructImage(image);
  assert.equal(calls.length, cases.length);
  cases.forEach(([, type], i) => {
    assert.equal(calls[i].init.headers['Content-Type'], type, `case ${i}`);
    assert.equal(calls[i].url, '/v1/reconstruct/image', 'no baseUrl: same origin');
  });
  // The bytes go as they are: a view into a larger buffer sends only its own bytes.
  const whole = new Uint8Array([9, 9, ...framePng(), 9]);
  await client.reconstructImage(whole.subarray(2, whole.length - 1));
  const sent = calls.at(-1).init.body;
  assert.deepEqual(new Uint8Array(sent.buffer, sent.byteOffset, sent.byteLength), framePng());
});

test('polygons gives the [x, y] ring of each curve from every point form', () => {
  const result = { curves: [{ closed: true, indices: [0, 1, 2, 3] }, { closed: true, indices: [4, 6, 5] }] };
  const pairs = [[0, 0], [2, 0], [2, 2], [0, 2], [0.5, 0.5], [1, 1], [1.5, 0.5]];
  const expected = [
    [[0, 0], [2, 0], [2, 2], [0, 2]],
    [[0.5, 0.5], [1.5, 0.5], [1, 1]],
  ];
  assert.deepEqual(polygons(pairs, result), expected);
  assert.deepEqual(polygons(pairs.map(([x, y]) => ({ x, y })), result), expected);
  assert.deepEqual(polygons(pairs.map((p) => Float64Array.from(p)), result), expected);
  assert.deepEqual(polygons({ x: pairs.map((p) => p[0]), y: Float64Array.from(pairs, (p) => p[1]) }, result), expected);
  // The image endpoint's answer carries its points.
  assert.deepEqual(polygons({ ...result, points: pairs }), expected);
});

test('polygons lists an open curve from end to end, never closed, and a lone point alone', () => {
  const pts = [[0, 0], [4, 0], [4, 4], [10, 0], [11, 2], [12, 0], [13, 2], [20, 20]];
  const result = {
    curves: [
      { closed: true, indices: [0, 1, 2] },
      { closed: false, indices: [5, 3, 6, 4] },
      { closed: false, indices: [7] },
    ],
  };
  assert.deepEqual(polygons(pts, result), [
    [[0, 0], [4, 0], [4, 4]],
    [[12, 0], [10, 0], [13, 2], [11, 2]],
    [[20, 20]],
  ]);
});

test('segments gives the end points of index pairs', () => {
  const pts = { x: [0, 3, 3], y: [0, 0, 4] };
  assert.deepEqual(segments(pts, [[0, 1], [2, 0]]), [[[0, 0], [3, 0]], [[3, 4], [0, 0]]]);
});

test('toGeoJSON: one Polygon per outer boundary with its holes as clockwise inner rings', () => {
  // 0 around 1 (a hole, given counter-clockwise), 2 an island in 1 (given clockwise), 3 open.
  const pts = [[0, 0], [9, 0], [9, 9], [0, 9], [1, 1], [8, 1], [8, 8], [1, 8], [3, 3], [3, 6], [6, 6], [6, 3], [20, 20], [21, 21], [2, 2]];
  const result = {
    curves: [
      { closed: true, indices: [0, 1, 2, 3] },
      { closed: true, indices: [4, 5, 6, 7] },
      { closed: true, indices: [8, 9, 10, 11] },
      { closed: false, indices: [12, 13] },
    ],
    uncovered: [14],
  };
  assert.deepEqual(toGeoJSON(pts, result), {
    type: 'FeatureCollection',
    features: [
      {
        type: 'Feature',
        geometry: {
          type: 'Polygon',
          coordinates: [
            [[0, 0], [9, 0], [9, 9], [0, 9], [0, 0]],
            [[1, 8], [8, 8], [8, 1], [1, 1], [1, 8]],
          ],
        },
        properties: { role: 'outer', curve: 0, indices: [0, 1, 2, 3], holes: [{ curve: 1, indices: [7, 6, 5, 4] }], parent: null },
      },
      {
        type: 'Feature',
        geometry: { type: 'Polygon', coordinates: [[[6, 3], [6, 6], [3, 6], [3, 3], [6, 3]]] },
        properties: { role: 'outer', curve: 2, indices: [11, 10, 9, 8], holes: [], parent: 1 },
      },
      {
        type: 'Feature',
        geometry: { type: 'LineString', coordinates: [[20, 20], [21, 21]] },
        properties: { role: 'open', curve: 3, indices: [12, 13], closed: false },
      },
      {
        type: 'Feature',
        geometry: { type: 'MultiPoint', coordinates: [[2, 2]] },
        properties: { role: 'uncovered', indices: [14] },
      },
    ],
  });
});

test('toGeoJSON: an open stroke keeps its ends apart, a lone point is a Point, no point no geometry', () => {
  // The points of the stroke turn clockwise: an open curve has no orientation to read a role from.
  const pts = [[0, 0], [0, 5], [5, 5], [5, 0], [9, 9]];
  const result = {
    curves: [
      { closed: false, indices: [0, 1, 2, 3] },
      { closed: false, indices: [4] },
      { closed: false, indices: [] },
    ],
  };
  const open = { role: 'open', closed: false };
  assert.deepEqual(toGeoJSON(pts, result).features, [
    { type: 'Feature', geometry: { type: 'LineString', coordinates: [[0, 0], [0, 5], [5, 5], [5, 0]] }, properties: { curve: 0, indices: [0, 1, 2, 3], ...open } },
    { type: 'Feature', geometry: { type: 'Point', coordinates: [9, 9] }, properties: { curve: 1, indices: [4], ...open } },
    { type: 'Feature', geometry: null, properties: { curve: 2, indices: [], ...open } },
  ]);
});

test('Connect2DError carries status, code, details and retryAfter', () => {
  const e = new Connect2DError('busy', { status: 503, code: 'queue_full', details: { queue: 1 }, retryAfter: 1 });
  assert.ok(e instanceof Error);
  assert.equal(e.name, 'Connect2DError');
  assert.equal(e.message, 'busy');
  assert.equal(e.status, 503);
  assert.equal(e.code, 'queue_full');
  assert.deepEqual(e.details, { queue: 1 });
  assert.equal(e.retryAfter, 1);
  const plain = new Connect2DError('x');
  assert.equal(plain.status, 0);
  assert.deepEqual(plain.details, {});
  assert.equal(plain.retryAfter, undefined);
});
