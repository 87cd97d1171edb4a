// Timeouts, retries, aborts and unexpected answers, against small node:http servers that behave
// as a busy, broken or silent daemon would.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';

import { Connect2DError, createClient, reconstruct, reconstructImage } from '../../client/js/connect2d.js';

const square = [[0, 0], [1, 0], [1, 1], [0, 1]];
const ANSWER = { curves: [{ closed: true, indices: [0, 1, 2, 3] }], uncovered: [], duplicates: [], stats: {} };

/**
 * A loopback server whose n-th request (from 0) is answered by `handlers[min(n, last)]`, a
 * function (req, res) => void. Records each request's arrival time and headers.
 */
async function fakeServer(t, ...handlers) {
  const requests = [];
  const server = createServer((req, res) => {
    const n = requests.length;
    requests.push({ at: performance.now(), headers: req.headers, url: req.url, method: req.method, closed: false });
    req.on('close', () => { requests[n].closed = true; });
    req.resume();
    req.on('end', () => handlers[Math.min(n, handlers.length - 1)](req, res));
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  t.after(() => new Promise((resolve) => {
    server.closeAllConnections();
    server.close(resolve);
  }));
  return { url: `http://127.0.0.1:${server.address().port}`, requests };
}

function json(status, body, headers = {}) {
  return (req, res) => {
    res.writeHead(status, { 'Content-Type': 'application/json', ...headers });
    res.end(JSON.stringify(body));
  };
}

const ok = json(200, ANSWER);
const busy = (retryAfter) => json(503, { error: { code: 'queue_full', message: 'the server is busy; retry later', details: {} } },
  retryAfter === undefined ? {} : { 'Retry-After': String(retryAfter) });
const silent = () => {};

/**
 * A call stopped by its signal or a deadline rejects as fetch does: with a DOMException named
 * AbortError or TimeoutError (no Connect2DError), whose code is the client's aborted or timeout.
 */
function isStopped(name, check = () => {}) {
  return (e) => {
    assert.ok(e instanceof DOMException, `expected a DOMException, got ${e}`);
    assert.ok(!(e instanceof Connect2DError));
    assert.equal(e.name, name, e.message);
    assert.equal(e.code, name === 'AbortError' ? 'aborted' : 'timeout');
    check(e);
    return true;
  };
}
const isAbort = (check) => isStopped('AbortError', check);
const isTimeout = (check) => isStopped('TimeoutError', check);

function isError(code, status, check = () => {}) {
  return (e) => {
    assert.ok(e instanceof Connect2DError, `expected a Connect2DError, got ${e}`);
    assert.equal(e.code, code, e.message);
    assert.equal(e.status, status);
    check(e);
    return true;
  };
}

test('a server that never answers gives code "timeout" and the fetch is aborted', async (t) => {
  const server = await fakeServer(t, silent);
  const signals = [];
  const fetch = (url, init) => {
    signals.push(init.signal);
    return globalThis.fetch(url, init);
  };
  const client = createClient({ baseUrl: server.url, timeoutMs: 500, fetch });
  await assert.rejects(client.reconstruct(square), isTimeout());
  assert.equal(signals.length, 1, 'a timeout is not retried');
  assert.equal(signals[0].aborted, true, 'the fetch was aborted, not left running');
  // How far the request got in 500 ms depends on the machine; if it arrived, its connection is
  // closed now rather than left open until the server gives up.
  if (server.requests.length > 0) await waitFor(() => server.requests[0].closed);
  assert.ok(server.requests.length <= 1);
});

test('the timeout also covers an answer whose body never ends', async () => {
  // The headers come at once and the body never ends; as fetch does, the stream fails when the
  // request's signal aborts.
  const fetch = async (url, init) => new Response(new ReadableStream({
    start(controller) {
      controller.enqueue(new TextEncoder().encode('{"curves": ['));
      init.signal.addEventListener('abort', () => controller.error(init.signal.reason));
    },
  }), { status: 200, headers: { 'Content-Type': 'application/json' } });
  await assert.rejects(reconstruct(square, { baseUrl: 'http://unused.invalid', timeoutMs: 200, fetch }), isTimeout());
});

test('a real answer whose body stalls times out too', async (t) => {
  const server = await fakeServer(t, (req, res) => {
    res.writeHead(200, { 'Content-Type': 'application/json', 'Content-Length': '1000' });
    res.write('{"curves": [');
  });
  await assert.rejects(reconstruct(square, { baseUrl: server.url, timeoutMs: 500 }), isTimeout());
});

test('503 with Retry-After is retried until it succeeds', async (t) => {
  const server = await fakeServer(t, busy(0), busy(0), ok);
  const result = await createClient({ baseUrl: server.url }).reconstruct(square);
  assert.deepEqual(result, ANSWER);
  assert.equal(server.requests.length, 3);
});

test('Retry-After is honoured: the next attempt waits that long', async (t) => {
  const server = await fakeServer(t, busy(1), ok);
  await createClient({ baseUrl: server.url, retries: 1 }).reconstruct(square);
  assert.equal(server.requests.length, 2);
  // A lower bound only: a slow machine makes the gap longer, never shorter. The small margin
  // covers timer rounding between the client's clock and this one.
  const gap = server.requests[1].at - server.requests[0].at;
  assert.ok(gap >= 990, `the retry came ${gap.toFixed(0)} ms after the 503 that asked for 1 s`);
});

test('when retries run out the last error is given, with retryAfter', async (t) => {
  const server = await fakeServer(t, busy(0));
  await assert.rejects(createClient({ baseUrl: server.url, retries: 2 }).reconstruct(square),
    isError('queue_full', 503, (e) => assert.equal(e.retryAfter, 0)));
  assert.equal(server.requests.length, 3, 'one attempt and two retries');
});

test('a Retry-After beyond the deadline fails at once instead of waiting', async (t) => {
  const server = await fakeServer(t, busy(60), ok);
  await assert.rejects(createClient({ baseUrl: server.url, timeoutMs: 10000 }).reconstruct(square),
    isError('queue_full', 503, (e) => assert.equal(e.retryAfter, 60)));
  assert.equal(server.requests.length, 1);
});

test('502 and 504 from a proxy are retried; their non-JSON bodies give bad_response', async (t) => {
  const html = (status) => (req, res) => {
    res.writeHead(status, { 'Content-Type': 'text/html' });
    res.end(`<html><body><h1>${status} Bad Gateway</h1></body></html>`);
  };
  const server = await fakeServer(t, html(502), html(504), ok);
  assert.deepEqual(await createClient({ baseUrl: server.url }).reconstruct(square), ANSWER);
  assert.equal(server.requests.length, 3);

  const down = await fakeServer(t, html(502));
  await assert.rejects(createClient({ baseUrl: down.url, retries: 1 }).reconstruct(square),
    isError('bad_response', 502, (e) => assert.match(e.message, /502 Bad Gateway/)));
  assert.equal(down.requests.length, 2);
});

test('4xx and 500 are never retried', async (t) => {
  for (const [status, code] of [[400, 'parse_error'], [401, 'unauthorized'], [413, 'too_many_points'], [422, 'collinear'], [429, 'too_many_requests'], [500, 'internal']]) {
    const server = await fakeServer(t, json(status, { error: { code, message: code, details: { field: 'x' } } }, { 'Retry-After': '0' }), ok);
    await assert.rejects(createClient({ baseUrl: server.url, retries: 3 }).reconstruct(square),
      isError(code, status, (e) => assert.deepEqual(e.details, { field: 'x' })));
    assert.equal(server.requests.length, 1, `${status} must not be retried`);
  }
});

test('network errors are retried, then reported as network_error', async (t) => {
  // A port that was free a moment ago: nothing listens there, connections are refused.
  const probe = createServer();
  await new Promise((resolve) => probe.listen(0, '127.0.0.1', resolve));
  const deadUrl = `http://127.0.0.1:${probe.address().port}`;
  await new Promise((resolve) => probe.close(resolve));
  let attempts = 0;
  const counting = (...args) => {
    ++attempts;
    return globalThis.fetch(...args);
  };
  await assert.rejects(createClient({ baseUrl: deadUrl, retries: 2, fetch: counting }).reconstruct(square),
    isError('network_error', 0));
  assert.equal(attempts, 3);

  // One connection reset, then the server answers.
  const server = await fakeServer(t, ok);
  let first = true;
  const flaky = (...args) => {
    if (first) {
      first = false;
      return Promise.reject(new TypeError('fetch failed', { cause: new Error('ECONNRESET') }));
    }
    return globalThis.fetch(...args);
  };
  assert.deepEqual(await createClient({ baseUrl: server.url, fetch: flaky }).reconstruct(square), ANSWER);
  assert.equal(server.requests.length, 1);
});

test('a signal aborts a request in flight, and an aborted signal sends nothing', async (t) => {
  const server = await fakeServer(t, silent);
  const client = createClient({ baseUrl: server.url, timeoutMs: 0 });
  const controller = new AbortController();
  const pending = client.reconstruct(square, { signal: controller.signal });
  await waitFor(() => server.requests.length === 1);
  controller.abort();
  await assert.rejects(pending, isAbort());
  await waitFor(() => server.requests[0].closed);

  await assert.rejects(client.reconstruct(square, { signal: AbortSignal.abort() }), isAbort());
  assert.equal(server.requests.length, 1);
});

test('a signal also ends the wait between retries', async (t) => {
  const server = await fakeServer(t, busy(60));
  const controller = new AbortController();
  const pending = createClient({ baseUrl: server.url, timeoutMs: 0 }).reconstruct(square, { signal: controller.signal });
  await waitFor(() => server.requests.length === 1);
  // The client now waits 60 s before retrying; the abort must end that wait.
  setTimeout(() => controller.abort(), 50);
  await assert.rejects(pending, isAbort());
  assert.equal(server.requests.length, 1);
});

test('a 200 that is not JSON gives bad_response', async (t) => {
  const server = await fakeServer(t, (req, res) => {
    res.writeHead(200, { 'Content-Type': 'text/html' });
    res.end('<html>a captive portal</html>');
  });
  await assert.rejects(createClient({ baseUrl: server.url }).reconstruct(square), isError('bad_response', 200));
  assert.equal(server.requests.length, 1);
});

test('the token goes in the Authorization header, and health() is one GET without retries', async (t) => {
  const server = await fakeServer(t, ok, json(503, { error: { code: 'draining', message: 'x', details: {} } }, { 'Retry-After': '0' }));
  const client = createClient({ baseUrl: `${server.url}/`, token: 'abc' });
  await client.reconstruct(square);
  assert.equal(server.requests[0].headers.authorization, 'Bearer abc');
  assert.equal(server.requests[0].headers['content-type'], 'application/json');
  assert.equal(server.requests[0].url, '/v1/reconstruct');
  await assert.rejects(client.health(), isError('draining', 503));
  assert.equal(server.requests.length, 2);
  assert.equal(server.requests[1].method, 'GET');
  assert.equal(server.requests[1].url, '/healthz');
});

test('retries: 0 makes exactly one attempt', async (t) => {
  const server = await fakeServer(t, busy(0), ok);
  await assert.rejects(createClient({ baseUrl: server.url, retries: 0 }).reconstruct(square), isError('queue_full', 503));
  assert.equal(server.requests.length, 1);
});

test('aborts reject with a DOMException named AbortError, deadlines with one named TimeoutError, as fetch does', async (t) => {
  const server = await fakeServer(t, silent);
  const controller = new AbortController();
  const pending = createClient({ baseUrl: server.url, timeoutMs: 0 }).reconstruct(square, { signal: controller.signal });
  await waitFor(() => server.requests.length === 1);
  const reason = new Error('the user left the page');
  controller.abort(reason);
  // The signal's reason is kept as the cause, as code that aborts with a reason expects to find it.
  await assert.rejects(pending, isAbort((e) => assert.equal(e.cause, reason)));
  await assert.rejects(createClient({ baseUrl: server.url, timeoutMs: 100 }).reconstruct(square),
    isTimeout((e) => assert.match(e.message, /within 100 ms/)));
  await assert.rejects(createClient({ baseUrl: server.url, timeoutMs: 0 }).reconstruct(square, { signal: AbortSignal.timeout(100) }),
    isTimeout((e) => assert.equal(e.cause.name, 'TimeoutError')));
  await assert.rejects(createClient({ baseUrl: server.url }).reconstruct(square, { signal: AbortSignal.abort() }), isAbort());
  await assert.rejects(reconstruct(square, { baseUrl: server.url, timeoutMs: 50 }), isTimeout());
  await assert.rejects(createClient({ baseUrl: server.url }).health({ signal: AbortSignal.abort() }), isAbort());
  // The image endpoint stops the same way.
  await assert.rejects(createClient({ baseUrl: server.url, timeoutMs: 100 }).reconstructImage(new Uint8Array(8)), isTimeout());
});

/** `n` points on a spiral, as [x, y] pairs. */
const spiral = (n) => Array.from({ length: n }, (_, i) => [Math.cos(i / 50) * (1 + i / 100), Math.sin(i / 50) * (1 + i / 100)]);

test('50,000 points: an abort 50 ms after the call rejects at once, while they are checked, written or sent', async () => {
  // A fetch that, as a browser's, does its work off the event loop: what is measured is the
  // client's own checking and writing. It ends with its signal, as fetch does.
  let sent_at;
  const pending_fetch = (url, init) => {
    sent_at = performance.now();
    return new Promise((resolve, reject) => init.signal.addEventListener('abort', () => reject(init.signal.reason)));
  };
  const answering = async () => new Response(JSON.stringify(ANSWER), { status: 200 });
  const client = createClient({ baseUrl: 'http://127.0.0.1:1', timeoutMs: 0, fetch: pending_fetch });
  for (const [form, points] of [['[x, y]', spiral(50000)], ['{x, y}', spiral(50000).map(([x, y]) => ({ x, y }))]]) {
    // Measured on a second call, as a page makes it: the first one also pays for compiling the
    // client and for moving the freshly made points out of the young heap.
    await createClient({ fetch: answering }).reconstruct(points);
    // The longest the event loop waited for a turn while the call ran.
    let longest = 0;
    let last = performance.now();
    const ticker = setInterval(() => {
      const now = performance.now();
      longest = Math.max(longest, now - last);
      last = now;
    }, 1);
    const controller = new AbortController();
    sent_at = undefined;
    const start = performance.now();
    const pending = client.reconstruct(points, { signal: controller.signal });
    let aborted_at;
    setTimeout(() => {
      aborted_at = performance.now();
      controller.abort();
    }, 50);
    await assert.rejects(pending, isAbort());
    const end = performance.now();
    clearInterval(ticker);
    const ms = (t) => `${(t - start).toFixed(1)} ms`;
    console.log(`${form}: sent after ${sent_at === undefined ? '(not sent)' : ms(sent_at)}, aborted after ${ms(aborted_at)}, ` +
      `rejected after ${ms(end)} (${(end - aborted_at).toFixed(1)} ms after the abort); longest wait for the event loop ${longest.toFixed(1)} ms`);
    // A generous bound: a loaded machine runs late, a call that held the event loop would not.
    assert.ok(end - start < 250, `rejected ${ms(end)} after the call`);
  }
});

/** Busy for `ms`, as a slow device is when it checks or writes a point. */
function spin(ms) {
  const until = performance.now() + ms;
  while (performance.now() < until);
}

/**
 * Asserts that a call with `points` rejects with an AbortError and sends nothing, when
 * `controller` aborts: `abort_now` aborts right after the call, else the points do.
 */
async function abortsBeforeSending(points, controller, abort_now = false) {
  let sent = 0;
  const fetch = () => {
    ++sent;
    return new Promise(() => {});
  };
  const pending = createClient({ baseUrl: 'http://127.0.0.1:1', fetch, timeoutMs: 0 }).reconstruct(points, { signal: controller.signal });
  // An abort right after the call is seen at the end of the slice the call has run up to.
  if (abort_now) controller.abort();
  await assert.rejects(pending, isAbort((e) => assert.match(e.message, /before it was sent/)));
  assert.equal(sent, 0);
}

test('checking a large point set lets the event loop run, and an abort given then stops it before the end', async () => {
  // Points whose coordinates take 20 us each to read: the check runs long on any machine. A timer
  // set when the check starts aborts; if the check held the event loop, it would reach the last point.
  const n = 5000;
  const controller = new AbortController();
  let read_last = false;
  const points = Array.from({ length: n }, (_, i) => ({
    get x() {
      if (i === 0) setTimeout(() => controller.abort(), 0);
      if (i === n - 1) read_last = true;
      spin(0.02);
      return i;
    },
    y: i % 7,
  }));
  await abortsBeforeSending(points, controller);
  assert.equal(read_last, false, 'the check went on to the last point after the abort');
});

test('writing a large point set lets the event loop run, and an abort given then stops it before the end', async () => {
  // JSON.stringify calls a point's toJSON: here it takes 20 us, and the first one sets the timer
  // that aborts, so that the abort comes while the points are being written, after their check.
  const n = 5000;
  const controller = new AbortController();
  let wrote_last = false;
  const points = spiral(n).map((p, i) => Object.assign(p, {
    toJSON() {
      if (i === 0) setTimeout(() => controller.abort(), 0);
      if (i === n - 1) wrote_last = true;
      spin(0.02);
      return [p[0], p[1]];
    },
  }));
  await abortsBeforeSending(points, controller);
  assert.equal(wrote_last, false, 'the writing went on to the last point after the abort');
});

test('timeoutMs counts from the call: a check that runs past it ends with a TimeoutError, and nothing is sent', async () => {
  // Points whose coordinates take 20 us each to read: 5,000 of them take 100 ms or more to check,
  // on any machine, against a timeout of 30 ms.
  const n = 5000;
  let read_last = false;
  const points = Array.from({ length: n }, (_, i) => ({
    get x() {
      if (i === n - 1) read_last = true;
      spin(0.02);
      return i;
    },
    y: i % 7,
  }));
  let sent = 0;
  const fetch = () => {
    ++sent;
    return new Promise(() => {});
  };
  const start = performance.now();
  const pending = createClient({ baseUrl: 'http://127.0.0.1:1', fetch, timeoutMs: 30 }).reconstruct(points);
  await assert.rejects(pending, isTimeout((e) => assert.match(e.message, /30 ms/)));
  const ms = performance.now() - start;
  console.log(`timeoutMs 30 with a check of 100 ms or more: rejected after ${ms.toFixed(1)} ms`);
  assert.equal(sent, 0);
  assert.equal(read_last, false, 'the check went on to the last point after the deadline');
  assert.ok(ms < 250, `rejected ${ms.toFixed(1)} ms after the call`);
});

test('the time spent checking counts against the exchange: one deadline for the whole call', async (t) => {
  // Points whose x takes 20 us to read, read about four times each while they are checked and
  // copied into two arrays: some 80 ms before the request goes out, then a server that never
  // answers. With one deadline the call ends 200 ms after it started, some 120 ms after sending,
  // not a full timeout after sending.
  const server = await fakeServer(t, silent);
  const n = 1000;
  const points = Array.from({ length: n }, (_, i) => ({
    get x() {
      spin(0.02);
      return i;
    },
    y: i % 7,
  }));
  const start = performance.now();
  await assert.rejects(createClient({ baseUrl: server.url, timeoutMs: 200, retries: 0 }).reconstruct(points), isTimeout());
  const end = performance.now();
  const sent = server.requests[0]?.at;
  assert.ok(sent !== undefined, 'the request was sent');
  console.log(`checked and written in ${(sent - start).toFixed(1)} ms, rejected ${(end - start).toFixed(1)} ms after the call`);
  assert.ok(end - sent < 170, `the call went on ${(end - sent).toFixed(1)} ms after sending: a second full timeout`);
});

test('a large point set can be aborted while it is checked and written, before anything is sent', async () => {
  const points = Array.from({ length: 200000 }, (_, i) => [Math.cos(i), Math.sin(i) + i * 1e-6]);
  await abortsBeforeSending(points, new AbortController(), true);
});

test('a large point set is written as JSON.stringify writes it', async () => {
  const points = Array.from({ length: 30000 }, (_, i) => [i / 7, -i / 3]);
  const objects = points.slice(0, 20000).map(([x, y]) => ({ x, y }));
  const bodies = [];
  const fetch = async (url, init) => {
    bodies.push(init.body);
    return new Response(JSON.stringify(ANSWER), { status: 200, headers: { 'Content-Type': 'application/json' } });
  };
  const client = createClient({ baseUrl: 'http://127.0.0.1:1', fetch });
  await client.reconstruct(points, { mode: 'components', times: false });
  await client.reconstruct(objects);
  assert.equal(bodies[0], JSON.stringify({ points, options: { mode: 'components', times: false } }));
  assert.equal(bodies[1], JSON.stringify({ x: objects.map((p) => p.x), y: objects.map((p) => p.y) }));
});

test('a base URL without http:// or https:// is refused when the client is made, not retried as a network error', () => {
  for (const baseUrl of ['127.0.0.1:8080', 'localhost:8080/', 'ftp://example.org', 'http://', 'example.org']) {
    assert.throws(() => createClient({ baseUrl }), (e) => e instanceof Connect2DError && e.code === 'invalid_option' &&
      e.details.field === 'baseUrl' && e.message.includes(JSON.stringify(baseUrl)), baseUrl);
  }
  for (const baseUrl of ['', '/api', 'http://127.0.0.1:8080', 'HTTPS://example.org/connect2d/']) createClient({ baseUrl });
});

test('the standalone functions refuse such a base URL before sending, once', async () => {
  let sent = 0;
  const fetch = () => {
    ++sent;
    return Promise.reject(new TypeError('fetch failed'));
  };
  for (const call of [() => reconstruct(square, { baseUrl: '127.0.0.1:8080', fetch }), () => reconstructImage(new Uint8Array(8), { baseUrl: 'localhost:8080', fetch })]) {
    await assert.rejects(call(), isError('invalid_option', 0, (e) => assert.equal(e.details.field, 'baseUrl')));
  }
  assert.equal(sent, 0);
});

/** Resolves once `condition()` holds; the test's own timeout bounds the wait. */
async function waitFor(condition) {
  while (!condition()) await new Promise((resolve) => setTimeout(resolve, 10));
}
