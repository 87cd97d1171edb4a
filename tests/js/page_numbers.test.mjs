// The numbers the web page draws with and takes from a click (client/web/frame.js): display units
// in float64 that stay finite and fine for any finite data, and clicked coordinates without the
// layout's arithmetic in their last digits.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { fitFrame, fromFrame, pointedAt, refitFrame, toFrame } from '../../client/web/frame.js';

test('a clicked coordinate is rounded to a hundredth of a pixel, as the shortest decimal there', () => {
  assert.equal(pointedAt(128.4999998807907, 1), 128.5);
  assert.equal(pointedAt(0.30000000000000004, 1), 0.3);
  assert.equal(pointedAt(-37.2512345, 0.5), -37.251);
  assert.equal(pointedAt(123456.789123, 10), 123456.8);
  assert.equal(pointedAt(1.2345678e300, 1e296), 1.234568e300);
  assert.ok(Object.is(pointedAt(-0.0001, 1), 0), '-0 is written as 0');
  for (let k = 0; k < 1000; ++k) {
    const v = (k * 7919.123) % 3000 - 1500;
    const d = pointedAt(v, 0.7);
    assert.ok(Math.abs(d - v) <= 0.0005, `${d} is within a thousandth of ${v}`);
    assert.ok((String(d).split('.')[1]?.length ?? 0) <= 3, `${d} is short`);
  }
});

test('the frame maps data to display units and back, y up flipped, at any magnitude', () => {
  for (const size of [1e-300, 1e-6, 1, 1e6, 1e154, 1e308]) {
    const points = [[-size, -size], [size, -size / 2], [size / 3, size]];
    for (const flipY of [true, false]) {
      const { frame, box } = fitFrame(points, flipY);
      assert.ok([box.x, box.y, box.width, box.height].every(Number.isFinite), `${size}: box ${JSON.stringify(box)}`);
      assert.ok(box.width > 1000 && box.width < 1200, `${size}: the points are about 1,000 display units across`);
      for (const p of points) {
        const d = toFrame(p, frame);
        assert.ok(d.every((v) => Math.abs(v) <= 500 * (1 + 1e-12)), `${size}: ${p} shown at ${d}`);
        const back = fromFrame(d, frame);
        assert.ok(back.every((v, i) => Math.abs(v - p[i]) <= Math.abs(p[i]) * 1e-12), `${size}: ${p} back as ${back}`);
      }
      const top = toFrame(points[2], frame)[1];
      assert.equal(top < 0, flipY, 'the highest point is drawn at the top when y is up');
    }
  }
});

test('a view zoomed far in is drawn in a frame of its own, showing the same place', () => {
  const { frame } = fitFrame([[0, 0], [1000, 1000]], true);
  const box = { x: 10, y: -20, width: 1e-3, height: 1e-3 };
  const next = refitFrame(frame, box);
  assert.ok(Math.abs(next.box.width - 1000) < 1e-9);
  const centre = fromFrame([box.x + box.width / 2, box.y + box.height / 2], frame);
  const again = fromFrame([next.box.x + next.box.width / 2, next.box.y + next.box.height / 2], next.frame);
  assert.ok(centre.every((v, i) => Math.abs(v - again[i]) < 1e-9), `${centre} and ${again}`);
});
