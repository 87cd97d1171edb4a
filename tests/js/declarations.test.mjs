// connect2d.d.ts, package.json and the module agree with each other and with the server's
// /openapi.json: the same exported names, the same options and parameters, the same values.

import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

import * as connect2d from '../../client/js/connect2d.js';
import { startDaemon } from './daemon.mjs';

const dir = new URL('../../client/js/', import.meta.url);
const dts = readFileSync(new URL('connect2d.d.ts', dir), 'utf8');
const source = readFileSync(new URL('connect2d.js', dir), 'utf8');

/** The body of `export interface NAME { ... }` (interfaces here hold no nested braces but object types on one line). */
function interfaceBody(name) {
  const match = new RegExp(`export interface ${name}(?: extends [\\w, ]+)? \\{\\n([\\s\\S]*?)\\n\\}`).exec(dts);
  assert.ok(match, `interface ${name} is in connect2d.d.ts`);
  return match[1];
}

/** The member names of an interface, in order, without comments. */
function members(name) {
  const body = interfaceBody(name).replace(/\/\*\*[\s\S]*?\*\//g, '');
  return [...new Set([...body.matchAll(/^ {2}(\w+)\??[:(]/gm)].map((m) => m[1]))];
}

/** The members of an interface declared optional (`name?:`). */
function optionalMembers(name) {
  const body = interfaceBody(name).replace(/\/\*\*[\s\S]*?\*\//g, '');
  return [...body.matchAll(/^ {2}(\w+)\?:/gm)].map((m) => m[1]);
}

/** The string literals of the union type of member `member` in interface `name`. */
function unionOf(name, member) {
  const line = new RegExp(`^ {2}${member}\\??: (.*);$`, 'm').exec(interfaceBody(name));
  assert.ok(line, `${name}.${member} is declared`);
  return [...line[1].matchAll(/'([^']*)'/g)].map((m) => m[1]);
}

const sorted = (xs) => [...xs].sort();

let openapi;
let daemon;
before(async () => {
  daemon = await startDaemon();
  openapi = await (await fetch(`${daemon.url}/openapi.json`)).json();
});
after(() => daemon.stop());

test('every export of the module is declared, and every declared value is exported', () => {
  const declared = [...dts.matchAll(/^export (?:declare )?(?:class|function|const|let) (\w+)/gm)].map((m) => m[1]);
  assert.deepEqual(sorted(new Set(declared)), sorted(Object.keys(connect2d)));
  for (const name of Object.keys(connect2d)) {
    const kind = /^[A-Z]/.test(name) ? 'class' : 'function';
    assert.match(dts, new RegExp(`^export ${kind} ${name}\\b`, 'm'), `${name} is declared as a ${kind}`);
    assert.equal(typeof connect2d[name], 'function');
  }
});

test('the Client interface lists exactly the methods createClient() returns', () => {
  assert.deepEqual(sorted(members('Client')), sorted(Object.keys(connect2d.createClient({ fetch: async () => {} }))));
});

test('ImageParams are the image endpoint\'s query parameters, plus signal', () => {
  const op = openapi.paths['/v1/reconstruct/image'].post;
  const query = op.parameters.filter((p) => p.in === 'query');
  // The snake_case names are the API's; the camelCase ones are their aliases.
  const camel = (name) => name.replace(/_([a-z])/g, (_, c) => c.toUpperCase());
  const aliases = query.map((p) => camel(p.name)).filter((name) => !query.some((p) => p.name === name));
  assert.deepEqual(sorted(members('ImageParams')), sorted([...query.map((p) => p.name), ...aliases, 'signal']));
  for (const p of query) {
    if (p.schema.enum) assert.deepEqual(sorted(unionOf('ImageParams', p.name)), sorted(p.schema.enum), p.name);
  }
});

test('ReconstructOptions are the request\'s options, the format parameter, plus signal', () => {
  const op = openapi.paths['/v1/reconstruct'].post;
  const options = openapi.components.schemas.ReconstructRequest.properties.options.properties;
  const format = op.parameters.find((p) => p.name === 'format');
  assert.deepEqual(sorted(members('ReconstructOptions')), sorted([...Object.keys(options), 'format', 'signal']));
  for (const [name, schema] of Object.entries(options)) {
    if (schema.enum) assert.deepEqual(sorted(unionOf('ReconstructOptions', name)), sorted(schema.enum), name);
  }
  assert.deepEqual(sorted(unionOf('ReconstructOptions', 'format')), sorted(format.schema.enum));
});

test('the module accepts every declared option, parameter and setting', async () => {
  const calls = [];
  const fetch = async (url, init) => {
    calls.push({ url, init });
    return new Response('{"curves": []}', { status: 200 });
  };
  const square = [[0, 0], [1, 0], [1, 1], [0, 1]];
  const settings = { baseUrl: 'http://a.invalid', token: 't', timeoutMs: 1000, retries: 1, fetch };
  assert.deepEqual(sorted(members('ClientSettings')), sorted(Object.keys(settings)));
  const options = { mode: 'components', delaunay: 'subdiv2d', stages: true, denoise: true, noise: 'off', times: false, format: 'json', signal: new AbortController().signal };
  assert.deepEqual(sorted(members('ReconstructOptions')), sorted(Object.keys(options)));
  const params = {
    method: 'edges', mode: 'single', threshold: 10, invert: true, largest_only: true, spacing: 2, max_points: 10,
    canny_low: 1, canny_high: 2, seed: 5, stages: true, times: false, format: 'json', signal: new AbortController().signal,
  };
  const camel = { largestOnly: true, maxPoints: 10, cannyLow: 1, cannyHigh: 2 };
  assert.deepEqual(sorted(members('ImageParams')), sorted([...Object.keys(params), ...Object.keys(camel)]));

  await connect2d.createClient(settings).reconstruct(square, options);
  await connect2d.reconstruct(square, { ...settings, ...options });
  await connect2d.createClient(settings).reconstructImage(new Uint8Array(8), params);
  await connect2d.reconstructImage(new Uint8Array(8), { ...settings, ...params });
  assert.equal(calls.length, 4);
  const query = new URL(calls[2].url).searchParams;
  assert.deepEqual(sorted(query.keys()), sorted(Object.keys(params).filter((k) => k !== 'signal')));
});

test('Stats and StageTimes declare the members of the daemon\'s stats, and format geojson gives a FeatureCollection', async () => {
  const client = connect2d.createClient({ baseUrl: daemon.url, retries: 0 });
  const ring = Array.from({ length: 40 }, (_, i) => [Math.cos(i / 6.4) * (3 + (i % 3) * 0.1), Math.sin(i / 6.4) * 2]);
  const { stats } = await client.reconstruct(ring);
  // Members the server leaves out at times (fallback_reason when auto did not fall back, times_ms
  // with times false) are optional; every other one is in every answer.
  const keys = Object.keys(stats);
  const optional = optionalMembers('Stats');
  assert.deepEqual(sorted(keys.filter((k) => !optional.includes(k))), sorted(members('Stats').filter((k) => !optional.includes(k))));
  for (const k of keys) assert.ok(members('Stats').includes(k), `stats.${k} is declared`);
  assert.deepEqual(sorted(Object.keys(stats.times_ms)), sorted(members('StageTimes')));
  assert.ok(members('Stats').includes('smoothed_edges'));
  assert.equal(typeof stats.smoothed_edges, 'number');

  const geo = await client.reconstruct(ring, { format: 'geojson' });
  assert.equal(geo.type, 'FeatureCollection');
  assert.deepEqual(sorted(Object.keys(geo)), sorted(members('FeatureCollection')));
});

test('noise is "auto", "off" or a positive number, and goes in the body as given', async () => {
  const bodies = [];
  const { reconstruct } = connect2d.createClient({
    fetch: async (url, init) => {
      bodies.push(JSON.parse(init.body));
      return new Response('{"curves": []}');
    },
  });
  const square = [[0, 0], [1, 0], [1, 1], [0, 1]];
  for (const noise of ['auto', 'off', 2.5]) await reconstruct(square, { noise });
  assert.deepEqual(bodies.map((b) => b.options.noise), ['auto', 'off', 2.5]);
  for (const noise of ['loud', 0, -1, Infinity, true]) {
    await assert.rejects(reconstruct(square, { noise }), (e) => e.code === 'invalid_option' && /noise/.test(e.message));
  }
  assert.equal(bodies.length, 3);
});

test('the module accepts exactly the declared values of each option and parameter', async () => {
  const { reconstruct, reconstructImage } = connect2d.createClient({ fetch: async () => new Response('{"curves": []}') });
  const square = [[0, 0], [1, 0], [1, 1], [0, 1]];
  const calls = {
    ReconstructOptions: { call: (o) => reconstruct(square, o), code: 'invalid_option', members: ['mode', 'delaunay', 'format'] },
    ImageParams: { call: (p) => reconstructImage(new Uint8Array(8), p), code: 'invalid_parameter', members: ['method', 'mode'] },
  };
  for (const [name, { call, code, members: names }] of Object.entries(calls)) {
    for (const member of names) {
      const declared = unionOf(name, member);
      for (const value of declared) await call({ [member]: value });
      await assert.rejects(call({ [member]: 'undeclared' }), (e) => {
        assert.equal(e.code, code);
        assert.deepEqual(sorted(e.details.allowed), sorted(declared), `${name}.${member}`);
        return true;
      });
    }
  }
});

test('the error codes the client sets itself are declared', () => {
  const declared = [.../export type ClientErrorCode =([^;]*);/.exec(dts)[1].matchAll(/'(\w+)'/g)].map((m) => m[1]);
  const used = new Set();
  const patterns = [/\bcode(?:: | = )'(\w+)'/g, /\binvalid_option\('(\w+)'/g, /^const [A-Z_]+ = '(\w+)';$/gm];
  for (const pattern of patterns) for (const m of source.matchAll(pattern)) used.add(m[1]);
  assert.deepEqual(sorted(used), sorted(declared));
});

test('package.json: an ES module without dependencies whose exports exist', () => {
  const pkg = JSON.parse(readFileSync(new URL('package.json', dir), 'utf8'));
  assert.equal(pkg.type, 'module');
  assert.equal(pkg.dependencies, undefined);
  assert.equal(pkg.devDependencies, undefined);
  assert.equal(pkg.peerDependencies, undefined);
  const root = pkg.exports['.'];
  for (const file of [root.default, root.types, pkg.main, pkg.types]) {
    assert.ok(existsSync(new URL(file, dir)), `${file} exists`);
  }
  assert.equal(root.types, './connect2d.d.ts');
  assert.equal(root.default, './connect2d.js');
});

test('the module is one file: it imports nothing', () => {
  // The page loads it as /js/connect2d.js, where no other module is served next to it.
  const code = source.replace(/\/\*[\s\S]*?\*\//g, '').replace(/\/\/.*$/gm, '');
  assert.doesNotMatch(code, /^\s*import\b/m);
  assert.doesNotMatch(code, /\bimport\s*\(/);
  assert.doesNotMatch(code, /\brequire\s*\(/);
  assert.doesNotMatch(code, /^\s*export\s+(?:\*|\{[^}]*\}\s*from)/m);
});

test('usage.ts type-checks against connect2d.d.ts (needs tsc)', (t) => {
  const tsc = process.env.TSC || 'tsc';
  const usage = fileURLToPath(new URL('usage.ts', import.meta.url));
  const run = spawnSync(tsc, ['--noEmit', '--strict', '--target', 'es2022', '--module', 'nodenext',
    '--moduleResolution', 'nodenext', '--lib', 'es2022,dom', usage], { encoding: 'utf8' });
  if (run.error?.code === 'ENOENT') {
    t.skip(`${tsc} not found (npm install -g typescript, or TSC=path/to/tsc)`);
    return;
  }
  assert.equal(run.status, 0, `tsc:\n${run.stdout}${run.stderr}`);
});
