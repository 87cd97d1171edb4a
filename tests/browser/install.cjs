// Installs the browser tests' npm packages (playwright-core, pinned in package-lock.json) into a
// folder of the build tree: `node install.cjs <folder>`. Runs `npm ci` only when what is there
// differs from the lock, so that repeated test runs do not reinstall. Never downloads a browser:
// the tests drive Debian's /usr/bin/chromium.
'use strict';

const SKIP = 77; // SKIP_RETURN_CODE in CMakeLists.txt

const fs = require('fs');
const path = require('path');
const spawnSync = require('child_process').spawnSync;

const target = process.argv[2];
if (!target) {
  console.error('usage: node install.cjs <folder>');
  process.exit(2);
}
fs.mkdirSync(target, { recursive: true });

const lock = fs.readFileSync(path.join(__dirname, 'package-lock.json'), 'utf8');
const installedLock = path.join(target, 'node_modules', '.package-lock.json');
const stamp = path.join(target, 'node_modules', '.connect2d-lock');
if (fs.existsSync(stamp) && fs.readFileSync(stamp, 'utf8') === lock && fs.existsSync(installedLock)) {
  console.log('browser test packages are up to date in ' + target);
  process.exit(0);
}

for (const name of ['package.json', 'package-lock.json']) {
  fs.copyFileSync(path.join(__dirname, name), path.join(target, name));
}
const npm = process.platform === 'win32' ? 'npm.cmd' : 'npm';
const result = spawnSync(npm, ['ci', '--no-audit', '--no-fund', '--ignore-scripts'], {
  cwd: target,
  stdio: 'inherit',
  env: Object.assign({}, process.env, { PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD: '1' }),
});
if (result.error && result.error.code === 'ENOENT') {
  console.log('SKIP: npm not found; the browser tests need it to install playwright-core');
  process.exit(SKIP);
}
if (result.status !== 0) {
  console.error('npm ci failed in ' + target);
  process.exit(1);
}
fs.writeFileSync(stamp, lock);
