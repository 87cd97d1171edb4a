// Installs the npm packages of a test folder (pinned in its package-lock.json: by default this
// folder's, playwright-core and axe-core for the browser tests) into a folder of the build tree:
// `node install.cjs <folder> [test folder]`. Runs `npm ci` only when what is there differs from
// the lock, so that repeated test runs do not reinstall. Never downloads a browser: the tests
// drive Debian's /usr/bin/chromium.
'use strict';

const SKIP = 77; // SKIP_RETURN_CODE in CMakeLists.txt

const fs = require('fs');
const path = require('path');
const spawnSync = require('child_process').spawnSync;

const target = process.argv[2];
const source = process.argv[3] || __dirname;
if (!target) {
  console.error('usage: node install.cjs <folder> [test folder]');
  process.exit(2);
}
fs.mkdirSync(target, { recursive: true });

const lock = fs.readFileSync(path.join(source, 'package-lock.json'), 'utf8');
const installedLock = path.join(target, 'node_modules', '.package-lock.json');
const stamp = path.join(target, 'node_modules', '.connect2d-lock');
if (fs.existsSync(stamp) && fs.readFileSync(stamp, 'utf8') === lock && fs.existsSync(installedLock)) {
  console.log('test packages are up to date in ' + target);
  process.exit(0);
}

for (const name of ['package.json', 'package-lock.json']) {
  fs.copyFileSync(path.join(source, name), path.join(target, name));
}
const npm = process.platform === 'win32' ? 'npm.cmd' : 'npm';
const result = spawnSync(npm, ['ci', '--no-audit', '--no-fund', '--ignore-scripts'], {
  cwd: target,
  stdio: 'inherit',
  env: Object.assign({}, process.env, { PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD: '1' }),
});
if (result.error && result.error.code === 'ENOENT') {
  console.log('SKIP: npm not found; it installs the packages of ' + source);
  process.exit(SKIP);
}
if (result.status !== 0) {
  console.error('npm ci failed in ' + target);
  process.exit(1);
}
fs.writeFileSync(stamp, lock);
