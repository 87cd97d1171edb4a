// JavaScript client for the connect2d HTTP daemon (connect2d-server), for browsers and Node 20.
//
// One self-contained ES module with no imports, so that a page can load it as it is served
// (`import { reconstruct } from '/js/connect2d.js'`). It speaks the API in the daemon's
// /openapi.json: points are checked here before they are sent, the daemon's errors come back as
// Connect2DError with the server's code, and requests the server could not take (502, 503, 504,
// network failures) are retried with backoff.
//
// Types: connect2d.d.ts next to this file.

/** The client's own error codes; every other code is the server's `error.code`. */
const NETWORK_ERROR = 'network_error';
const TIMEOUT = 'timeout';
const ABORTED = 'aborted';
const BAD_RESPONSE = 'bad_response';

const MODES = ['single', 'components', 'curves'];
const DELAUNAY_ENGINES = ['auto', 'subdiv2d', 'cgal'];
const FORMATS = ['json', 'geojson'];
const IMAGE_METHODS = ['silhouette', 'edges'];

// Statuses that mean "this request was not processed, another attempt may be": a full queue or a
// draining daemon (503, with Retry-After), and a proxy in front of it that found no healthy
// upstream (502, 504). A 4xx would fail the same way again, so it is never retried.
const RETRY_STATUSES = new Set([502, 503, 504]);

// Backoff before retry n (from 0): BACKOFF_BASE_MS * 2^n, at most BACKOFF_MAX_MS, then jittered
// so that clients turned away together do not come back together.
const BACKOFF_BASE_MS = 200;
const BACKOFF_MAX_MS = 5000;

/**
 * Every failure of this module but aborts and timeouts (see stop_error()): rejected requests,
 * unreachable servers, answers that are not what the API promises, and input rejected before
 * sending.
 */
export class Connect2DError extends Error {
  /**
   * @param {string} message
   * @param {{status?: number, code?: string, details?: object, retryAfter?: number, cause?: unknown}} [init]
   */
  constructor(message, { status = 0, code = BAD_RESPONSE, details = {}, retryAfter, cause } = {}) {
    super(message, cause === undefined ? undefined : { cause });
    this.name = 'Connect2DError';
    /** HTTP status; 0 when no answer came (network error) or the input was rejected here. */
    this.status = status;
    /** The server's error.code, or network_error, bad_response, invalid_points, invalid_option, invalid_parameter, invalid_image. */
    this.code = code;
    /** The server's error.details (e.g. field, index, limits); for input rejected here, field and index. */
    this.details = details;
    /** Seconds the server asked to wait before retrying (Retry-After), when it said. */
    this.retryAfter = retryAfter;
  }
}

// ---- points

/**
 * The coordinates of point `i`, for each of the accepted forms of a point set.
 * @param {unknown} points
 * @returns {(i: number) => [number, number]}
 */
function point_reader(points) {
  if (Array.isArray(points)) {
    return (i) => {
      const p = points[i];
      return is_list(p) ? [p[0], p[1]] : [p.x, p.y];
    };
  }
  if (points && typeof points === 'object' && 'x' in points && 'y' in points) {
    return (i) => [points.x[i], points.y[i]];
  }
  throw new Connect2DError('points must be [[x, y], ...], [{x, y}, ...] or {x: [...], y: [...]}', {
    code: 'invalid_points',
  });
}

/** Whether `v` is an array or a typed array of numbers (Float64Array from a canvas, say). */
function is_list(v) {
  return Array.isArray(v) || (ArrayBuffer.isView(v) && !(v instanceof DataView));
}

function invalid_points(message, details) {
  return new Connect2DError(message, { code: 'invalid_points', details });
}

/**
 * Throws invalid_points unless `v` is a finite number. The field, `${array}[${index}]${member}`, is
 * built only on failure: a string per coordinate took several times as long as the check itself.
 */
function check_coordinate(v, array, index, member) {
  // NaN and Infinity would be sent as null by JSON.stringify, which the server then reports as a
  // type error far from the cause; a string number would be accepted by nobody.
  if (typeof v !== 'number' || !Number.isFinite(v)) {
    const field = `${array}[${index}]${member}`;
    throw invalid_points(`${field} is ${describe(v)}; coordinates must be finite numbers`, { field, index });
  }
}

function describe(v) {
  if (typeof v === 'number') return String(v);
  if (typeof v === 'bigint') return `${v}n`;
  if (typeof v === 'string') return `the string ${JSON.stringify(v)}`;
  if (v === null) return 'null';
  if (Array.isArray(v)) return `an array of ${v.length}`;
  return typeof v;
}

/**
 * The JSON members of a request for `points` ({points} or {x, y}, arrays or typed arrays), after
 * checking every coordinate in slices (see in_slices()). Throws Connect2DError with code
 * invalid_points and details {field, index}, or the stop (the caller's abort, the deadline).
 * @param {unknown} points
 * @param {Stop} [stop]
 */
async function points_body(points, stop) {
  if (Array.isArray(points)) {
    let pairs = true;
    await in_slices(points.length, stop, (from, to) => {
      for (let i = from; i < to; ++i) {
        const p = points[i];
        if (is_list(p)) {
          // A typed array pair would be written by JSON.stringify as an object.
          if (!Array.isArray(p)) pairs = false;
          if (p.length !== 2) throw invalid_points(`points[${i}] has ${p.length} numbers; a point is [x, y]`, { field: `points[${i}]`, index: i });
          check_coordinate(p[0], 'points', i, '[0]');
          check_coordinate(p[1], 'points', i, '[1]');
        } else if (p !== null && typeof p === 'object') {
          pairs = false;
          check_coordinate(p.x, 'points', i, '.x');
          check_coordinate(p.y, 'points', i, '.y');
        } else {
          throw invalid_points(`points[${i}] is ${describe(p)}; a point is [x, y] or {x, y}`, { field: `points[${i}]`, index: i });
        }
      }
    });
    if (pairs) return { points };
    // Objects (and a mix, and typed array pairs) travel as two arrays: fewer bytes than
    // [[x, y], ...], and the server does not know the {x, y} form.
    const x = new Array(points.length);
    const y = new Array(points.length);
    await in_slices(points.length, stop, (from, to) => {
      for (let i = from; i < to; ++i) {
        const p = points[i];
        x[i] = is_list(p) ? p[0] : p.x;
        y[i] = is_list(p) ? p[1] : p.y;
      }
    });
    return { x, y };
  }
  if (points !== null && typeof points === 'object' && !ArrayBuffer.isView(points)) {
    const { x, y } = /** @type {{x: any, y: any}} */ (points);
    if (!is_list(x) || !is_list(y)) {
      throw invalid_points('points as {x, y} need two arrays of numbers', { field: is_list(x) ? 'y' : 'x' });
    }
    if (x.length !== y.length) {
      throw invalid_points(`x has ${x.length} numbers and y has ${y.length}; they must be as many`, { field: 'y' });
    }
    await in_slices(x.length, stop, (from, to) => {
      for (let i = from; i < to; ++i) {
        check_coordinate(x[i], 'x', i, '');
        check_coordinate(y[i], 'y', i, '');
      }
    });
    // Typed arrays as they are: request_json() writes them as JSON arrays.
    return { x, y };
  }
  throw invalid_points(`points is ${describe(points)}; expected [[x, y], ...], [{x, y}, ...] or {x: [...], y: [...]}`, {
    field: 'points',
  });
}

// ---- options and parameters

// Members of the options of reconstruct() and the parameters of reconstructImage() that configure
// the client, not the request.
const CLIENT_SETTINGS = ['baseUrl', 'token', 'timeoutMs', 'retries', 'fetch'];

function invalid_option(code, field, message, extra = {}) {
  return new Connect2DError(message, { code, details: { field, ...extra } });
}

function check_enum(code, field, value, allowed) {
  if (!allowed.includes(value)) {
    throw invalid_option(code, field, `${field} must be ${allowed.map((a) => JSON.stringify(a)).join(' or ')}, not ${describe(value)}`, { allowed });
  }
}

function check_boolean(code, field, value) {
  if (typeof value !== 'boolean') throw invalid_option(code, field, `${field} must be true or false, not ${describe(value)}`);
}

/**
 * The body options and the answer format of a reconstruct() call. Unknown members are refused,
 * as the server refuses them: a misspelt option would otherwise be silently ignored.
 */
function reconstruct_options(options, accepted_settings) {
  const body = {};
  let format = 'json';
  for (const [name, value] of Object.entries(options)) {
    if (value === undefined || name === 'signal' || accepted_settings.includes(name)) continue;
    const field = `options.${name}`;
    switch (name) {
      case 'mode': check_enum('invalid_option', field, value, MODES); body.mode = value; break;
      case 'delaunay': check_enum('invalid_option', field, value, DELAUNAY_ENGINES); body.delaunay = value; break;
      case 'stages': check_boolean('invalid_option', field, value); body.stages = value; break;
      case 'denoise': check_boolean('invalid_option', field, value); body.denoise = value; break;
      case 'noise':
        if (!(value === 'auto' || value === 'off' || (typeof value === 'number' && Number.isFinite(value) && value > 0))) {
          throw invalid_option('invalid_option', field, `${field} must be "auto", "off" or a positive noise scale, not ${describe(value)}`);
        }
        body.noise = value;
        break;
      case 'times': check_boolean('invalid_option', field, value); body.times = value; break;
      case 'format': check_enum('invalid_option', field, value, FORMATS); format = value; break;
      default:
        throw invalid_option('invalid_option', field, `${field} is not an option; known: mode, delaunay, stages, denoise, noise, times, format, signal`);
    }
  }
  return { body, format };
}

// The image endpoint's query parameters and what each holds.
const IMAGE_PARAMETERS = {
  method: 'method',
  mode: 'mode',
  threshold: 'number',
  invert: 'boolean',
  largest_only: 'boolean',
  spacing: 'number',
  max_points: 'integer',
  canny_low: 'number',
  canny_high: 'number',
  seed: 'seed',
  stages: 'boolean',
  times: 'boolean',
  format: 'format',
};

// The camelCase spellings JavaScript code tends to use, for the API's snake_case names.
const CAMEL_CASE = { largestOnly: 'largest_only', maxPoints: 'max_points', cannyLow: 'canny_low', cannyHigh: 'canny_high' };

/**
 * The query string of an image request. Types are checked here; ranges (threshold within 0-255,
 * canny_low at most canny_high, ...) are the server's to judge, so that there is one rule. A
 * parameter may be given in camelCase (largestOnly) as well as the API's snake_case, not both.
 */
function image_query(params, accepted_settings) {
  const query = new URLSearchParams();
  for (const [given, value] of Object.entries(params)) {
    if (value === undefined || given === 'signal' || accepted_settings.includes(given)) continue;
    const name = CAMEL_CASE[given] ?? given;
    if (name !== given && params[name] !== undefined) {
      throw invalid_option('invalid_parameter', given, `${given} and ${name} are the same parameter: give one of them`);
    }
    const kind = IMAGE_PARAMETERS[name];  // errors name the parameter as given
    const code = 'invalid_parameter';
    switch (kind) {
      case 'method': check_enum(code, given, value, IMAGE_METHODS); break;
      case 'mode': check_enum(code, given, value, MODES); break;
      case 'format': check_enum(code, given, value, FORMATS); break;
      case 'boolean': check_boolean(code, given, value); break;
      case 'number':
        if (typeof value !== 'number' || !Number.isFinite(value)) throw invalid_option(code, given, `${given} must be a finite number, not ${describe(value)}`);
        break;
      case 'integer':
        if (!Number.isSafeInteger(value)) throw invalid_option(code, given, `${given} must be a whole number, not ${describe(value)}`);
        break;
      case 'seed':
        // Seeds go up to 2^63 - 1, beyond what a number holds exactly: a bigint or a decimal
        // string carries them whole.
        if (!((Number.isSafeInteger(value) && value >= 0) || (typeof value === 'bigint' && value >= 0n) ||
              (typeof value === 'string' && /^[0-9]+$/.test(value)))) {
          throw invalid_option(code, given, `seed must be a whole number from 0, as a number, a bigint or a string of digits, not ${describe(value)}`);
        }
        break;
      default:
        throw invalid_option(code, given, `${given} is not a parameter of the image endpoint; known: ${Object.keys(IMAGE_PARAMETERS).join(', ')}, signal`);
    }
    query.set(name, String(value));
  }
  return query;
}

// ---- images

/**
 * The media type of an image from its first bytes, as the server reads the format from the bytes
 * too; undefined for anything else.
 * @param {Uint8Array} b
 */
function sniff_image_type(b) {
  const starts = (...bytes) => bytes.every((v, i) => b[i] === v);
  if (starts(0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a)) return 'image/png';
  if (starts(0xff, 0xd8, 0xff)) return 'image/jpeg';
  if (starts(0x42, 0x4d)) return 'image/bmp';
  if (starts(0x49, 0x49, 0x2a, 0x00) || starts(0x4d, 0x4d, 0x00, 0x2a)) return 'image/tiff';
  if (starts(0x52, 0x49, 0x46, 0x46) && b[8] === 0x57 && b[9] === 0x45 && b[10] === 0x42 && b[11] === 0x50) return 'image/webp';
  return undefined;
}

const SERVER_IMAGE_TYPES = ['image/png', 'image/jpeg', 'image/bmp', 'image/tiff', 'image/webp'];

/**
 * The request body and Content-Type for an image given as a Blob (or File), an ArrayBuffer or a
 * typed array.
 */
async function image_body(image) {
  if (typeof Blob !== 'undefined' && image instanceof Blob) {
    const declared = image.type.split(';')[0].trim().toLowerCase();
    if (SERVER_IMAGE_TYPES.includes(declared)) return { body: image, type: declared };
    // A File from a drop or an <input> often has no type, or a generic one.
    const head = new Uint8Array(await image.slice(0, 12).arrayBuffer());
    return { body: image, type: sniff_image_type(head) ?? (declared || 'application/octet-stream') };
  }
  let bytes;
  if (image instanceof ArrayBuffer) bytes = new Uint8Array(image);
  else if (ArrayBuffer.isView(image)) bytes = new Uint8Array(image.buffer, image.byteOffset, image.byteLength);
  else {
    throw new Connect2DError(`the image is ${describe(image)}; expected a Blob, File, ArrayBuffer or Uint8Array`, {
      code: 'invalid_image',
    });
  }
  // Unknown bytes still go to the server, whose answer (not_an_image) names what it expects.
  return { body: bytes, type: sniff_image_type(bytes) ?? 'application/octet-stream' };
}

// ---- transport

function retry_after_seconds(header) {
  if (header === null || header === undefined || header === '') return undefined;
  const text = header.trim();
  if (/^[0-9]+$/.test(text)) return Number(text);
  const when = Date.parse(text);
  if (Number.isNaN(when)) return undefined;
  return Math.max(0, Math.ceil((when - Date.now()) / 1000));
}

/** Milliseconds to wait before retry `attempt` (from 0). */
function backoff_ms(attempt, retry_after) {
  const base = Math.min(BACKOFF_MAX_MS, BACKOFF_BASE_MS * 2 ** attempt);
  const backoff = base / 2 + Math.random() * (base / 2);
  if (retry_after === undefined) return backoff;
  // The server said when; a little jitter on top still spreads the clients it turned away.
  return retry_after * 1000 + Math.random() * Math.min(1000, base / 2);
}

/** Resolves after `ms`, or rejects with `signal.reason` as soon as `signal` aborts. */
function sleep(ms, signal) {
  return new Promise((resolve, reject) => {
    if (signal.aborted) return reject(signal.reason);
    const timer = setTimeout(() => {
      signal.removeEventListener('abort', on_abort);
      resolve();
    }, ms);
    function on_abort() {
      clearTimeout(timer);
      reject(signal.reason);
    }
    signal.addEventListener('abort', on_abort, { once: true });
  });
}

function snippet(text) {
  const t = text.replace(/\s+/g, ' ').trim();
  return t.length > 200 ? `${t.slice(0, 200)}...` : t;
}

/** The Connect2DError for an answer with a status that is not 2xx. */
function error_from_answer(res, text) {
  const retryAfter = retry_after_seconds(res.headers.get('Retry-After'));
  let body;
  try {
    body = JSON.parse(text);
  } catch {
    body = undefined;
  }
  const e = body && typeof body === 'object' ? body.error : undefined;
  if (e && typeof e === 'object' && typeof e.code === 'string') {
    return new Connect2DError(typeof e.message === 'string' ? e.message : e.code, {
      status: res.status,
      code: e.code,
      details: e.details && typeof e.details === 'object' ? e.details : {},
      retryAfter,
    });
  }
  // Not the server's error format: a proxy's page, say.
  return new Connect2DError(`HTTP ${res.status}${text ? `: ${snippet(text)}` : ''}`, {
    status: res.status,
    code: BAD_RESPONSE,
    retryAfter,
  });
}

/**
 * The rejection of a call stopped by the caller's signal (code aborted) or by a deadline (code
 * timeout): as fetch rejects, a DOMException named AbortError or TimeoutError, so that code
 * written for fetch (`e instanceof DOMException && e.name === 'AbortError'`) handles it. `code`
 * is the client's code, as on a Connect2DError, in place of DOMException's legacy number.
 * @param {typeof ABORTED | typeof TIMEOUT} code
 * @param {string} message
 * @param {unknown} [cause]
 */
function stop_error(code, message, cause) {
  // The name as the second argument: not every browser takes DOMException's options object.
  const e = new DOMException(message, code === TIMEOUT ? 'TimeoutError' : 'AbortError');
  Object.defineProperty(e, 'code', { value: code, enumerable: true, configurable: true });
  if (cause !== undefined) Object.defineProperty(e, 'cause', { value: cause, writable: true, configurable: true });
  return e;
}

/**
 * The error for a call stopped by the caller's signal: code timeout when the signal says it timed
 * out (AbortSignal.timeout() aborts with a TimeoutError), aborted otherwise.
 * @param {AbortSignal | undefined} signal
 * @param {string} message
 * @param {unknown} [cause]
 */
function aborted_error(signal, message, cause) {
  const reason = signal?.reason ?? cause;
  if (reason?.name === 'TimeoutError') return stop_error(TIMEOUT, `${message}: its signal timed out`, reason);
  return stop_error(ABORTED, message, reason);
}

/**
 * Resolves on a later turn of the event loop, so that an abort or a timer can run between slices
 * of long synchronous work. A message channel does not have the 4 ms minimum of nested timers in
 * browsers.
 */
function next_turn() {
  return new Promise((resolve) => {
    if (typeof MessageChannel === 'function') {
      const channel = new MessageChannel();
      channel.port1.onmessage = () => {
        channel.port1.close();
        resolve();
      };
      channel.port2.postMessage(0);
    } else {
      setTimeout(resolve, 0);
    }
  });
}

// Points checked or written per slice, and the time after which the event loop gets a turn. The
// clock decides, not a count of points: a slow phone and a fast desktop both answer an abort (or
// a click) within a few milliseconds, and a small point set is handled without any pause.
const SLICE = 1024;
const TURN_MS = 4;

/**
 * What stops a call: the caller's signal, and the deadline of the client's timeoutMs (a
 * Date.now() time; Infinity for none), which counts from the call, so that checking and writing
 * a large point set are inside it as well as the exchange with the server.
 * @typedef {{signal?: AbortSignal, deadline: number, timeoutMs: number}} Stop
 */

/**
 * The stop of a call that starts now.
 * @param {{timeoutMs: number}} settings
 * @param {AbortSignal | undefined} signal
 * @returns {Stop}
 */
function stop_from_now(settings, signal) {
  const limited = Number.isFinite(settings.timeoutMs) && settings.timeoutMs > 0;
  return { signal, deadline: limited ? Date.now() + settings.timeoutMs : Infinity, timeoutMs: settings.timeoutMs };
}

/**
 * Runs work(from, to) over [0, count) in slices of SLICE, lets the event loop run (next_turn())
 * whenever TURN_MS have passed since it last did, and ends with the caller's abort or the
 * deadline, both checked after every slice: an abort given right after the call is seen without
 * waiting for a turn.
 * @param {number} count
 * @param {Stop | undefined} stop
 * @param {(from: number, to: number) => void} work
 */
async function in_slices(count, stop, work) {
  let since = performance.now();
  for (let from = 0; from < count; from += SLICE) {
    work(from, Math.min(count, from + SLICE));
    if (performance.now() - since >= TURN_MS) {
      await next_turn();
      since = performance.now();
    }
    if (stop?.signal?.aborted) throw aborted_error(stop.signal, 'the request was aborted before it was sent');
    if (stop && Date.now() >= stop.deadline) {
      throw stop_error(TIMEOUT, `the points were still being checked and written after ${stop.timeoutMs} ms`);
    }
  }
}

/**
 * JSON.stringify(request), writing the point members (points, or x and y) in slices (see
 * in_slices()), so that a large point set can be aborted while it is being written. A typed
 * array is written as a JSON array, not as the object with numbered keys JSON.stringify gives.
 * @param {Record<string, unknown>} request
 * @param {Stop} [stop]
 */
async function request_json(request, stop) {
  const parts = [];
  for (const [key, value] of Object.entries(request)) {
    const member = `${JSON.stringify(key)}:`;
    if ((key === 'points' || key === 'x' || key === 'y') && is_list(value)) {
      const slices = [];
      await in_slices(value.length, stop, (from, to) => {
        slices.push(JSON.stringify(Array.prototype.slice.call(value, from, to)).slice(1, -1));
      });
      parts.push(`${member}[${slices.join(',')}]`);
    } else {
      parts.push(member + JSON.stringify(value));
    }
  }
  return `{${parts.join(',')}}`;
}

/**
 * One call to the API: attempts, retries and one deadline for all of them.
 *
 * @param {object} settings the client's settings (baseUrl, token, timeoutMs, retries, fetch)
 * @param {{method: string, path: string, query?: URLSearchParams, headers?: object, body?: unknown, signal?: AbortSignal, retries?: number, deadline?: number}} request
 *   deadline: when the call started before this (see Stop), its deadline; else timeoutMs from now
 */
async function call(settings, request) {
  const retries = request.retries ?? settings.retries;
  const search = request.query ? request.query.toString() : '';
  const query = search ? `?${search}` : '';
  const url = `${settings.baseUrl}${request.path}${query}`;
  const headers = { Accept: 'application/json', ...request.headers };
  if (settings.token) headers.Authorization = `Bearer ${settings.token}`;

  // One controller aborts whatever is under way (a fetch, a body being read, a backoff wait)
  // when the deadline passes or the caller's signal aborts; `why` records which.
  const controller = new AbortController();
  let why;
  const user_signal = request.signal;
  const on_user_abort = () => {
    why ??= ABORTED;
    controller.abort(user_signal.reason);
  };
  if (user_signal) {
    if (user_signal.aborted) throw aborted_error(user_signal, 'the request was aborted before it was sent');
    user_signal.addEventListener('abort', on_user_abort, { once: true });
  }
  const deadline = request.deadline ?? stop_from_now(settings, user_signal).deadline;
  const limited = Number.isFinite(deadline);
  const timer = limited
    ? setTimeout(() => {
      why ??= TIMEOUT;
      controller.abort(new Error('timeout'));
    }, Math.max(0, deadline - Date.now()))
    : undefined;

  const stopped = (cause) => {
    if (why === TIMEOUT) {
      return stop_error(TIMEOUT, `no answer from ${url} within ${settings.timeoutMs} ms`, cause);
    }
    return aborted_error(user_signal, 'the request was aborted', cause);
  };

  // Called as a plain function: browsers refuse window.fetch called as a method of another
  // object ("Illegal invocation").
  const send = settings.fetch;
  try {
    for (let attempt = 0; ; ++attempt) {
      let failure;
      try {
        const res = await send(url, {
          method: request.method,
          headers,
          body: request.body,
          signal: controller.signal,
        });
        const text = await res.text();
        if (res.ok) {
          try {
            return JSON.parse(text);
          } catch (cause) {
            throw new Connect2DError(`the answer from ${url} is not JSON: ${snippet(text)}`, {
              status: res.status,
              code: BAD_RESPONSE,
              cause,
            });
          }
        }
        failure = error_from_answer(res, text);
        if (!RETRY_STATUSES.has(res.status)) throw failure;
      } catch (cause) {
        if (why) throw stopped(cause);
        if (cause instanceof Connect2DError) throw cause;
        // fetch rejects with a TypeError when there is no answer at all: connection refused or
        // reset, DNS, CORS. A reconstruction has no side effects, so sending it again is safe.
        failure = new Connect2DError(`cannot reach ${url}: ${cause?.cause?.message ?? cause?.message ?? cause}`, {
          code: NETWORK_ERROR,
          cause,
        });
      }
      if (attempt >= retries) throw failure;
      const wait = backoff_ms(attempt, failure.retryAfter);
      // A wait that would end past the deadline only delays the same failure.
      if (Date.now() + wait >= deadline) throw failure;
      try {
        await sleep(wait, controller.signal);
      } catch (cause) {
        throw stopped(cause);
      }
    }
  } finally {
    clearTimeout(timer);
    user_signal?.removeEventListener('abort', on_user_abort);
  }
}

// ---- the client

/**
 * The settings of a client, checked, with their defaults.
 * @param {{baseUrl?: string, token?: string, timeoutMs?: number, retries?: number, fetch?: Function}} [settings]
 */
function client_settings({ baseUrl = '', token, timeoutMs = 30000, retries = 2, fetch = globalThis.fetch } = {}) {
  if (typeof baseUrl !== 'string') throw invalid_option('invalid_option', 'baseUrl', 'baseUrl must be a string (empty: the same origin)');
  // Without a scheme, "127.0.0.1:8080" is no URL to fetch, and each attempt would fail as if the
  // server were down.
  if (baseUrl !== '' && !baseUrl.startsWith('/') && !/^https?:\/\/[^/]/i.test(baseUrl)) {
    throw invalid_option('invalid_option', 'baseUrl',
      `baseUrl ${JSON.stringify(baseUrl)} is not an http:// or https:// URL (nor '' for the page's own origin, or a path on it such as '/api')`);
  }
  if (token !== undefined && token !== null && typeof token !== 'string') throw invalid_option('invalid_option', 'token', 'token must be a string');
  if (typeof timeoutMs !== 'number' || Number.isNaN(timeoutMs) || timeoutMs < 0) {
    throw invalid_option('invalid_option', 'timeoutMs', 'timeoutMs must be a number of milliseconds (0 or Infinity: no limit)');
  }
  if (!Number.isSafeInteger(retries) || retries < 0) throw invalid_option('invalid_option', 'retries', 'retries must be a whole number, 0 or more');
  if (typeof fetch !== 'function') throw invalid_option('invalid_option', 'fetch', 'no fetch function: pass one as the fetch setting');
  return { baseUrl: baseUrl.replace(/\/+$/, ''), token: token || undefined, timeoutMs, retries, fetch };
}

async function reconstruct_with(settings, points, options, accepted_settings) {
  if (options === null || typeof options !== 'object') {
    throw invalid_option('invalid_option', 'options', `options is ${describe(options)}; expected an object`);
  }
  if (options.signal?.aborted) throw aborted_error(options.signal, 'the request was aborted before it was sent');
  const { body, format } = reconstruct_options(options, accepted_settings);
  const stop = stop_from_now(settings, options.signal);
  const members = await points_body(points, stop);
  const request = Object.keys(body).length > 0 ? { ...members, options: body } : members;
  const query = new URLSearchParams();
  if (format === 'geojson') query.set('format', 'geojson');
  return call(settings, {
    method: 'POST',
    path: '/v1/reconstruct',
    query,
    headers: {
      'Content-Type': 'application/json',
      Accept: format === 'geojson' ? 'application/geo+json' : 'application/json',
    },
    body: await request_json(request, stop),
    signal: options.signal,
    deadline: stop.deadline,
  });
}

async function reconstruct_image_with(settings, image, params, accepted_settings) {
  if (params === null || typeof params !== 'object') {
    throw invalid_option('invalid_parameter', 'params', `params is ${describe(params)}; expected an object`);
  }
  const query = image_query(params, accepted_settings);
  const { body, type } = await image_body(image);
  return call(settings, {
    method: 'POST',
    path: '/v1/reconstruct/image',
    query,
    headers: { 'Content-Type': type, Accept: params.format === 'geojson' ? 'application/geo+json' : 'application/json' },
    body,
    signal: params.signal,
  });
}

/**
 * A client bound to one server.
 *
 * @param {{baseUrl?: string, token?: string, timeoutMs?: number, retries?: number, fetch?: typeof fetch}} [settings]
 *   baseUrl: the daemon's origin, e.g. "http://127.0.0.1:8080" ('' for the page's own origin);
 *   token: sent as "Authorization: Bearer TOKEN"; timeoutMs: limit for a whole call, checking
 *   and writing the points and retries included (0 or Infinity: none); retries: further attempts after a 502, 503, 504 or a network
 *   error; fetch: the fetch function to use.
 */
export function createClient(settings = {}) {
  const s = client_settings(settings);
  return {
    /**
     * The boundary through `points`.
     * @param {unknown} points [[x, y], ...], [{x, y}, ...] or {x: [...], y: [...]}
     * @param {{mode?: string, delaunay?: string, stages?: boolean, denoise?: boolean, noise?: string|number, times?: boolean, format?: string, signal?: AbortSignal}} [options]
     */
    reconstruct: (points, options = {}) => reconstruct_with(s, points, options, []),
    /**
     * The shapes in an image.
     * @param {Blob | ArrayBuffer | ArrayBufferView} image
     * @param {object} [params] the image endpoint's query parameters, and signal
     */
    reconstructImage: (image, params = {}) => reconstruct_image_with(s, image, params, []),
    /**
     * The daemon's liveness answer ({status: "ok"}); one attempt, no retries.
     * @param {{signal?: AbortSignal}} [options]
     */
    health: (options = {}) => call(s, { method: 'GET', path: '/healthz', signal: options.signal, retries: 0 }),
  };
}

function settings_from(options) {
  const picked = {};
  if (options && typeof options === 'object') {
    for (const name of CLIENT_SETTINGS) if (options[name] !== undefined) picked[name] = options[name];
  }
  return picked;
}

/**
 * The boundary through `points`, with the client settings (baseUrl, token, timeoutMs, retries,
 * fetch) taken from `options` next to the request's own options.
 * @param {unknown} points
 * @param {object} [options]
 */
export async function reconstruct(points, options = {}) {
  return reconstruct_with(client_settings(settings_from(options)), points, options, CLIENT_SETTINGS);
}

/**
 * The shapes in an image, with the client settings taken from `params`.
 * @param {Blob | ArrayBuffer | ArrayBufferView} image
 * @param {object} [params]
 */
export async function reconstructImage(image, params = {}) {
  return reconstruct_image_with(client_settings(settings_from(params)), image, params, CLIENT_SETTINGS);
}

// ---- helpers for drawing

/**
 * The vertices of each curve of a result, as [x, y] pairs in curve order (counter-clockwise for an
 * outer curve, clockwise for a hole, y up). A closed curve does not repeat its first vertex: close
 * the path when drawing it. An open curve (`closed: false`, mode curves) runs from one end to the
 * other and must not be closed; it may have a single vertex. `polygons(result)` uses
 * `result.points` (the image endpoint's answer has them).
 *
 * @param {unknown} points the points that were sent, in any accepted form
 * @param {{curves: {indices: number[]}[], points?: unknown}} [result]
 * @returns {[number, number][][]}
 */
export function polygons(points, result) {
  if (result === undefined) {
    result = /** @type {any} */ (points);
    points = result?.points;
  }
  const at = point_reader(points);
  return result.curves.map((curve) => curve.indices.map(at));
}

/**
 * The segments of a list of index pairs, such as the edges of `result.stages.boundary_complex`.
 * @param {unknown} points
 * @param {[number, number][]} edges
 * @returns {[[number, number], [number, number]][]}
 */
export function segments(points, edges) {
  const at = point_reader(points);
  return edges.map(([a, b]) => [at(a), at(b)]);
}

/** The geometry of an open curve's vertices; null for a curve without any, which has no location. */
function open_geometry(line) {
  if (line.length === 0) return null;
  if (line.length === 1) return { type: 'Point', coordinates: line[0] };
  return { type: 'LineString', coordinates: line };
}

/** Twice the signed area of a ring: positive when counter-clockwise (y up). */
function signed_area2(ring) {
  let sum = 0;
  for (let i = 0, j = ring.length - 1; i < ring.length; j = i++) {
    sum += (ring[j][0] - ring[i][0]) * (ring[j][1] + ring[i][1]);
  }
  return sum;
}

/**
 * For each curve, the number of the closed curve directly around it, or null: the curves around a
 * vertex of a curve are those a ray from it crosses an odd number of times, and the one directly
 * around it has the most curves around it itself.
 *
 * @param {number[][][]} rings
 * @param {boolean[]} bounds whether each curve is closed with three points or more
 */
function enclosing_curves(rings, bounds) {
  const around = rings.map((ring, c) => {
    if (!bounds[c]) return [];
    const [rx, ry] = ring[0];
    const out = [];
    rings.forEach((other, o) => {
      if (o === c || !bounds[o]) return;
      let odd = false;
      for (let i = 0, j = other.length - 1; i < other.length; j = i++) {
        const [px, py] = other[j];
        const [qx, qy] = other[i];
        if (py > ry === qy > ry) continue;
        const [lx, ly, hx, hy] = py < qy ? [px, py, qx, qy] : [qx, qy, px, py];
        if ((hx - lx) * (ry - ly) - (hy - ly) * (rx - lx) > 0) odd = !odd;
      }
      if (odd) out.push(o);
    });
    return out;
  });
  return around.map((a, c) => a.find((o) => around[o].length + 1 === around[c].length) ?? null);
}

/**
 * The result as an RFC 7946 FeatureCollection, as the server writes it for format "geojson": one
 * Polygon Feature per outer boundary with the holes directly inside it as inner rings (exterior
 * counter-clockwise, holes clockwise in the coordinates as written, rings closed), properties
 * { role: "outer", curve, indices, holes: [{ curve, indices }], parent }, where parent is the hole
 * an island lies in, or null. An open curve (mode curves) is a LineString from one end to the
 * other, or a Point when it has one point (RFC 7946 wants two positions in a LineString), with
 * properties { role: "open", curve, indices, closed: false }. A MultiPoint of the uncovered points
 * follows if there are any.
 *
 * @param {unknown} points
 * @param {{curves: {closed?: boolean, indices: number[]}[], uncovered?: number[], points?: unknown}} [result]
 */
export function toGeoJSON(points, result) {
  if (result === undefined) {
    result = /** @type {any} */ (points);
    points = result?.points;
  }
  const at = point_reader(points);
  const rings = result.curves.map((curve) => curve.indices.map(at));
  const bounds = result.curves.map((curve) => curve.closed !== false && curve.indices.length >= 3);
  const parent = enclosing_curves(rings, bounds);
  const depth = (c) => (parent[c] === null ? 0 : 1 + depth(parent[c]));
  const is_hole = result.curves.map((curve, c) => curve.closed !== false && depth(c) % 2 === 1);
  /** The ring's indices wound as an exterior (counter-clockwise) or a hole. */
  const wound = (c, exterior) => {
    const indices = [...result.curves[c].indices];
    if (bounds[c] && signed_area2(rings[c]) > 0 !== exterior) indices.reverse();
    return indices;
  };
  const closed_ring = (indices) => {
    const ring = indices.map(at);
    return ring.length > 0 ? [...ring, ring[0]] : ring;
  };
  const features = [];
  result.curves.forEach((curve, c) => {
    if (curve.closed === false) {
      features.push({ type: 'Feature', geometry: open_geometry(rings[c]), properties: { role: 'open', curve: c, indices: curve.indices, closed: false } });
      return;
    }
    if (is_hole[c]) return;
    const indices = wound(c, true);
    const holes = [];
    result.curves.forEach((_, h) => {
      if (is_hole[h] && parent[h] === c) holes.push({ curve: h, indices: wound(h, false) });
    });
    const geometry = { type: 'Polygon', coordinates: [closed_ring(indices), ...holes.map((h) => closed_ring(h.indices))] };
    features.push({ type: 'Feature', geometry, properties: { role: 'outer', curve: c, indices, holes, parent: parent[c] } });
  });
  const uncovered = result.uncovered ?? [];
  if (uncovered.length > 0) {
    features.push({
      type: 'Feature',
      geometry: { type: 'MultiPoint', coordinates: uncovered.map(at) },
      properties: { role: 'uncovered', indices: uncovered },
    });
  }
  return { type: 'FeatureCollection', features };
}
