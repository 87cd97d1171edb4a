// Starts connect2d-server on a free loopback port for tests written in JavaScript (the client's
// tests here, the web page's browser tests).
//
//   import { startDaemon } from '../js/daemon.mjs';
//   const daemon = await startDaemon({ args: ['--token', 'secret'] });
//   await fetch(`${daemon.url}/healthz`);
//   await daemon.stop();
//
// The binary comes from the CONNECT2D_SERVER_BINARY environment variable (ctest sets it to the
// built target) unless `binary` is given.

import { spawn } from 'node:child_process';
import { accessSync, constants } from 'node:fs';

// The daemon prints this line on standard error once its socket accepts connections, so a test
// can connect as soon as the promise resolves, without polling.
const LISTENING = /listening address=(http:\/\/127\.0\.0\.1:(\d+))/;

const running = new Set();

// A test that throws or is cancelled must not leave a daemon holding a port behind it.
process.on('exit', () => {
  for (const child of running) child.kill('SIGKILL');
});

/** The daemon binary named by CONNECT2D_SERVER_BINARY; throws with a clear message if unusable. */
export function serverBinary() {
  const binary = process.env.CONNECT2D_SERVER_BINARY;
  if (!binary) {
    throw new Error('CONNECT2D_SERVER_BINARY is not set: point it at the built connect2d-server');
  }
  try {
    accessSync(binary, constants.X_OK);
  } catch {
    throw new Error(`CONNECT2D_SERVER_BINARY=${binary} is not an executable file: build the connect2d-server target`);
  }
  return binary;
}

/**
 * Spawns connect2d-server with `--host 127.0.0.1 --port 0` followed by `args`.
 *
 * The child sees the parent's environment without its CONNECT2D_* variables (a token or port set
 * in the developer's shell would otherwise change what the test sees), plus `env`.
 *
 * Resolves once the daemon listens, to `{ url, port, process, log(), stop() }`: `log()` is its
 * standard error so far; `stop()` sends SIGTERM (the daemon drains) and resolves to
 * `{ code, signal }` when the process has exited. Rejects, with the log, if the daemon exits or
 * stays silent for `startTimeoutMs` before listening.
 */
export async function startDaemon({ args = [], env = {}, binary, startTimeoutMs = 15000 } = {}) {
  const file = binary ?? serverBinary();
  const childEnv = {};
  for (const [name, value] of Object.entries(process.env)) {
    if (!name.startsWith('CONNECT2D_')) childEnv[name] = value;
  }
  Object.assign(childEnv, env);

  const child = spawn(file, ['--host', '127.0.0.1', '--port', '0', ...args], {
    env: childEnv,
    stdio: ['ignore', 'ignore', 'pipe'],
  });
  running.add(child);

  let log = '';
  const exited = new Promise((resolve) => {
    child.once('exit', (code, signal) => {
      running.delete(child);
      resolve({ code, signal });
    });
  });
  child.stderr.setEncoding('utf8');

  const listening = new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      child.kill('SIGKILL');
      reject(new Error(`connect2d-server did not report listening within ${startTimeoutMs} ms; log:\n${log}`));
    }, startTimeoutMs);
    child.stderr.on('data', (chunk) => {
      log += chunk;
      const match = LISTENING.exec(log);
      if (match) {
        clearTimeout(timer);
        resolve({ url: match[1], port: Number(match[2]) });
      }
    });
    child.once('error', (error) => {
      clearTimeout(timer);
      reject(new Error(`cannot start ${file}: ${error.message}`));
    });
    exited.then(({ code, signal }) => {
      clearTimeout(timer);
      reject(new Error(`connect2d-server exited (code ${code}, signal ${signal}) before listening; log:\n${log}`));
    });
  });

  const { url, port } = await listening;

  let stopping;
  const stop = ({ timeoutMs = 15000 } = {}) => {
    // Idempotent, so that both a test and its after() hook may call it.
    stopping ??= (async () => {
      if (child.exitCode === null && child.signalCode === null) child.kill('SIGTERM');
      const timer = setTimeout(() => child.kill('SIGKILL'), timeoutMs);
      const status = await exited;
      clearTimeout(timer);
      return status;
    })();
    return stopping;
  };

  return { url, port, process: child, log: () => log, stop };
}
