// The page at 1,000, 10,000 and 50,000 points, timed in Debian's Chromium and printed: a frame of
// a drag (from the pointer event to after the frame is painted) under 16 ms at 10,000 points
// and under 50 ms at 50,000, and 50,000 pasted points drawn with their curve within the server's
// own time plus 300 ms; CONNECT2D_TIMING_TARGETS=1 makes a run fail when they are not met. How
// to run: see harness.mjs.

import assert from 'node:assert/strict';
import { describe, test } from 'node:test';

import {
  displayOf, drawing, env, expectClean, expectDrawnAsAnswered, open, screenOf, until, useBrowser,
} from './harness.mjs';

useBrowser();

// A wavy ring, sampled in a scrambled order, coordinates to a thousandth.
function ring(n) {
  return Array.from({ length: n }, (_, k) => {
    const a = (2 * Math.PI * ((k * 7919) % n)) / n;
    const r = 1000 * (1 + 0.02 * Math.sin(7 * a));
    return [Math.round(r * Math.cos(a) * 1000) / 1000, Math.round(r * Math.sin(a) * 1000) / 1000];
  });
}

const median = (values) => [...values].sort((a, b) => a - b)[Math.floor(values.length / 2)];

/**
 * The daemon's time for `points` as the browser sees it when it does nothing else: the page's
 * request sent by a bare fetch() from the page (Chromium's own connection, encodings and
 * decompression) until the answer's last byte, median of `times`.
 */
function serverMs(page, points, times = 3) {
  return page.evaluate(async ([body, count]) => {
    const times = [];
    for (let k = 0; k < count; ++k) {
      const started = performance.now();
      const answer = await fetch('/v1/reconstruct', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body });
      if (answer.status !== 200) throw new Error(`HTTP ${answer.status}`);
      await answer.arrayBuffer();
      times.push(performance.now() - started);
    }
    return times.sort((x, y) => x - y)[Math.floor(count / 2)];
  }, [JSON.stringify({ points, options: { mode: 'single', delaunay: 'auto', stages: false } }), times]);
}

/** Pastes `points` and times it until the frame that shows their curve has been painted. */
function timePaste(page, points) {
  return page.evaluate(async (text) => {
    const layer = document.getElementById('layer-curves');
    const drawn = new Promise((resolve) => {
      const watch = new MutationObserver(() => {
        if (!layer.querySelector('polygon')) return;
        watch.disconnect();
        requestAnimationFrame(() => setTimeout(resolve));
      });
      watch.observe(layer, { childList: true });
    });
    const started = performance.now();
    const data = new DataTransfer();
    data.setData('text/plain', text);
    document.body.dispatchEvent(new ClipboardEvent('paste', { clipboardData: data, bubbles: true, cancelable: true }));
    await drawn;
    return performance.now() - started;
  }, points.map((p) => p.join(' ')).join('\n'));
}

/**
 * Drags point 0 by `moves` small steps, each sent when the frame of the one before has been
 * painted. For each frame: `work`, the main thread's time in the pointer event's handlers and in
 * the frame's update and paint (what must fit in 16 ms for 60 frames a second), and `latency`,
 * from the event to after the paint, which adds the wait for the display's next frame.
 */
async function timeDrag(page, points, moves) {
  const [x, y] = await screenOf(page, await displayOf(page, points[0]));
  await page.evaluate(() => {
    window.__frames = null;
    let handling = null;
    window.addEventListener('pointermove', (event) => {
      if (window.__frames) handling = { at: event.timeStamp, started: performance.now() };
    }, { capture: true });
    window.addEventListener('pointermove', () => {
      if (!handling) return;
      const mine = handling;
      handling = null;
      mine.handled = performance.now();
      requestAnimationFrame(() => {
        const update = performance.now();
        setTimeout(() => {
          const painted = performance.now();
          window.__frames.push({ work: mine.handled - mine.started + (painted - update), latency: painted - mine.at });
        });
      });
    });
  });
  const frame = () => page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => setTimeout(resolve))));
  await page.mouse.move(x, y);
  await page.mouse.down();
  await frame();
  await page.evaluate(() => { window.__frames = []; });
  for (let k = 1; k <= moves; ++k) {
    await page.mouse.move(x + 3 * k, y + 2 * k);
    await frame();
  }
  await page.mouse.up();
  return page.evaluate(() => window.__frames);
}

describe('the page at scale', () => {
  const targets = { 1000: {}, 10000: { frameMs: 16 }, 50000: { frameMs: 50, pasteOverServerMs: 300 } };
  for (const [count, target] of Object.entries(targets).map(([n, t]) => [Number(n), t])) {
    test(`${count} points: paste, drag`, async () => {
      const { page, seen } = await open();
      const points = ring(count);
      // The daemon's first request of a size grows its memory: one before the paste, so that the
      // page's request and the ones it is compared with meet the same daemon.
      await serverMs(page, points, 1);
      const paste = await timePaste(page, points);
      const server = await serverMs(page, points);
      const { drawn } = await expectDrawnAsAnswered(page, seen);
      assert.equal(drawn.points.length, count);
      const frames = await timeDrag(page, points, 20);
      assert.equal(frames.length, 20, 'one frame per pointer move');
      // One point followed the pointer, 60 px right and 40 px down: the one nearest to where the
      // drag started (the pointer's position is whole pixels, and the points are packed tighter).
      const moved = await until(async () => {
        const now = (await drawing(page)).points;
        const changed = now.flatMap((p, i) => (p[0] !== drawn.points[i][0] || p[1] !== drawn.points[i][1] ? [i] : []));
        return changed.length > 0 ? { changed, from: drawn.points[changed[0]], to: now[changed[0]] } : false;
      }, 'the dragged point moved');
      assert.equal(moved.changed.length, 1, 'one point moved');
      const [from, to] = await Promise.all([screenOf(page, moved.from), screenOf(page, moved.to)]);
      assert.ok(Math.abs(to[0] - from[0] - 60) < 2 && Math.abs(to[1] - from[1] - 40) < 2, `moved from ${from} to ${to}`);
      const work = median(frames.map((f) => f.work));
      const latency = median(frames.map((f) => f.latency));
      console.log(`${count} points: drag frame median ${work.toFixed(1)} ms of work (slowest ${Math.max(...frames.map((f) => f.work)).toFixed(1)} ms), `
        + `${latency.toFixed(1)} ms from the event to the painted frame; paste to curve painted ${paste.toFixed(0)} ms, `
        + `server alone ${server.toFixed(0)} ms`);
      // The timings are printed always and checked against the targets only on request
      // (CONNECT2D_TIMING_TARGETS=1): on a shared machine they measure its load as much as the page.
      if (process.env.CONNECT2D_TIMING_TARGETS === '1') {
        if (target.frameMs) assert.ok(work < target.frameMs, `a drag frame takes ${work.toFixed(1)} ms at ${count} points`);
        if (target.pasteOverServerMs) {
          assert.ok(paste < server + target.pasteOverServerMs, `pasting takes ${paste.toFixed(0)} ms, the server ${server.toFixed(0)} ms`);
        }
      }
      await expectClean(page, seen);
      await page.close();
    });
  }
});
