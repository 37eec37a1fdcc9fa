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
