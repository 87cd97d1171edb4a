// The page connect2d-server serves at /, in Debian's Chromium driven by playwright-core: what is
// drawn must be what the server answered, for clicks, drags, deletions, examples, stages, pictures,
// pastes and the keyboard; errors appear in words; downloads hold the result. How to run: see
// harness.mjs.

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { describe, test } from 'node:test';

import { toFrame } from '../../client/web/frame.js';
import { makeExample, strokes } from '../../client/web/shapes.js';
import { startDaemon } from '../js/daemon.mjs';
import { framePng } from '../js/png.mjs';
import {
  OUT, START_TIMEOUT_MS, answerOf, canvasBox, clickPoints, close, displayOf, download, drawing, dropFile, env,
  expectClean, expectDrawnAsAnswered, frameOf, numbers, open, paintedAt, paste, rasterAt, screenOf, stubReconstruct,
  svgParses, until, untilPointAt, useBrowser,
} from './harness.mjs';

useBrowser();

const PENTAGON = [[0.5, 0.2], [0.8, 0.45], [0.68, 0.8], [0.32, 0.8], [0.2, 0.45]];

// A C open to the right (centre (-150, 0), radius 100), a closed square, a segment and a lone
// point, with the curves the curves mode would find through them.
const C_ARC = [60, 90, 120, 150, 180, 210, 240, 270, 300].map((deg) => {
  const a = (deg * Math.PI) / 180;
  return [Math.round((-150 + 100 * Math.cos(a)) * 100) / 100, Math.round(100 * Math.sin(a) * 100) / 100];
});
const MIXED = {
  points: [...C_ARC, [50, -50], [150, -50], [150, 50], [50, 50], [230, -80], [230, 80], [0, 160]],
  curves: [
    { closed: false, indices: [0, 1, 2, 3, 4, 5, 6, 7, 8] },
    { closed: true, indices: [9, 10, 11, 12] },
    { closed: false, indices: [14, 13] },
    { closed: false, indices: [15] },
  ],
};

// What the last step of the step-through says of the final curve of `edges` edges: what the
// repair changed, and the smooth reading when it ran.
function finalCaption(edges, stats) {
  const plural = (n, word) => `${n} ${word}${n === 1 ? '' : 's'}`;
  const repair = stats.repairs || stats.inserted
    ? `the repair of non-conforming vertices made ${plural(stats.repairs, 'edge exchange')} and put ${plural(stats.inserted, 'interior point')} on the curve`
    : 'no repair needed';
  const smooth = stats.smoothed_edges ? `; the samples are sparse, so the curve that turns least was read: ${plural(stats.smoothed_edges, 'edge')} changed` : '';
  return `${edges} edges, ${repair}${smooth}`;
}

// Loads example `id`, starts the step-through and waits for the answer with the stages: the
// answer, and a reader of the caption shown.
async function stepThrough(page, seen, id) {
  await page.click(`button[data-example="${id}"]`);
  await expectDrawnAsAnswered(page, seen);
  await page.click('#stage-next');
  const answer = await until(async () => {
    const last = seen.exchanges.at(-1);
    return last?.body.stages && last.request.points.length === makeExample(id, 1).points.length ? last.body : false;
  }, `${id}: the stages asked for`);
  await until(async () => /^1 of 5 · BC0/.test(await page.textContent('#stage-caption')), `${id}: step 1`);
  return answer;
}

const edgeKey = (edges) => edges.map(([a, b]) => (a < b ? `${a} ${b}` : `${b} ${a}`)).sort().join(',');
const curveEdges = (curve) => curve.indices.map((a, i, ix) => [a, ix[(i + 1) % ix.length]]);
/** The other ends of `v`'s edges among `edges`, ascending. */
const edgesAt = (edges, v) => edges.filter((e) => e.includes(v)).map(([a, b]) => (a === v ? b : a)).sort((x, y) => x - y);

// ---- tests

describe('page', () => {
  test('loads with its empty state, from its own origin only', async () => {
    const { page, seen } = await open();
    assert.match(await page.title(), /connect2d/);
    assert.ok(await page.locator('#empty-state').isVisible(), 'the empty state says what to do');
    assert.ok(await page.locator('#panel-body').isVisible(), 'the controls are open on a wide screen');
    assert.ok(await page.locator('#panel-toggle').isHidden(), 'with no toggle to fold them');
    assert.match(await page.locator('#empty-state').innerText(), /^No points yet\s+Click anywhere/);
    await until(async () => (await page.locator('#server-status').textContent()) === 'server ok', 'server status');
    assert.ok(await page.locator('#message').isHidden());
    assert.ok(await page.locator('#token-section').isHidden(), 'no token field while none is needed');
    assert.ok(await page.locator('#download-json').isDisabled());
    await expectClean(page, seen);
    await page.close();
  });

  test('clicked points are drawn where clicked, with the server\'s curve', async () => {
    const { page, seen } = await open();
    const clicked = await clickPoints(page, PENTAGON);
    const { answer, sent } = await expectDrawnAsAnswered(page, seen);
    assert.equal(sent.length, 5);
    assert.equal(answer.curves.length, 1);
    assert.equal(answer.curves[0].indices.length, 5);
    assert.deepEqual([...answer.curves[0].indices].sort(), [0, 1, 2, 3, 4]);
    // Each point lies under the pointer that made it.
    for (let i = 0; i < 5; i++) {
      const [sx, sy] = await screenOf(page, await displayOf(page, sent[i]));
      assert.ok(Math.hypot(sx - clicked[i][0], sy - clicked[i][1]) < 1.5, `point ${i} at ${sx},${sy}, clicked ${clicked[i]}`);
    }
    // Clicked on screen (y down), sent y up: the first point, at the top, has the largest y.
    assert.equal(Math.max(...sent.map((p) => p[1])), sent[0][1]);
    const n = await numbers(page);
    assert.equal(n.points, '5');
    assert.equal(n.curves, '1');
    assert.deepEqual([n.closed, n.open], ['1', '0']);
    assert.equal(n.uncovered, '0');
    assert.equal(n.engine, answer.stats.engine);
    assert.match(n['server-ms'], /^\d+(\.\d+)? ms$/);
    assert.match(n['round-trip-ms'], /^\d+(\.\d+)? ms$/);
    assert.ok(await page.locator('#empty-state').isHidden());
    assert.ok(await page.locator('#download-json').isEnabled());
    await expectClean(page, seen);
    await page.close();
  });

  test('dragging moves a point and right-click deletes one', async () => {
    const { page, seen } = await open();
    await clickPoints(page, PENTAGON);
    const first = await expectDrawnAsAnswered(page, seen);
    const box = await canvasBox(page);
    // Drag point 2 well outward; the curve follows.
    const [fromX, fromY] = await screenOf(page, first.drawn.points[2]);
    const to = [box.x + 0.9 * box.width, box.y + 0.9 * box.height];
    await page.mouse.move(fromX, fromY);
    await page.mouse.down();
    await page.mouse.move((fromX + to[0]) / 2, (fromY + to[1]) / 2, { steps: 4 });
    await page.mouse.move(to[0], to[1], { steps: 4 });
    await page.mouse.up();
    const moved = await untilPointAt(page, seen, 2, to, 'point 2 did not follow the drag');
    assert.equal(moved.sent.length, 5, 'a drag moves a point, it does not add one');
    assert.ok(first.sent.slice(0, 2).every((p, i) => close(p[0], moved.sent[i][0]) && close(p[1], moved.sent[i][1])));

    // Right-click point 0: four points remain, and so four vertices.
    const [x0, y0] = await screenOf(page, moved.drawn.points[0]);
    await page.mouse.click(x0, y0, { button: 'right' });
    const after = await until(async () => {
      const r = await expectDrawnAsAnswered(page, seen);
      return r.sent.length === 4 ? r : false;
    }, 'the right-clicked point was not deleted');
    assert.equal(after.answer.curves[0].indices.length, 4);
    assert.ok(!after.sent.some((p) => close(p[0], moved.sent[0][0]) && close(p[1], moved.sent[0][1])));
    assert.equal((await numbers(page)).points, '4');

    // Undo and redo, by keyboard and buttons: the deletion, then the drag (one step), then redone.
    const sentNow = async (count) => until(async () => {
      const r = await expectDrawnAsAnswered(page, seen);
      return r.sent.length === count ? r.sent : false;
    }, `${count} points`);
    await page.focus('#canvas');
    await page.keyboard.press('Control+z');
    assert.deepEqual(await sentNow(5), moved.sent);
    await page.keyboard.press('Control+z');
    const unmoved = await sentNow(5);
    await until(async () => {
      const sent = await sentNow(5);
      return close(sent[2][0], first.sent[2][0]) && close(sent[2][1], first.sent[2][1]);
    }, 'the drag undone');
    assert.ok(unmoved);
    await page.click('#redo');
    await until(async () => {
      const sent = await sentNow(5);
      return close(sent[2][0], moved.sent[2][0]) && close(sent[2][1], moved.sent[2][1]);
    }, 'the drag redone');
    await page.focus('#canvas');
    await page.keyboard.press('Control+Shift+z');
    assert.deepEqual(await sentNow(4), after.sent);
    assert.ok(await page.locator('#redo').isDisabled());
    // Back to no points: five clicks, a drag and a deletion are seven steps.
    for (let k = 0; k < 7; ++k) await page.click('#undo');
    await until(async () => (await drawing(page)).points.length === 0, 'every step undone');
    assert.ok(await page.locator('#undo').isDisabled());
    await expectClean(page, seen);
    await page.close();
  });

  test('example shapes: the same points every time, holes and objects in components mode', async () => {
    const { page, seen } = await open();
    const expectations = {
      circle: { mode: 'single', curves: 1, holes: 0, points: 36 },
      star: { mode: 'single', curves: 1, holes: 0 },
      spiral: { mode: 'single', curves: 1, holes: 0 },
      noisy: { mode: 'single', curves: 1, holes: 0, points: 90 },
      two: { mode: 'components', curves: 2, holes: 0 },
      hole: { mode: 'components', curves: 2, holes: 1, points: 72 },
      nonconforming: { mode: 'single', curves: 1, holes: 0, points: 67 },
      'sparse-spiral': { mode: 'single', curves: 1, holes: 0, points: 140 },
    };
    for (const [id, want] of Object.entries(expectations)) {
      await page.click(`button[data-example="${id}"]`);
      const r = await until(async () => {
        const last = seen.exchanges.at(-1);
        if (!last || last.request?.options?.mode !== want.mode) return false;
        return expectDrawnAsAnswered(page, seen);
      }, `example ${id}`);
      assert.equal(await page.inputValue('#mode'), want.mode, id);
      assert.equal(r.answer.curves.length, want.curves, id);
      assert.equal(r.drawn.curves.filter((c) => c.hole).length, want.holes, `${id}: holes`);
      assert.deepEqual(r.answer.uncovered, [], `${id}: every point on a curve`);
      if (want.points) assert.equal(r.sent.length, want.points, id);
      if (want.mode === 'single') assert.equal(new Set(r.answer.curves[0].indices).size, r.sent.length, `${id}: the curve goes through every point`);
      const n = await numbers(page);
      assert.deepEqual([n.curves, n.closed, n.open], [String(want.curves), String(want.curves), '0'], id);
    }
    // Seeded: the star again gives the very same points.
    const stars = () => seen.exchanges.filter((e) => e.request?.points?.length && e.status === 200);
    await page.click('button[data-example="star"]');
    await expectDrawnAsAnswered(page, seen);
    const all = stars();
    const starRequests = all.filter((e) => JSON.stringify(e.request.points) === JSON.stringify(all.at(-1).request.points));
    assert.ok(starRequests.length >= 2, 'clicking Star twice sends the same points');
    await expectClean(page, seen);
    await page.close();
  });

  test('curves mode: an open curve is a polyline, unfilled and not closed, its ends marked; a lone point a dot', async () => {
    const { page, seen } = await open();
    await stubReconstruct(page, (request) => answerOf(request.points, MIXED.curves, request));
    await page.selectOption('#mode', 'curves');
    await paste(page, MIXED.points.map((p) => p.join(' ')).join('\n'));
    const r = await expectDrawnAsAnswered(page, seen);
    assert.deepEqual(r.sent, MIXED.points);
    assert.equal(seen.exchanges.at(-1).request.options.mode, 'curves', 'the mode is sent');
    assert.deepEqual(r.drawn.curves.map((c) => c.element), ['polyline', 'polygon', 'polyline', 'circle']);
    assert.notEqual(r.drawn.curves[1].fill, 'none', 'a closed curve keeps its fill');

    // The C's ends are at (-100, ±86.6): a closing segment would
    // pass through (-100, 0), a fill would cover the C's centre (-150, 0).
    const unpainted = async (what) => {
      for (const [p, name] of [[[-100, 0], 'where a closing segment would be'], [[-150, 0], 'inside the C']]) {
        assert.equal(await paintedAt(page, p), null, `${what}: nothing is painted ${name}`);
      }
    };
    await unpainted('curves');
    // The probe does see a stroke and a fill.
    assert.deepEqual(await paintedAt(page, [-125, 93.3]), { layer: 'layer-curves', element: 'polyline', class: 'curve open' });
    assert.deepEqual(await paintedAt(page, [100, 0]), { layer: 'layer-curves', element: 'polygon', class: 'curve' });

    const n = await numbers(page);
    assert.deepEqual([n.points, n.curves, n.closed, n.open], ['16', '4', '1', '3']);

    // The stages are edge lists: with every toggle on, still no segment between the C's ends.
    const edges = 8 + 4 + 1;
    for (const id of ['#show-stage-bc0', '#show-stage-enclosing', '#show-stage-inflated', '#show-stage-sculptured']) await page.check(id);
    await until(async () => {
      if (!seen.exchanges.at(-1)?.request?.options?.stages) return false;
      const ds = await page.locator('#layer-stages path').evaluateAll((els) => els.map((e) => e.getAttribute('d')));
      return ds.length === 4 && ds.every((d) => (d.match(/M/g) ?? []).length === edges);
    }, 'four stages of 13 edges each');
    await unpainted('stages');
    await page.screenshot({ path: path.join(OUT, 'curves.png') });

    // Whatever mode is picked goes with the next request.
    for (const mode of ['single', 'components', 'curves']) {
      await page.selectOption('#mode', mode);
      await until(() => seen.exchanges.at(-1)?.request?.options?.mode === mode, `mode ${mode} sent`);
    }
    await expectDrawnAsAnswered(page, seen);
    await expectClean(page, seen);
    await page.close();
  });

  test('two points: nothing to send in single mode, one open curve in curves mode', async () => {
    const { page, seen } = await open();
    await clickPoints(page, PENTAGON.slice(0, 2));
    await until(async () => (await drawing(page)).points.length === 2, 'two points drawn');
    await page.waitForTimeout(300);  // well past the page's debounce
    assert.equal(seen.exchanges.filter((e) => e.request?.points).length, 0, 'single mode needs three points');
    // Said over the drawing, where the user is clicking, and gone once the points make a curve.
    assert.ok(await page.locator('#hint').isVisible());
    assert.match(await page.locator('#hint').textContent(), /Two points: add 1 more/);
    await page.selectOption('#mode', 'curves');
    const r = await expectDrawnAsAnswered(page, seen);
    assert.ok(await page.locator('#hint').isHidden());
    assert.equal(r.sent.length, 2);
    assert.equal(seen.exchanges.at(-1).request.options.mode, 'curves');
    assert.deepEqual(r.answer.curves, [{ closed: false, indices: [0, 1], parent: null, role: 'open' }]);
    assert.deepEqual(r.drawn.curves.map((c) => c.element), ['polyline']);
    await expectClean(page, seen);
    await page.close();
  });

  test('open strokes example: curves mode, every stroke open, and downloads that keep them open', async () => {
    const { page, seen } = await open();
    // As JSON carries them, which has no -0.
    const asSent = (v) => JSON.parse(JSON.stringify(v));
    const { points, mode } = asSent(makeExample('strokes', 1));
    assert.equal(mode, 'curves');
    const at = new Map(points.map((p, i) => [p.join(','), i]));
    const lines = asSent(strokes());
    const truth = lines.map((line) => ({ closed: false, indices: line.map((p) => at.get(p.join(','))) }));
    await stubReconstruct(page, (request) => answerOf(request.points, truth, request));
    await page.click('button[data-example="strokes"]');
    const r = await expectDrawnAsAnswered(page, seen);
    assert.equal(await page.inputValue('#mode'), 'curves');
    assert.equal(seen.exchanges.at(-1).request.options.mode, 'curves');
    assert.deepEqual(r.sent, points);
    assert.deepEqual(r.drawn.curves.map((c) => c.element), lines.map(() => 'polyline'));
    const n = await numbers(page);
    assert.deepEqual([n.curves, n.closed, n.open], [String(lines.length), '0', String(lines.length)]);
    // The arcs (the S passes through the middle of its own chord): nothing between their ends.
    for (const line of lines.slice(0, 3)) {
      const [x0, y0] = line[0], [x1, y1] = line.at(-1);
      assert.equal(await paintedAt(page, [(x0 + x1) / 2, (y0 + y1) / 2]), null, `chord of the stroke from ${line[0]}`);
    }
    await page.screenshot({ path: path.join(OUT, 'strokes.png') });

    const json = JSON.parse((await download(page, '#download-json')).text);
    assert.deepEqual(json.curves, truth);
    assert.deepEqual(json.points, points);

    const fc = JSON.parse((await download(page, '#download-geojson')).text);
    assert.deepEqual(fc.features.map((f) => f.geometry), lines.map((line) => ({ type: 'LineString', coordinates: line })));
    assert.ok(fc.features.every((f) => f.properties.role === 'open' && f.properties.closed === false));

    const svg = await download(page, '#download-svg');
    assert.ok(await svgParses(page, svg.text), 'the SVG parses');
    assert.equal((svg.text.match(/<polygon /g) ?? []).length, 0, 'no open curve is written as a polygon');
    const polylines = [...svg.text.matchAll(/<polyline [^>]*>/g)].map((m) => m[0]);
    assert.equal(polylines.length, lines.length);
    polylines.forEach((el, k) => {
      assert.match(el, /fill="none"/, `stroke ${k} is not filled`);
      assert.equal(/points="([^"]*)"/.exec(el)[1].trim().split(/\s+/).length, lines[k].length, `stroke ${k}: one vertex per point`);
    });
    assert.equal((svg.text.match(/class="curve-end"/g) ?? []).length, 2 * lines.length, 'two ends per stroke');
    await expectClean(page, seen);
    await page.close();
  });

  test('stage toggles draw BC0, the enclosing, the inflated and the sculptured boundary from the answer', async () => {
    const { page, seen } = await open();
    await page.click('button[data-example="spiral"]');
    await expectDrawnAsAnswered(page, seen);
    for (const [id, cls, key] of [
      ['#show-stage-bc0', 'stage-bc0', 'boundary_complex'],
      ['#show-stage-enclosing', 'stage-enclosing', 'enclosing_boundary'],
      ['#show-stage-inflated', 'stage-inflated', 'inflated_boundary'],
      ['#show-stage-sculptured', 'stage-sculptured', 'sculptured_boundary'],
    ]) {
      await page.check(id);
      const edges = await until(async () => {
        const last = seen.exchanges.at(-1);
        if (!last?.request?.options?.stages || !last.body.stages) return false;
        const d = await page.locator(`path.${cls}`).getAttribute('d', { timeout: 100 }).catch(() => null);
        return d ? { d, expected: last.body.stages[key] } : false;
      }, `${cls} drawn`);
      assert.ok(edges.expected.length > 0);
      assert.equal((edges.d.match(/M/g) ?? []).length, edges.expected.length, `${cls}: one segment per edge`);
      await page.uncheck(id);
      await until(async () => (await page.locator(`path.${cls}`).count()) === 0, `${cls} hidden`);
    }
    // With every stage off, the next change asks without stages again.
    await page.click('button[data-example="circle"]');
    await until(async () => seen.exchanges.at(-1)?.request?.points?.length === 36, 'circle sent');
    assert.equal(seen.exchanges.at(-1).request.options.stages, false);
    assert.equal(seen.exchanges.at(-1).body.stages, undefined);
    await expectClean(page, seen);
    await page.close();
  });

  test('stepping through the stages shows each alone, with its counts, on examples where they differ', async () => {
    const { page, seen } = await open();
    const caption = () => page.textContent('#stage-caption');
    const shownStages = () => page.locator('#layer-stages path').evaluateAll((els) => els.map((e) => [e.getAttribute('class'), (e.getAttribute('d').match(/M/g) ?? []).length]));
    for (const id of ['slot', 'scattered']) {
      const r = await stepThrough(page, seen, id);
      const { stages, stats } = r;
      // The examples are there to show stages that differ: BC0 from the enclosing boundary, and
      // the inflated boundary from the final curve.
      assert.notEqual(edgeKey(stages.boundary_complex), edgeKey(stages.enclosing_boundary), `${id}: BC0 and the enclosing boundary`);
      const final = curveEdges(r.curves[0]);
      assert.notEqual(edgeKey(stages.inflated_boundary), edgeKey(final), `${id}: the inflated boundary and the final curve`);
      assert.equal(await caption(), `1 of 5 · BC0, the boundary complex: ${stages.boundary_complex.length} edges in ${stats.boundary_complex_components} component${stats.boundary_complex_components === 1 ? '' : 's'}`);
      assert.deepEqual(await shownStages(), [['stage stage-bc0', stages.boundary_complex.length]]);
      assert.ok(await page.evaluate(() => document.getElementById('canvas').classList.contains('stepping')), 'the curve is faint');
      await page.click('#stage-next');
      assert.match(await caption(), new RegExp(`^2 of 5 · Enclosing boundary: ${stages.enclosing_boundary.length} edges around ${stats.enclosing_triangles} triangles`));
      assert.deepEqual(await shownStages(), [['stage stage-enclosing', stages.enclosing_boundary.length]]);
      await page.click('#stage-next');
      assert.match(await caption(), new RegExp(`^3 of 5 · Inflated boundary: ${stages.inflated_boundary.length} edges, ${stats.inflated_triangles} triangles? added by inflating$`));
      assert.deepEqual(await shownStages(), [['stage stage-inflated', stages.inflated_boundary.length]]);
      await page.click('#stage-next');
      assert.match(await caption(), new RegExp(`^4 of 5 · Sculptured boundary: ${stages.sculptured_boundary.length} edges after sculpturing away ${stats.sculptured_triangles} triangles?`));
      assert.deepEqual(await shownStages(), [['stage stage-sculptured', stages.sculptured_boundary.length]]);
      await page.click('#stage-next');
      assert.equal(await caption(), `5 of 5 · Final curve: ${finalCaption(final.length, stats)}`);
      assert.deepEqual(await shownStages(), []);
      assert.equal(await page.textContent('#stage-next'), 'Done');
      await page.click('#stage-prev');
      assert.match(await caption(), /^4 of 5/);
      await page.screenshot({ path: path.join(OUT, `stage-${id}.png`) });
      await page.click('#stage-next');
      await page.click('#stage-next');
      assert.ok(await page.locator('#stage-caption').isHidden(), 'done: back to the toggles');
      assert.deepEqual(await shownStages(), []);
    }
    // Where a stage is the final curve already, the caption says so.
    await page.click('button[data-example="circle"]');
    await expectDrawnAsAnswered(page, seen);
    await page.click('#stage-next');
    await until(async () => /the same as the next stage here/.test(await caption()), 'the circle\'s BC0 said to equal the next stage');
    await page.click('#stage-next');
    await page.click('#stage-next');
    await page.click('#stage-next');
    assert.match(await caption(), /^4 of 5 · Sculptured boundary: .*\(the same as the final curve here\)$/);
    await expectClean(page, seen);
    await page.close();
  });

  test('the non-conforming vertex example: BC0 passes a vertex twice, the final curve once', async () => {
    const { page, seen } = await open();
    const r = await stepThrough(page, seen, 'nonconforming');
    const { stages, stats } = r;
    const final = curveEdges(r.curves[0]);
    // The vertex of the paper's figure 8: four BC0 edges, two umbrellas on the enclosing
    // boundary, made manifold by inflating; on the final curve two edges, not those of BC0.
    const v = r.curves[0].indices.find((i) => edgesAt(stages.boundary_complex, i).length === 4);
    assert.notEqual(v, undefined, 'a vertex with four BC0 edges');
    assert.equal(edgesAt(stages.enclosing_boundary, v).length, 4, 'it does not conform on the enclosing boundary');
    assert.equal(edgesAt(stages.inflated_boundary, v).length, 2, 'inflating made it manifold');
    assert.ok(stats.inflated_triangles >= 1);
    assert.equal(edgesAt(final, v).length, 2);
    assert.notDeepEqual(edgesAt(final, v), edgesAt(stages.boundary_complex, v));
    // Step 1 draws BC0's four segments at that vertex.
    const at = await displayOf(page, makeExample('nonconforming', 1).points[v]);
    const d = await page.locator('#layer-stages path.stage-bc0').getAttribute('d');
    const ends = [...d.matchAll(/[ML](-?[\d.]+) (-?[\d.]+)/g)].map((m) => [Number(m[1]), Number(m[2])]);
    assert.equal(ends.filter((p) => close(p[0], at[0]) && close(p[1], at[1])).length, 4, 'four BC0 segments end at the vertex');
    for (let k = 0; k < 4; ++k) await page.click('#stage-next');
    assert.equal(await page.textContent('#stage-caption'), `5 of 5 · Final curve: ${finalCaption(final.length, stats)}`);
    await page.screenshot({ path: path.join(OUT, 'stage-nonconforming.png') });
    await expectClean(page, seen);
    await page.close();
  });

  test('the sparse spiral: the smooth reading changes the sculptured boundary, and the last step says so', async () => {
    const { page, seen } = await open();
    const r = await stepThrough(page, seen, 'sparse-spiral');
    const { stages, stats } = r;
    assert.ok(stats.smoothed_edges > 0, `smoothed edges: ${stats.smoothed_edges}`);
    assert.equal(r.curves[0].indices.length, 140, 'one curve through all points');
    const final = curveEdges(r.curves[0]);
    assert.notEqual(edgeKey(stages.sculptured_boundary), edgeKey(final), 'the sculptured boundary is not the final curve');
    for (let k = 0; k < 3; ++k) await page.click('#stage-next');
    assert.match(await page.textContent('#stage-caption'), /^4 of 5 · Sculptured boundary: \d+ edges after sculpturing away \d+ triangles$/);
    await page.click('#stage-next');
    const caption = await page.textContent('#stage-caption');
    assert.match(caption, new RegExp(`the samples are sparse, so the curve that turns least was read: ${stats.smoothed_edges} edges changed$`));
    assert.equal(caption, `5 of 5 · Final curve: ${finalCaption(final.length, stats)}`);
    await page.screenshot({ path: path.join(OUT, 'stage-sparse-spiral.png') });
    await expectClean(page, seen);
    await page.close();
  });

  test('the Delaunay triangulation is drawn under the curve, every curve edge one of its edges', async () => {
    const { page, seen } = await open();
    // Points on the hull, collinear ones included: a triangulation of n points has 3n - 3 - h edges.
    const hull = (points) => {
      const p = [...points].sort((a, b) => a[0] - b[0] || a[1] - b[1]);
      const turn = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
      const half = (list) => list.reduce((h, q) => {
        while (h.length >= 2 && turn(h.at(-2), h.at(-1), q) < 0) h.pop();
        h.push(q);
        return h;
      }, []);
      return half(p).length + half(p.reverse()).length - 2;
    };
    for (const id of ['star', 'slot']) {
      await page.click(`button[data-example="${id}"]`);
      const r = await expectDrawnAsAnswered(page, seen);
      await page.check('#show-delaunay');
      const d = await until(() => page.locator('#layer-delaunay path.delaunay').getAttribute('d', { timeout: 100 }).catch(() => null), `${id}: drawn`);
      const segments = d.split('M').filter(Boolean).map((m) => m.split('L').map((q) => q.trim().split(' ').map(Number)));
      const n = r.sent.length;
      assert.equal(segments.length, 3 * n - 3 - hull(r.sent), `${id}: the edges of a triangulation of ${n} points`);
      const frame = await frameOf(page);
      const shown = r.sent.map((p) => toFrame(p, frame));
      const at = (q) => shown.findIndex((p) => close(p[0], q[0]) && close(p[1], q[1]));
      const mesh = new Set(segments.map(([a, b]) => [at(a), at(b)].sort((x, y) => x - y).join(' ')));
      const ix = r.answer.curves[0].indices;
      const missing = ix.map((a, k) => [a, ix[(k + 1) % ix.length]].sort((x, y) => x - y).join(' ')).filter((e) => !mesh.has(e));
      assert.deepEqual(missing, [], `${id}: curve edges not in the triangulation`);
      const layers = await page.evaluate(() => [...document.querySelectorAll('#canvas > g')].map((g) => g.id));
      assert.ok(layers.indexOf('layer-delaunay') < layers.indexOf('layer-curves'), 'under the curves');
      await page.uncheck('#show-delaunay');
      assert.equal(await page.locator('#layer-delaunay path').count(), 0);
    }
    // Beyond the limit the page says so rather than draw nothing silently.
    const many = Array.from({ length: 3500 }, (_, k) => [Math.cos(k * 2 * Math.PI / 3500) * 300, Math.sin(k * 2 * Math.PI / 3500) * 200]);
    await paste(page, many.map((p) => p.join(' ')).join('\n'));
    await expectDrawnAsAnswered(page, seen);
    await page.check('#show-delaunay');
    assert.match(await page.textContent('#delaunay-note'), /up to 3,000 points; these are 3,500/);
    assert.equal(await page.locator('#layer-delaunay path').count(), 0);
    await expectClean(page, seen);
    await page.close();
  });

  test('a dropped picture is shown with its sampled points and boundary', async () => {
    const { page, seen } = await open();
    await dropFile(page, { bytes: framePng(), name: 'frame.png', type: 'image/png' });
    const r = await until(async () => {
      const last = seen.exchanges.at(-1);
      if (!last?.url.includes('/v1/reconstruct/image')) return false;
      return expectDrawnAsAnswered(page, seen, { points: last.body.points });
    }, 'the picture\'s boundary');
    assert.equal(r.answer.image.width, 64);
    assert.equal(r.answer.image.height, 48);
    assert.equal(r.answer.curves.length, 2, 'the frame and its hole');
    assert.equal(r.drawn.curves.filter((c) => c.hole).length, 1);
    // The picture is painted under the points, pixel (x, y) centred on (x, y), black and white
    // where the PNG is: inside the frame's band, in its hole and outside it.
    const shade = async (p) => until(async () => {
      const [red, green, blue, alpha] = await rasterAt(page, p);
      return alpha === 255 && red === green && green === blue ? { value: red } : false;
    }, `the picture at ${p}`);
    assert.equal((await shade([17, 24])).value, 255, 'the frame\'s band is white');
    assert.equal((await shade([31.5, 23.5])).value, 0, 'its hole is black');
    assert.equal((await shade([4, 4])).value, 0, 'outside it is black');
    assert.equal((await shade([62.6, 46.6])).value, 0, 'the last pixel is painted');
    // Over the picture each curve has a white casing: the line stands out on black and on white.
    const casing = await page.locator('#layer-curves .casing').evaluateAll((els) => els.map((e) => ({
      points: e.getAttribute('points'), stroke: getComputedStyle(e).stroke, width: parseFloat(getComputedStyle(e).strokeWidth),
    })));
    const lines = await page.locator('#layer-curves [data-curve]').evaluateAll((els) => els.map((e) => ({
      points: e.getAttribute('points'), stroke: getComputedStyle(e).stroke, width: parseFloat(getComputedStyle(e).strokeWidth),
    })));
    assert.deepEqual(casing.map((c) => c.points), lines.map((l) => l.points), 'one casing under each curve');
    assert.ok(casing.every((c, k) => c.stroke === 'rgb(255, 255, 255)' && c.width > lines[k].width + 2), JSON.stringify(casing[0]));
    // The boundary lies on the frame's edges (pixels 12..51 x 8..39, hole 24..39 x 18..29).
    const xs = r.answer.curves.flatMap((c) => c.indices.map((i) => r.sent[i][0]));
    assert.ok(Math.min(...xs) > 10 && Math.max(...xs) < 54, `x from ${Math.min(...xs)} to ${Math.max(...xs)}`);
    assert.equal(await page.inputValue('#mode'), 'components');
    assert.equal((await numbers(page)).points, String(r.answer.points.length));
    assert.ok(await page.locator('#empty-state').isHidden());
    // The stages of a picture: asked for with stages=true, drawn over the sampled points.
    const lastImage = () => seen.exchanges.filter((e) => e.url.includes('/v1/reconstruct/image')).at(-1);
    await page.check('#show-stage-bc0');
    const staged = await until(async () => {
      const last = lastImage();
      if (!last || last.status !== 200 || new URL(last.url).searchParams.get('stages') !== 'true') return false;
      const d = await page.locator('path.stage-bc0').getAttribute('d', { timeout: 100 }).catch(() => null);
      return d ? { d, expected: last.body.stages.boundary_complex } : false;
    }, 'the picture\'s BC0 drawn');
    assert.ok(staged.expected.length > 0);
    assert.equal((staged.d.match(/M/g) ?? []).length, staged.expected.length, 'one segment per BC0 edge');
    await page.uncheck('#show-stage-bc0');
    await page.screenshot({ path: path.join(OUT, 'picture.png') });
    await expectClean(page, seen);
    await page.close();
  });

  test('a picture sampled as edges is connected in curves mode, silhouettes in components', async () => {
    const { page, seen } = await open();
    await page.selectOption('#image-method', 'edges');
    await dropFile(page, { bytes: framePng(), name: 'frame.png', type: 'image/png' });
    const lastImage = () => seen.exchanges.filter((e) => e.url.includes('/v1/reconstruct/image')).at(-1);
    const r = await until(async () => {
      const last = lastImage();
      if (!last || last.status !== 200) return false;
      return expectDrawnAsAnswered(page, seen, { points: last.body.points });
    }, 'the edge map\'s curves');
    assert.equal(new URL(lastImage().url).searchParams.get('mode'), 'curves', 'the mode is sent');
    assert.equal(await page.inputValue('#mode'), 'curves');
    assert.equal(r.answer.mode, 'curves');
    const strokeCount = r.answer.curves.filter((c) => !c.closed).length;
    const n = await numbers(page);
    assert.deepEqual([n.curves, n.closed, n.open], [r.answer.curves.length, r.answer.curves.length - strokeCount, strokeCount].map(String));

    await page.selectOption('#image-method', 'silhouette');
    await until(() => new URL(lastImage()?.url).searchParams.get('mode') === 'components', 'silhouette asked in components mode');
    assert.equal(await page.inputValue('#mode'), 'components');
    await expectClean(page, seen);
    await page.close();
  });

  test('errors from the server are shown in words, with their code', async () => {
    const { page, seen } = await open();
    await dropFile(page, { bytes: new TextEncoder().encode('this is not a picture'), name: 'fake.png', type: 'image/png' });
    await until(() => page.locator('#message').isVisible(), 'a message for the broken picture');
    // The page may show the message before this side has read the answer's body.
    const last = await until(() => seen.exchanges.find((e) => e.status === 400), 'the 400 answer');
    assert.equal(await page.locator('#message-code').textContent(), last.body.error.code);
    assert.ok((await page.locator('#message-text').textContent()).includes(last.body.error.message));

    // Three points on a line: the server's 422 collinear, in words.
    await paste(page, '0 0\n1 1\n2 2\n');
    await until(async () => (await page.locator('#message-code').textContent()) === 'collinear', 'collinear message');
    assert.ok(await page.locator('#message').isVisible());
    const collinear = await until(() => seen.exchanges.find((e) => e.status === 422), 'the 422 answer');
    assert.equal(collinear.body.error.code, 'collinear');
    assert.ok((await page.locator('#message-text').textContent()).includes(collinear.body.error.message));
    assert.equal(await page.locator('#layer-curves polygon').count(), 0);

    // A point file the page cannot read names its line, before anything is sent.
    const requests = [];
    page.on('request', (r) => requests.push(r.url()));
    await paste(page, '1 2\n3 4\nfive six seven\n');
    await until(async () => /line 3/.test(await page.locator('#message-text').textContent()), 'the bad line named');
    assert.deepEqual(requests, [], 'nothing is sent for a file that cannot be read');
    await page.click('#message-close');
    assert.ok(await page.locator('#message').isHidden());
    await page.close();
  });

  test('a server with a token: 401 shows the token field, the token makes it work', async () => {
    const guarded = await startDaemon({ args: ['--token', 'page-secret'], startTimeoutMs: START_TIMEOUT_MS });
    try {
      const { page, seen } = await open(guarded.url);
      await page.click('button[data-example="circle"]');
      await until(() => page.locator('#token-section').isVisible(), 'the token field');
      await until(() => seen.exchanges.some((e) => e.status === 401), 'the 401 answer');
      assert.equal(await page.locator('#message-code').textContent(), 'unauthorized');
      assert.match(await page.locator('#message-text').textContent(), /token/);
      assert.ok(await page.locator('#token').evaluate((el) => el === document.activeElement), 'the token field has the focus');
      await page.fill('#token', 'page-secret');
      await page.press('#token', 'Enter');
      const r = await expectDrawnAsAnswered(page, seen);
      assert.equal(r.sent.length, 36);
      assert.ok(await page.locator('#message').isHidden());
      await page.close();
    } finally {
      await guarded.stop();
    }
  });

  test('pasted and dropped point files, in both formats', async () => {
    const { page, seen } = await open();
    await paste(page, '# a square\nx y\n0 0\n10, 0\n10 10\n0 10\n5 -3\n');
    let r = await expectDrawnAsAnswered(page, seen);
    assert.deepEqual(r.sent, [[0, 0], [10, 0], [10, 10], [0, 10], [5, -3]]);
    assert.equal(r.answer.curves[0].indices.length, 5);

    const text = readFileSync(new URL('../data/example-star.txt', import.meta.url));
    await dropFile(page, { bytes: text, name: 'example-star.txt', type: 'text/plain' });
    r = await until(async () => {
      const x = await expectDrawnAsAnswered(page, seen);
      return x.sent.length === 20 ? x : false;
    }, 'the dropped star file');
    assert.equal(r.answer.curves[0].indices.length, 20);

    const json = JSON.stringify({ x: [0, 4, 4, 0], y: [0, 0, 3, 3] });
    await dropFile(page, { bytes: new TextEncoder().encode(json), name: 'box.json', type: 'application/json' });
    r = await until(async () => {
      const x = await expectDrawnAsAnswered(page, seen);
      return x.sent.length === 4 ? x : false;
    }, 'the dropped JSON file');
    assert.deepEqual(r.sent, [[0, 0], [4, 0], [4, 3], [0, 3]]);
    await expectClean(page, seen);
    await page.close();
  });

  test('copied points are the points: every digit, and a picture\'s come back right side up', async () => {
    const { page, seen } = await open();
    const exact = [[0.1234567891234, 1e-7], [10.000000000001, 0], [10, 10.5], [1 / 3, 10]];
    await paste(page, exact.map((p) => p.join(' ')).join('\n'));
    let r = await expectDrawnAsAnswered(page, seen);
    assert.deepEqual(r.sent, exact);
    await page.click('details.text-entry summary');
    await page.click('#copy-points');
    assert.deepEqual((await page.inputValue('#points-text')).split('\n').map((l) => l.split(' ').map(Number)), exact);
    await page.click('#points-form button[type=submit]');
    r = await expectDrawnAsAnswered(page, seen);
    assert.deepEqual(r.sent, exact);

    await dropFile(page, { bytes: framePng(), name: 'frame.png', type: 'image/png' });
    const sampled = await until(async () => {
      const last = seen.exchanges.at(-1);
      if (!last?.url.includes('/v1/reconstruct/image')) return false;
      await expectDrawnAsAnswered(page, seen, { points: last.body.points });
      return last.body.points;
    }, 'the picture\'s boundary');
    await page.click('#copy-points');
    const text = await page.inputValue('#points-text');
    assert.match(text, /^# pixel coordinates, y down\n/);
    await page.click('#points-form button[type=submit]');
    r = await until(async () => {
      const last = seen.exchanges.at(-1);
      if (!last?.url.endsWith('/v1/reconstruct')) return false;
      return expectDrawnAsAnswered(page, seen);
    }, 'the copied picture points');
    assert.deepEqual(r.sent, sampled);
    await expectClean(page, seen);
    await page.close();
  });

  test('a server that stops answering is shown in the header, and a message never moves the drawing', async () => {
    const { page, seen } = await open();
    await until(async () => (await page.textContent('#server-status')) === 'server ok', 'the first health check');
    const before = await page.locator('#canvas').boundingBox();
    await page.route('**/v1/reconstruct', (route) => route.abort('connectionrefused'));
    await clickPoints(page, PENTAGON);
    await until(async () => (await page.textContent('#server-status')) === 'server unreachable', 'the header saying so');
    assert.ok(await page.locator('#message').isVisible());
    assert.equal(await page.textContent('#message-code'), 'network_error');
    assert.deepEqual(await page.locator('#canvas').boundingBox(), before, 'the drawing stays where it was');
    await page.unroute('**/v1/reconstruct');
    await clickPoints(page, [[0.5, 0.5]]);
    await expectDrawnAsAnswered(page, seen);
    await until(async () => (await page.textContent('#server-status')) === 'server ok', 'the header back to ok');
    assert.ok(await page.locator('#message').isHidden());
    seen.errors.length = 0;  // the refused requests are logged by the browser
    await expectClean(page, seen);
    await page.close();
  });

  test('a picture in a format the server does not read, or a binary file, is named as such, not shown as garbage', async () => {
    const { page, seen } = await open();
    const gif = [...new TextEncoder().encode('GIF89a'), 1, 0, 1, 0, 0x80, 0, 0, 0xff, 0xff, 0xff, 0, 0, 0, 0x21, 0xf9];
    await dropFile(page, { bytes: gif, name: 'anim.gif', type: 'image/gif' });
    await until(async () => page.locator('#message').isVisible(), 'the message');
    assert.match(await page.textContent('#message-text'), /^anim\.gif is a GIF file, which is not read here: use a PNG, JPEG/);
    assert.equal(await page.textContent('#message-code'), 'unsupported_format');
    await dropFile(page, { bytes: gif, name: 'renamed.txt', type: 'text/plain' });
    await until(async () => /renamed\.txt is a GIF file/.test(await page.textContent('#message-text')), 'the renamed GIF');
    await dropFile(page, { bytes: [0x7f, 0x45, 0x4c, 0x46, 2, 1, 1, 0, 0, 0], name: 'program', type: '' });
    await until(async () => /program is neither a point file/.test(await page.textContent('#message-text')), 'the binary');
    assert.equal(seen.exchanges.length, 0, 'nothing was sent');
    await expectClean(page, seen);
    await page.close();
  });

  test('stray points left off the curve are said in words over the drawing', async () => {
    const { page, seen } = await open();
    const ring = Array.from({ length: 60 }, (_, k) => [100 * Math.cos(k * Math.PI / 30), 100 * Math.sin(k * Math.PI / 30)]);
    await paste(page, [...ring, [400, 400]].map((p) => p.join(' ')).join('\n'));
    const r = await expectDrawnAsAnswered(page, seen);
    assert.deepEqual(r.answer.outliers, [60]);
    assert.match(await page.textContent('#hint'), /^1 stray point far from every curve left off the curves$/);
    await paste(page, ring.map((p) => p.join(' ')).join('\n'));
    await expectDrawnAsAnswered(page, seen);
    await until(async () => page.locator('#hint').isHidden(), 'no hint for a clean answer');
    // A quarter of the ring without samples: the curve jumps the gap, and the page says so.
    const gapped = ring.filter((_, k) => k < 45);
    await paste(page, gapped.map((p) => p.join(' ')).join('\n'));
    await expectDrawnAsAnswered(page, seen);
    await until(async () => /1 edge is over 6 times the usual length/.test(await page.textContent('#hint')), 'the long edge said');
    await expectClean(page, seen);
    await page.close();
  });

  test('the address holds the points and options, so that the view can be shared', async () => {
    const { page, seen } = await open();
    await page.selectOption('#mode', 'components');
    await paste(page, '0.1234567891 0\n10 0\n10 10\n0 10\n5 12.5\n');
    const r = await expectDrawnAsAnswered(page, seen);
    const shared = await until(() => /#mode=components&points=/.test(page.url()) && page.url(), 'the address written');
    const other = await open(shared);
    const again = await expectDrawnAsAnswered(other.page, other.seen);
    assert.deepEqual(again.sent, r.sent);
    assert.equal(await other.page.inputValue('#mode'), 'components');
    assert.deepEqual(again.answer.curves, r.answer.curves);
    await expectClean(other.page, other.seen);
    await other.page.close();
    // Clearing the points clears the address.
    await page.click('#clear');
    await until(async () => !page.url().includes('#'), 'the address cleared');
    await expectClean(page, seen);
    await page.close();
  });

  test('zoom with the wheel and the keys, pan with Shift+drag, the pointer\'s coordinates shown', async () => {
    const { page, seen } = await open();
    await clickPoints(page, PENTAGON);
    const before = await expectDrawnAsAnswered(page, seen);
    const viewBox = async () => (await page.getAttribute('#canvas', 'viewBox')).split(' ').map(Number);
    // The view's width in data units: fitting the points changes the display units.
    const dataWidth = async () => (await viewBox())[2] / (await frameOf(page)).scale;
    const fitted = await dataWidth();
    const box = await canvasBox(page);
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -300);
    await until(async () => (await dataWidth()) < fitted * 0.6, 'zoomed in');
    assert.match(await page.textContent('#readout'), /^x -?[0-9.e+-]+, y -?[0-9.e+-]+$/);
    const zoomed = await viewBox();
    // Shift+drag pans: the view moves, no point is added or moved.
    await page.keyboard.down('Shift');
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 80, box.y + box.height / 2, { steps: 4 });
    await page.mouse.up();
    await page.keyboard.up('Shift');
    const panned = await viewBox();
    assert.ok(panned[0] < zoomed[0] && close(panned[2], zoomed[2]), `${panned} after ${zoomed}`);
    assert.equal((await drawing(page)).points.length, 5);
    // The keys: minus zooms out, 0 fits the points again.
    await page.focus('#canvas');
    await page.keyboard.press('-');
    assert.ok((await viewBox())[2] > panned[2]);
    await page.keyboard.press('0');
    const refit = await viewBox();
    const inside = (await drawing(page)).points.every(([x, y]) =>
      x >= refit[0] && x <= refit[0] + refit[2] && y >= refit[1] && y <= refit[1] + refit[3]);
    assert.ok(inside, `every point within ${refit}`);
    assert.ok((await dataWidth()) < fitted, 'fitted to the points, closer than the empty page\'s view');
    // A click after zooming adds the point where it was clicked.
    await page.mouse.wheel(0, -300);
    await clickPoints(page, [[0.5, 0.5]]);
    const after = await expectDrawnAsAnswered(page, seen);
    assert.equal(after.sent.length, 6);
    assert.deepEqual(after.sent.slice(0, 5), before.sent);
    await expectClean(page, seen);
    await page.close();
  });

  test('points are drawn under the curve, and small and grey where they are packed too tight to see it', async () => {
    const { page, seen } = await open();
    // The canvas of the points comes first and neither is stacked above the other: the SVG of the
    // curves is painted over it, and takes the pointer.
    const order = await page.evaluate(() => {
      const raster = document.getElementById('raster');
      const svg = document.getElementById('canvas');
      return {
        before: Boolean(raster.compareDocumentPosition(svg) & Node.DOCUMENT_POSITION_FOLLOWING),
        z: [getComputedStyle(raster).zIndex, getComputedStyle(svg).zIndex],
        pointer: getComputedStyle(raster).pointerEvents,
      };
    });
    assert.deepEqual(order, { before: true, z: ['auto', 'auto'], pointer: 'none' });
    await clickPoints(page, PENTAGON);
    const r = await expectDrawnAsAnswered(page, seen);
    assert.ok(!(await page.getAttribute('#raster', 'class') ?? '').includes('dense'));
    assert.deepEqual((await rasterAt(page, r.sent[0])).slice(0, 3), [0x11, 0x18, 0x27], 'a point in ink');
    const dense = Array.from({ length: 3000 }, (_, k) => [Math.cos(k * 2 * Math.PI / 3000), Math.sin(k * 2 * Math.PI / 3000)]);
    await paste(page, dense.map((p) => p.join(' ')).join('\n'));
    await until(async () => (await page.getAttribute('#raster', 'class')) === 'dense', 'the dense points greyed');
    await expectDrawnAsAnswered(page, seen);
    const grey = await rasterAt(page, dense[0]);
    assert.deepEqual(grey.slice(0, 3), [0x6b, 0x72, 0x80], `a packed point in grey: ${grey}`);
    await expectClean(page, seen);
    await page.close();
  });

  test('coordinates near the largest double are drawn, and a refused set says why, without console errors', async () => {
    const { page, seen } = await open();
    const ring = (r) => Array.from({ length: 8 }, (_, k) => [r * Math.cos(k * Math.PI / 4), r * Math.sin(k * Math.PI / 4)]);
    const inView = async () => {
      const box = (await page.getAttribute('#canvas', 'viewBox')).split(' ').map(Number);
      const d = await drawing(page);
      return box.every(Number.isFinite) && d.points.length === 8 && d.points.every(([x, y]) =>
        x > box[0] && x < box[0] + box[2] && y > box[1] && y < box[1] + box[3]);
    };
    await paste(page, ring(1e300).map((p) => p.join(' ')).join('\n'));
    const r = await expectDrawnAsAnswered(page, seen);
    assert.equal(r.answer.curves[0].indices.length, 8);
    assert.ok(await inView(), 'the points are drawn in the view');
    assert.ok(r.drawn.curves[0].vertices.flat().every((v) => Math.abs(v) < 1000), 'the curve in display units');
    // 1e308 apart: the boundary's length is no double; the points are still drawn, the reason said.
    await paste(page, ring(1e308).map((p) => p.join(' ')).join('\n'));
    await until(async () => (await page.textContent('#message-code')) === 'out_of_range', 'the refusal in words');
    assert.match(await page.textContent('#message-text'), /largest double/);
    assert.ok(await inView(), 'the refused points are drawn in the view');
    await page.mouse.move(640, 400);
    await page.mouse.wheel(0, 300);
    assert.match(await page.textContent('#readout'), /^x -?[0-9.]+e\+30[0-8], y -?[0-9.]+e\+30[0-8]$/);
    // The browser logs the refused request itself; nothing else may be logged.
    seen.errors = seen.errors.filter((e) => !/status of 422/.test(e));
    await expectClean(page, seen);
    await page.close();
  });

  test('zoomed in a billion times, a click still adds the point where it is clicked', async () => {
    const { page, seen } = await open();
    await paste(page, '0 0\n1000 0\n1000 1000\n0 1000\n');
    await expectDrawnAsAnswered(page, seen);
    const box = await canvasBox(page);
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    for (let k = 0; k < 22; ++k) await page.mouse.wheel(0, -300);
    const width = async () => (await page.getAttribute('#canvas', 'viewBox')).split(' ').map(Number)[2] / (await frameOf(page)).scale;
    await until(async () => (await width()) < 1e-6, 'zoomed in past a millionth of a unit');
    const [clicked] = await clickPoints(page, [[0.3, 0.7]]);
    const r = await until(async () => {
      const x = await expectDrawnAsAnswered(page, seen);
      return x.sent.length === 5 ? x : false;
    }, 'the fifth point');
    const [sx, sy] = await screenOf(page, await displayOf(page, r.sent[4]));
    // The view is a few millionths of a unit across, near 500: float32 steps by 3e-5 there, so a
    // click measured in float32 would land tens of thousands of pixels away.
    assert.ok(Math.hypot(sx - clicked[0], sy - clicked[1]) < 1.5, `drawn at ${sx},${sy}, clicked at ${clicked}`);
    assert.ok(Math.abs(r.sent[4][0] - 500) < 5 && Math.abs(r.sent[4][1] - 500) < 5, `${r.sent[4]}`);
    await expectClean(page, seen);
    await page.close();
  });

  test('a large point set is drawn while the server works on it', async () => {
    const { page, seen } = await open();
    let answer;
    const held = new Promise((resolve) => { answer = resolve; });
    await page.route((url) => url.pathname === '/v1/reconstruct', async (route) => {
      await held;
      await route.continue();
    });
    const ring = Array.from({ length: 6000 }, (_, k) => [Math.cos(k * 2 * Math.PI / 6000) * 500, Math.sin(k * 2 * Math.PI / 6000) * 500]);
    await paste(page, ring.map((p) => p.join(' ')).join('\n'));
    await until(async () => (await drawing(page)).points.length === 6000, 'the points drawn before the answer');
    assert.ok(await page.locator('#busy').isVisible(), 'the answer is still awaited');
    assert.equal((await drawing(page)).curves.length, 0);
    answer();
    const r = await expectDrawnAsAnswered(page, seen);
    assert.equal(r.sent.length, 6000);
    await expectClean(page, seen);
    await page.close();
  });

  test('the keyboard alone adds and removes points', async () => {
    const { page, seen } = await open();
    await page.focus('#canvas');
    await page.keyboard.press('Enter');
    await page.keyboard.press('Shift+ArrowRight');
    await page.keyboard.press('Shift+ArrowRight');
    await page.keyboard.press('Enter');
    await page.keyboard.press('Shift+ArrowDown');
    await page.keyboard.press('Shift+ArrowDown');
    await page.keyboard.press('Enter');
    await page.keyboard.press('Shift+ArrowLeft');
    await page.keyboard.press('Enter');
    let r = await expectDrawnAsAnswered(page, seen);
    assert.equal(r.sent.length, 4);
    assert.equal(r.answer.curves[0].indices.length, 4);
    await page.keyboard.press('Delete');
    r = await until(async () => {
      const x = await expectDrawnAsAnswered(page, seen);
      return x.sent.length === 3 ? x : false;
    }, 'Delete removes the point under the cross-hair');
    await expectClean(page, seen);
    await page.close();
  });

  test('downloads: JSON and GeoJSON of the answer, and an SVG picture', async () => {
    const { page, seen } = await open();
    await page.click('button[data-example="hole"]');
    const r = await expectDrawnAsAnswered(page, seen);

    const json = await download(page, '#download-json');
    assert.equal(json.name, 'connect2d.json');
    const doc = JSON.parse(json.text);
    assert.deepEqual(doc.curves, r.answer.curves);
    assert.deepEqual(doc.points, r.sent);

    const geo = await download(page, '#download-geojson');
    assert.equal(geo.name, 'connect2d.geojson');
    const fc = JSON.parse(geo.text);
    assert.equal(fc.type, 'FeatureCollection');
    // The same document the server gives for format=geojson.
    const answer = await fetch(`${env.daemon.url}/v1/reconstruct?format=geojson`, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ points: r.sent, options: { mode: 'components' } }),
    });
    assert.equal(answer.status, 200);
    assert.deepEqual(fc, await answer.json());
    assert.ok(fc.features.some((f) => f.geometry.type === 'Polygon'));

    const svg = await download(page, '#download-svg');
    assert.equal(svg.name, 'connect2d.svg');
    assert.match(svg.text, /^<svg xmlns="http:\/\/www.w3.org\/2000\/svg"/);
    assert.equal((svg.text.match(/<polygon /g) ?? []).length, 2);
    assert.equal((svg.text.match(/<circle class="point"/g) ?? []).length, 72);
    assert.ok(await svgParses(page, svg.text), 'the SVG parses');
    await expectClean(page, seen);
    await page.close();
  });

  test('screenshot of the page with an example and BC0', async () => {
    const { page, seen } = await open();
    await page.click('button[data-example="spiral"]');
    await page.check('#show-stage-bc0');
    await until(async () => (await page.locator('path.stage-bc0').count()) === 1, 'BC0 drawn');
    await expectDrawnAsAnswered(page, seen);
    const file = path.join(OUT, 'page.png');
    await page.screenshot({ path: file, fullPage: true });
    assert.ok(readFileSync(file).length > 10000);
    console.log(`screenshot: ${file}`);
    await page.close();
  });
});
