// The page on a phone (390 x 844 CSS px, touch): the drawing near the top and nothing wider than
// the screen, the controls folded under a toggle below it; a tap adds a point, a finger on a point drags it and holding it deletes it, two
// fingers zoom, and a swipe that starts beside the points scrolls the page. Touches are sent as
// the touchscreen sends them (Chromium's DevTools input), which scroll the page as a finger does.
// How to run: see harness.mjs.

import assert from 'node:assert/strict';
import path from 'node:path';
import { describe, test } from 'node:test';

import { startDaemon } from '../js/daemon.mjs';
import {
  OUT, START_TIMEOUT_MS, canvasBox, displayOf, drawing, expectClean, expectDrawnAsAnswered, frameOf, open, screenOf, until,
  untilPointAt, useBrowser,
} from './harness.mjs';

const PHONE = { width: 390, height: 844 };
useBrowser({ viewport: PHONE, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });

/** A finger's way over the screen: down at the first place, through the others, then up. */
async function touchPath(page, places, { holdMs = 0, stepMs = 16 } = {}) {
  const cdp = await page.context().newCDPSession(page);
  const at = ([x, y]) => [{ x, y, id: 1 }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(places[0]) });
  if (holdMs) await page.waitForTimeout(holdMs);
  for (const p of places.slice(1)) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(p) });
    await page.waitForTimeout(stepMs);
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

/** Two fingers from `from` (two places) to `to`, in `steps` moves. */
async function pinch(page, from, to, steps = 6) {
  const cdp = await page.context().newCDPSession(page);
  const points = (t) => from.map(([x, y], i) => ({ x: x + (to[i][0] - x) * t, y: y + (to[i][1] - y) * t, id: i + 1 }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: points(0) });
  for (let k = 1; k <= steps; ++k) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: points(k / steps) });
    await page.waitForTimeout(16);
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

const scrollY = (page) => page.evaluate(() => window.scrollY);

async function tapPentagon(page) {
  const box = await canvasBox(page);
  const taps = [[0.5, 0.2], [0.8, 0.45], [0.68, 0.8], [0.32, 0.8], [0.2, 0.45]].map(([fx, fy]) => [box.x + fx * box.width, box.y + fy * box.height]);
  for (const [x, y] of taps) await page.touchscreen.tap(x, y);
  return taps;
}

describe('the page on a phone', () => {
  test('the drawing is near the top, nothing is wider than the screen', async () => {
    const { page, seen } = await open();
    const layout = await page.evaluate(() => ({
      width: document.documentElement.scrollWidth,
      drawing: document.getElementById('canvas').getBoundingClientRect().toJSON(),
      help: getComputedStyle(document.querySelector('#help .for-touch')).display,
    }));
    assert.ok(layout.width <= PHONE.width, `the page is ${layout.width} px wide`);
    assert.ok(layout.drawing.top < 160, `the drawing starts ${layout.drawing.top} px down`);
    assert.ok(layout.drawing.height > 300 && layout.drawing.bottom < PHONE.height, `drawing ${JSON.stringify(layout.drawing)}`);
    assert.ok(layout.drawing.left >= 0 && layout.drawing.right <= PHONE.width);
    assert.notEqual(layout.help, 'none', 'the help speaks of taps');
    await page.tap('#panel-toggle');
    await page.tap('button[data-example="hole"]');
    await expectDrawnAsAnswered(page, seen);
    assert.ok((await page.evaluate(() => document.documentElement.scrollWidth)) <= PHONE.width, 'still no wider with a result');
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: path.join(OUT, 'phone.png') });
    await page.screenshot({ path: path.join(OUT, 'phone-full.png'), fullPage: true });
    await expectClean(page, seen);
    await page.close();
  });

  test('the controls are folded under a toggle, which opens and closes them by touch and by keyboard', async () => {
    const { page, seen } = await open();
    const toggle = page.locator('#panel-toggle');
    const state = () => page.evaluate(() => {
      const body = document.getElementById('panel-body');
      return {
        expanded: document.getElementById('panel-toggle').getAttribute('aria-expanded'),
        shown: body.getClientRects().length > 0,
        width: document.documentElement.scrollWidth,
      };
    });
    assert.equal(await toggle.getAttribute('aria-controls'), 'panel-body');
    assert.match(await toggle.innerText(), /^Controls/, 'the toggle says what it opens');
    assert.deepEqual(await state(), { expanded: 'false', shown: false, width: PHONE.width }, 'folded at first');
    assert.ok(await page.locator('button[data-example="hole"]').isHidden(), 'the examples folded away');
    // Under the drawing and its numbers, as wide as the screen allows.
    const box = await toggle.boundingBox();
    const drawingBox = await canvasBox(page);
    assert.ok(box.y > drawingBox.y + drawingBox.height, `the toggle at ${box.y}, under the drawing`);
    assert.ok(box.x >= 0 && box.x + box.width <= PHONE.width && box.height >= 44, `toggle ${JSON.stringify(box)}`);

    await page.tap('#panel-toggle');
    assert.deepEqual(await state(), { expanded: 'true', shown: true, width: PHONE.width }, 'opened by a tap');
    await page.tap('button[data-example="hole"]');
    await expectDrawnAsAnswered(page, seen);
    assert.equal((await state()).width, PHONE.width, 'nothing wider than the screen, open and with a result');
    await page.screenshot({ path: path.join(OUT, 'phone-controls.png'), fullPage: true });
    await page.tap('#panel-toggle');
    assert.deepEqual(await state(), { expanded: 'false', shown: false, width: PHONE.width }, 'closed by a tap');

    // The keyboard: the toggle is a button, so Tab reaches it and Enter and Space work it.
    await toggle.focus();
    await page.keyboard.press('Enter');
    assert.equal((await state()).expanded, 'true', 'opened by Enter');
    await page.keyboard.press('Space');
    assert.equal((await state()).expanded, 'false', 'closed by Space');
    await expectClean(page, seen);
    await page.close();
  });

  test('a server that wants a token opens the folded controls at the token field', async () => {
    const guarded = await startDaemon({ args: ['--token', 'phone-secret'], startTimeoutMs: START_TIMEOUT_MS });
    try {
      const { page } = await open(guarded.url);
      assert.equal(await page.getAttribute('#panel-toggle', 'aria-expanded'), 'false');
      await tapPentagon(page);
      await until(() => page.locator('#token').isVisible(), 'the token field shown');
      assert.equal(await page.getAttribute('#panel-toggle', 'aria-expanded'), 'true', 'the controls opened');
      assert.ok(await page.locator('#token').evaluate((el) => el === document.activeElement), 'the token field has the focus');
      await page.close();
    } finally {
      await guarded.stop();
    }
  });

  test('taps add points where tapped, and a swipe beside them scrolls the page', async () => {
    const { page, seen } = await open();
    // The controls open, so that the page is longer than the screen.
    await page.tap('#panel-toggle');
    await page.evaluate(() => window.scrollTo(0, 0));
    const taps = await tapPentagon(page);
    const r = await expectDrawnAsAnswered(page, seen);
    assert.equal(r.sent.length, 5);
    for (let i = 0; i < 5; ++i) {
      const [sx, sy] = await screenOf(page, await displayOf(page, r.sent[i]));
      assert.ok(Math.hypot(sx - taps[i][0], sy - taps[i][1]) < 1.5, `point ${i} at ${sx},${sy}, tapped at ${taps[i]}`);
    }
    assert.equal(await scrollY(page), 0);
    // Up from the drawing's empty lower left corner, which holds no point.
    const box = await canvasBox(page);
    const x = box.x + 0.1 * box.width;
    const y = box.y + 0.9 * box.height;
    await touchPath(page, Array.from({ length: 10 }, (_, k) => [x, y - 30 * k]));
    await until(async () => (await scrollY(page)) > 100, 'the page scrolled');
    await page.waitForTimeout(300);
    assert.equal((await drawing(page)).points.length, 5, 'a swipe adds no point');
    await expectClean(page, seen);
    await page.close();
  });

  test('a finger on a point drags it without scrolling; holding it deletes it, and undo brings it back', async () => {
    const { page, seen } = await open();
    await tapPentagon(page);
    const first = await expectDrawnAsAnswered(page, seen);
    const from = await screenOf(page, first.drawn.points[2]);
    const to = [from[0] + 40, from[1] + 60];
    const way = Array.from({ length: 8 }, (_, k) => [from[0] + ((to[0] - from[0]) * k) / 7, from[1] + ((to[1] - from[1]) * k) / 7]);
    await touchPath(page, way);
    const moved = await untilPointAt(page, seen, 2, to, 'point 2 under the finger');
    assert.equal(moved.sent.length, 5, 'a drag adds no point');
    assert.equal(await scrollY(page), 0, 'the page did not scroll');

    const held = await screenOf(page, moved.drawn.points[0]);
    await touchPath(page, [held], { holdMs: 900 });
    const after = await until(async () => {
      const r = await expectDrawnAsAnswered(page, seen);
      return r.sent.length === 4 ? r : false;
    }, 'the held point deleted');
    assert.ok(!after.sent.some((p) => p[0] === moved.sent[0][0] && p[1] === moved.sent[0][1]));
    assert.deepEqual(after.sent, moved.sent.slice(1), 'only the held point');
    await page.tap('#panel-toggle');
    await page.tap('#undo');
    await until(async () => (await expectDrawnAsAnswered(page, seen)).sent.length === 5, 'undone');
    await expectClean(page, seen);
    await page.close();
  });

  test('two fingers zoom the drawing, not the page', async () => {
    const { page, seen } = await open();
    await tapPentagon(page);
    await expectDrawnAsAnswered(page, seen);
    const width = async () => (await page.getAttribute('#canvas', 'viewBox')).split(' ').map(Number)[2] / (await frameOf(page)).scale;
    const before = await width();
    const box = await canvasBox(page);
    const cx = box.x + box.width / 2;
    const cy = box.y + box.height / 2;
    await pinch(page, [[cx - 30, cy], [cx + 30, cy]], [[cx - 90, cy], [cx + 90, cy]]);
    const zoomed = await until(async () => {
      const w = await width();
      return w < before / 2 ? w : false;
    }, 'zoomed in');
    assert.ok(zoomed > before / 4, `fingers 3 times as far apart: ${before} became ${zoomed}`);
    assert.equal(await page.evaluate(() => window.visualViewport.scale), 1, 'the page itself is not zoomed');
    assert.equal((await drawing(page)).points.length, 5, 'a pinch adds no point');
    await expectClean(page, seen);
    await page.close();
  });
});
