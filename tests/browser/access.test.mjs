// The page for keyboard and screen reader users: the first Tab offers to skip to the drawing,
// focus rings and the stage lines stand out at 3:1 or more (WCAG 1.4.11), results are spoken
// from a live region, a point can be picked up and moved with the arrow keys, and axe-core finds
// nothing serious at desktop and phone sizes.
// How to run: see harness.mjs.

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { describe, test } from 'node:test';

import { displayOf, drawing, expectClean, expectDrawnAsAnswered, open, paste, screenOf, until, useBrowser } from './harness.mjs';

useBrowser();

// axe-core from the packages the browser.install fixture put into the build tree.
const AXE = readFileSync(
  createRequire(path.join(process.env.CONNECT2D_BROWSER_DEPS ?? path.join(process.cwd(), 'node'), 'package.json')).resolve('axe-core/axe.min.js'),
  'utf8',
);

/**
 * axe-core's violations on the page as it is now, of impact serious or critical, as one line
 * each: the rule, its help, and the elements. Run from DevTools, so that the page's
 * Content-Security-Policy, which allows no inline script, stays as it is.
 */
async function seriousViolations(page) {
  await page.evaluate(AXE);
  const violations = await page.evaluate(() => window.axe.run(document, { resultTypes: ['violations'] }).then((r) => r.violations.map((v) => ({
    id: v.id, impact: v.impact, help: v.help, nodes: v.nodes.map((n) => n.target.join(' ')),
  }))));
  return violations.filter((v) => v.impact === 'serious' || v.impact === 'critical').map((v) => `${v.id} (${v.impact}): ${v.help}: ${v.nodes.join(', ')}`);
}

// WCAG's relative luminance and contrast ratio of two 'rgb(r, g, b)' colours.
function luminance(colour) {
  const [r, g, b] = colour.match(/[\d.]+/g).slice(0, 3).map((v) => {
    const c = Number(v) / 255;
    return c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
  });
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}
function contrast(a, b) {
  const [hi, lo] = [luminance(a), luminance(b)].sort((x, y) => y - x);
  return (hi + 0.05) / (lo + 0.05);
}

/** The focused element's outline and the opaque background colour around it. */
function focusRing(page) {
  return page.evaluate(() => {
    // A file input is invisible over its label, which shows the ring (:focus-within).
    const focused = document.activeElement;
    const el = getComputedStyle(focused).opacity === '0' ? focused.parentElement : focused;
    const style = getComputedStyle(el);
    // The ring lies outside the element (just inside, for the drawing): against what holds it.
    let holder = el.parentElement;
    while (holder && getComputedStyle(holder).backgroundColor.match(/rgba\(.*, 0\)$|transparent/)) holder = holder.parentElement;
    return {
      id: focused.id || focused.textContent.trim(),
      style: style.outlineStyle,
      width: parseFloat(style.outlineWidth),
      colour: style.outlineColor,
      background: holder ? getComputedStyle(holder).backgroundColor : 'rgb(255, 255, 255)',
    };
  });
}

const SQUARE = '0 0\n100 0\n100 100\n0 100\n';

describe('access', () => {
  test('the first Tab offers to skip to the drawing, and focus rings stand out at 3:1', async () => {
    const { page, seen } = await open();
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'skip-link');
    const link = await page.locator('#skip-link').boundingBox();
    assert.ok(link && link.y >= 0 && link.height > 10, `the skip link is on the screen when focused: ${JSON.stringify(link)}`);
    const ring = await focusRing(page);
    assert.ok(ring.style !== 'none' && ring.width >= 2, `a ring: ${JSON.stringify(ring)}`);
    assert.ok(contrast(ring.colour, ring.background) >= 3, `skip link ring ${ring.colour} on ${ring.background}`);
    await page.keyboard.press('Enter');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'canvas', 'Enter on it focuses the drawing');
    assert.ok(!page.url().includes('#canvas'), 'the address keeps the view, not the link');
    const drawingRing = await focusRing(page);
    assert.ok(contrast(drawingRing.colour, 'rgb(255, 255, 255)') >= 3, `drawing ring ${drawingRing.colour}`);
    // Every control reached by Tab has a ring of 3:1 against what is around it.
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]');
    const seenIds = new Set();
    for (;;) {
      await page.keyboard.press('Tab');
      if (await page.evaluate(() => document.activeElement === document.body)) break;  // round the page once
      const r = await focusRing(page);
      if (seenIds.has(r.id) || seenIds.size > 60) break;
      seenIds.add(r.id);
      if (r.id === 'canvas') continue;
      assert.ok(r.style !== 'none' && r.width >= 2, `${r.id}: a ring`);
      assert.ok(contrast(r.colour, r.background) >= 3, `${r.id}: ring ${r.colour} on ${r.background} is ${contrast(r.colour, r.background).toFixed(2)}:1`);
    }
    assert.ok(seenIds.size >= 20 && seenIds.has('canvas') && seenIds.has('mode'), `every control: ${[...seenIds].join(', ')}`);
    await expectClean(page, seen);
    await page.close();
  });

  test('the stage lines stand out at 3:1 against the drawing', async () => {
    const { page, seen } = await open();
    await page.click('button[data-example="spiral"]');
    await expectDrawnAsAnswered(page, seen);
    const background = await page.evaluate(() => getComputedStyle(document.getElementById('drop-zone')).backgroundColor);
    for (const cls of ['stage-bc0', 'stage-enclosing', 'stage-inflated', 'stage-sculptured']) {
      await page.check(`#show-${cls}`);
      const stroke = await until(() => page.locator(`path.${cls}`).evaluate((el) => getComputedStyle(el).stroke).catch(() => null), `${cls} drawn`);
      assert.ok(contrast(stroke, background) >= 3, `${cls}: ${stroke} on ${background} is ${contrast(stroke, background).toFixed(2)}:1`);
      // The swatch next to the toggle is the same colour.
      const swatch = await page.locator(`.swatch-${cls.replace('stage-', '')}`).evaluate((el) => getComputedStyle(el).borderTopColor);
      assert.equal(swatch, stroke, `${cls}: the swatch`);
    }
    await expectClean(page, seen);
    await page.close();
  });

  test('results are spoken from a polite live region', async () => {
    const { page, seen } = await open();
    const region = page.locator('#announce');
    assert.equal(await region.getAttribute('role'), 'status');
    assert.equal(await region.getAttribute('aria-live'), 'polite');
    await page.click('button[data-example="circle"]');
    await expectDrawnAsAnswered(page, seen);
    await until(async () => (await region.textContent()) === '1 closed curve through 36 points', 'the circle spoken');
    await page.click('button[data-example="two"]');
    await until(async () => (await region.textContent()) === `2 closed curves through ${(await expectDrawnAsAnswered(page, seen)).sent.length} points`, 'two objects spoken');
    await expectClean(page, seen);
    await page.close();
  });

  test('axe-core finds no serious or critical violation, with an example and its stages, at desktop and phone size', async () => {
    const { page, seen } = await open();
    assert.deepEqual(await seriousViolations(page), [], 'the empty page');
    await page.click('button[data-example="nonconforming"]');
    await expectDrawnAsAnswered(page, seen);
    await page.click('#stage-next');
    await until(async () => /^1 of 5/.test(await page.textContent('#stage-caption')), 'the first stage');
    assert.deepEqual(await seriousViolations(page), [], 'desktop, an example stepped through');
    await page.setViewportSize({ width: 390, height: 844 });
    await until(async () => (await page.getAttribute('#panel-toggle', 'aria-expanded')) === 'false', 'the controls folded');
    assert.deepEqual(await seriousViolations(page), [], 'phone, the controls folded');
    await page.click('#panel-toggle');
    assert.deepEqual(await seriousViolations(page), [], 'phone, the controls open');
    // The probe does find one: a button with no name.
    await page.evaluate(() => document.body.append(document.createElement('button')));
    assert.match((await seriousViolations(page)).join('\n'), /^button-name \(critical\)/);
    await expectClean(page, seen);
    await page.close();
  });

  test('a point picked up with the keyboard moves with the arrow keys, one step to undo', async () => {
    const { page, seen } = await open();
    await paste(page, SQUARE);
    const first = await expectDrawnAsAnswered(page, seen);
    await page.focus('#canvas');
    await page.keyboard.press(']');
    assert.match(await page.textContent('#announce'), /^Point 1 of 4 picked up, at x 0\.00000, y 0\.00000/);
    const ring = async () => page.evaluate(() => {
      const c = document.getElementById('selected-point');
      return c.classList.contains('off') ? null : [Number(c.getAttribute('cx')), Number(c.getAttribute('cy'))];
    });
    const at = await displayOf(page, first.sent[0]);
    assert.deepEqual((await ring()).map(Math.round), at.map(Math.round), 'point 1 is ringed');
    const before = await screenOf(page, at);
    for (let k = 0; k < 3; ++k) await page.keyboard.press('ArrowRight');
    await page.keyboard.press('Shift+ArrowUp');
    await page.keyboard.press('Enter');
    assert.equal(await ring(), null, 'put down');
    assert.match(await page.textContent('#announce'), /^Point 1 put down at x/);
    const moved = await until(async () => {
      const r = await expectDrawnAsAnswered(page, seen);
      return r.sent[0][0] !== 0 ? r : false;
    }, 'the moved point sent');
    const after = await screenOf(page, await displayOf(page, moved.sent[0]));
    assert.ok(Math.abs(after[0] - before[0] - 24) < 1 && Math.abs(after[1] - before[1] + 40) < 1, `moved from ${before} to ${after}`);
    assert.deepEqual(moved.sent.slice(1), first.sent.slice(1), 'only the picked point moved');
    // The brackets go round the points; Delete removes the one picked.
    await page.keyboard.press('[');
    assert.match(await page.textContent('#announce'), /^Point 4 of 4 picked up/);
    await page.keyboard.press('Delete');
    await until(async () => (await drawing(page)).points.length === 3, 'point 4 deleted');
    await page.keyboard.press('Control+z');
    await until(async () => (await drawing(page)).points.length === 4, 'the deletion undone');
    await page.keyboard.press('Control+z');
    const back = await until(async () => {
      const r = await expectDrawnAsAnswered(page, seen);
      return r.sent[0][0] === 0 && r.sent.length === 4 ? r : false;
    }, 'the whole move undone in one step');
    assert.deepEqual(back.sent, first.sent);
    await expectClean(page, seen);
    await page.close();
  });
});
