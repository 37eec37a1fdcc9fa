import { test } from 'node:test';
import assert from 'node:assert/strict';
import { formFromSpec, sweepValues } from '../js/views/studies.js';

// A stored study's normalized spec back into the Studies form (a reopened study shows what ran).
const base = { kind: 'stability', model: { preset: 'lab' }, params: { step_deg: 2, bending: false } };

test('an evenly spaced sweep of one parameter fills the form exactly', () => {
  const spec = { kind: 'study', params: { base, grid: { 'params.joint_z': sweepValues(0.5, 1.2, 5) }, outputs: ['stable_ranges_deg[0][1]', 'x'] } };
  const f = formFromSpec(spec);
  assert.deepEqual({ kind: f.kind, mode: f.mode, param: f.param, from: f.from, to: f.to, count: f.count, outputs: f.outputs, left: f.left },
    { kind: 'stability', mode: 'grid', param: 'joint_z', from: 0.5, to: 1.2, count: 5, outputs: 'stable_ranges_deg[0][1], x', left: undefined });
  assert.equal(f.base, base, 'the base case is kept for the next run');
});

test('an integer sweep and a float sweep with integer ends are both even', () => {
  assert.equal(formFromSpec({ params: { base, grid: { 'params.count': sweepValues(1, 10, 4, true) } } }).left, undefined);
  assert.equal(formFromSpec({ params: { base, grid: { 'params.roll_to_deg': [0, 0.5, 1] } } }).left, undefined);
});

test('what the form cannot show is said', () => {
  assert.match(formFromSpec({ params: { base, grid: { 'params.joint_z': [0.4, 0.41, 0.9] } } }).left, /not one evenly spaced sweep/);
  assert.match(formFromSpec({ params: { base, grid: { 'params.joint_z': [0.4, 0.5], 'params.step_deg': [1, 2] } } }).left, /params.step_deg: 2 values/);
  assert.match(formFromSpec({ params: { base, grid: { 'model.overrides.mast_length': [9, 10] } } }).left, /shows none of it/);
  const mc = formFromSpec({ params: { base, monte_carlo: { samples: 50, seed: 1, dispersions: { 'model.overrides.mast_length': { dist: 'uniform', rel_half_width: 0.1 } } } } });
  assert.match(mc.left, /model.overrides.mast_length \(uniform\)/);
});

test('a normal Monte Carlo dispersion of one parameter fills the form', () => {
  const f = formFromSpec({ params: { base, monte_carlo: { samples: 6, seed: 7, dispersions: { 'params.joint_z': { dist: 'normal', rel_sigma: 0.05 } } }, outputs: ['y'] } });
  assert.deepEqual({ mode: f.mode, param: f.param, samples: f.samples, seed: f.seed, sigma: f.sigma, left: f.left },
    { mode: 'mc', param: 'joint_z', samples: 6, seed: 7, sigma: 0.05, left: undefined });
});

test('a grid of text values is not a sweep the form can show, and does not break it', () => {
  const f = formFromSpec({ params: { base: { kind: 'modes' }, grid: { 'params.case': ['actual', 'zero-gravity'] }, outputs: ['frequencies_hz[0]'] } });
  assert.equal(f.param, undefined);
  assert.equal(f.outputs, 'frequencies_hz[0]');
  assert.match(f.left, /not one evenly spaced sweep/);
});

test('an absolute sigma or a mean is said to be lost, not silently replaced', () => {
  const disp = (d) => formFromSpec({ params: { base, monte_carlo: { samples: 4, seed: 3, dispersions: { 'params.joint_z': d } } } }).left;
  assert.match(disp({ dist: 'normal', sigma: 0.01, mean: 0.5 }), /sigma 0.01, mean 0.5.*changes the study/);
  assert.match(disp({ dist: 'normal', rel_sigma: 0.02, mean: 0.5 }), /mean 0.5/);
  assert.equal(disp({ dist: 'normal', rel_sigma: 0.02 }), undefined);
});
