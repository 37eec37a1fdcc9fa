import { test } from 'node:test';
import assert from 'node:assert/strict';
import { classifyMode, peakTranslation } from '../js/modeshape.js';

// joint 0 - base 1 (rigid), mast 1-2-3 down z, cable 4-0
const model = {
  nodes: [[0, 0, 0.5], [0, 0, -0.4], [0, 0, -5.4], [0, 0, -10.4], [0, 0, 11.5]],
  elements: [[0, 1], [1, 2], [2, 3], [4, 0]],
  element_groups: ['rigid', 'mast', 'mast', 'cable'],
  node_tags: { joint: 0, mast_base: 1, mast_tip: 3, anchor: 4 },
};
const rigidYaw = model.nodes.map((p, i) => (i === 4 ? [0, 0, 0, 0, 0, 0] : [0, 0, 0, 0, 0, 1]));

test('rigid yaw about z', () => {
  assert.equal(classifyMode(model, rigidYaw, 0).text, 'yaw rigid-body');
});

test('pendulum x: whole structure translating', () => {
  const s = model.nodes.map((p, i) => (i === 4 ? [0, 0, 0, 0, 0, 0] : [1, 0, 0, 0, 0, 0]));
  assert.equal(classifyMode(model, s, 0.275).text, 'pendulum x');
});

test('appendage bending in the x_O z_O plane, with ordinals', () => {
  const s = [[0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0.3, 0, 0, 0, 0, 0], [1, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]];
  const counts = {};
  assert.equal(classifyMode(model, s, 1.02, counts).text, 'first appendage bending, x_O z_O plane');
  const t = s.map((r) => [r[1], r[0], 0, 0, 0, 0]);
  assert.equal(classifyMode(model, t, 1.09, counts).text, 'second appendage bending, y_O z_O plane');
});

test('cable bending', () => {
  const s = [[0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0]];
  assert.match(classifyMode(model, s, 12).text, /cable bending, y/);
});

test('peak translation', () => {
  assert.equal(peakTranslation([[3, 4, 0, 9, 9, 9], [0, 0, 1, 0, 0, 0]]), 5);
});

import { elementPoints } from '../js/modeshape.js';

test('element interpolation reproduces a rigid rotation exactly', () => {
  // rotation 0.01 rad about y at node a (origin): u = r x p
  const r = [0, 0.01, 0];
  const pa = [0, 0, 0], pb = [0, 0, -10];
  const ua = [0, 0, 0, ...r];
  const ub = [r[1] * pb[2] - r[2] * pb[1], r[2] * pb[0] - r[0] * pb[2], r[0] * pb[1] - r[1] * pb[0], ...r];
  const pts = elementPoints(pa, pb, ua, ub, 1, 4);
  pts.forEach((p, k) => {
    const z = (-10 * k) / 4;
    assert.ok(Math.abs(p[0] - 0.01 * z) < 1e-12, `x at ${k}: ${p[0]}`);
    assert.ok(Math.abs(p[2] - z) < 1e-12);
  });
});

test('element interpolation: cantilever tip load shape is a cubic through the ends', () => {
  const pts = elementPoints([0, 0, 0], [1, 0, 0], [0, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 1.5], 1, 2);
  assert.deepEqual(pts[0], [0, 0, 0]);
  assert.ok(Math.abs(pts[2][1] - 1) < 1e-12);
  assert.ok(Math.abs(pts[1][1] - (0.5 + 1.5 * -0.125)) < 1e-12); // n3(0.5)=0.5, n4(0.5)=-0.125
});
