// Runs the JavaScript client's tests with node's test runner: `node run.cjs`.
//
// CommonJS with old syntax on purpose: on a Node too old to run the tests this file must still
// parse, so that it can say so and exit with the status ctest counts as skipped.
'use strict';

const SKIP = 77; // SKIP_RETURN_CODE in CMakeLists.txt

const major = Number(process.versions.node.split('.')[0]);
if (!(major >= 20)) {
  console.log('SKIP: the JavaScript client tests need Node 20 or newer; this is Node ' + process.versions.node);
  process.exit(SKIP);
}

const spawnSync = require('child_process').spawnSync;
const fs = require('fs');
const path = require('path');

const binary = process.env.CONNECT2D_SERVER_BINARY;
if (!binary || !fs.existsSync(binary)) {
  console.error('CONNECT2D_SERVER_BINARY (' + (binary || 'unset') + ') is not a file: build the connect2d-server target first');
  process.exit(1);
}

const files = fs.readdirSync(__dirname)
  .filter(function (name) { return name.endsWith('.test.mjs'); })
  .sort()
  .map(function (name) { return path.join(__dirname, name); });

const result = spawnSync(process.execPath, ['--test', '--test-reporter=spec'].concat(process.argv.slice(2), files), {
  stdio: 'inherit',
});
if (result.error) {
  console.error('cannot run node --test: ' + result.error.message);
  process.exit(1);
}
process.exit(result.status === null ? 1 : result.status);
