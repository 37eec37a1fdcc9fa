import { test } from 'node:test';
import assert from 'node:assert/strict';
import { resultToCsv } from '../js/csv.js';

test('modes result as one row per mode', () => {
  const csv = resultToCsv('modes', { frequencies_hz: [0, 1.5], modes: [{ index: 1, frequency_hz: 0, eigenvalue: 0, stable: true, description: 'yaw rigid-body' }, { index: 2, frequency_hz: 1.5, eigenvalue: 88.8, stable: true, description: 'bending, "x"' }] });
  const lines = csv.trim().split('\n');
  assert.equal(lines[0], 'mode,frequency_hz,eigenvalue_rad2_per_s2,stable,description');
  assert.equal(lines[2], '2,1.5,88.8,true,"bending, ""x"""');
});

test('stability result as one row per roll angle', () => {
  const csv = resultToCsv('stability', { roll_deg: [-1, 0], eigenvalues: [[0, -0.1, 2], [0, 0.1, 2]], bending_hz: [[0.9, 0.92], [0.91, 0.93]], stable: [false, true] });
  const lines = csv.trim().split('\n');
  assert.equal(lines[0], 'roll_deg,eigenvalue_1_rad2_per_s2,eigenvalue_2_rad2_per_s2,eigenvalue_3_rad2_per_s2,bending_1_hz,bending_2_hz,stable');
  assert.equal(lines[1], '-1,0,-0.1,2,0.9,0.92,false');
});

test('other results flatten to path,value', () => {
  const csv = resultToCsv('selftest', { steps: 3, nested: { a: [1, 2] } });
  assert.equal(csv, 'path,value\nsteps,3\nnested.a[0],1\nnested.a[1],2\n');
});

test('CSV metadata: commented lines first, then one header', async () => {
  const { resultToCsv: toCsv, stabilitySweepsCsv, metaLines } = await import('../js/csv.js');
  const csv = toCsv('stability', { roll_deg: [0], eigenvalues: [[1]], bending_hz: [[0.9]], stable: [true] }, { job_id: 'abc', spec: { kind: 'stability', params: { joint_z: 0.5 } }, scole_version: '1.2' });
  const lines = csv.trim().split('\n');
  assert.equal(lines[0], '# kind: stability');
  assert.ok(lines.includes('# job_id: abc'));
  assert.ok(lines.includes('# spec: {"kind":"stability","params":{"joint_z":0.5}}'));
  assert.equal(lines.filter((l) => !l.startsWith('#'))[0], 'roll_deg,eigenvalue_1_rad2_per_s2,bending_1_hz,stable');
  assert.equal(metaLines({ a: 'x\ny' }), '# a: x y\n');
  const multi = stabilitySweepsCsv([
    { joint_z: 0.49, job_id: 'j1', result: { roll_deg: [0, 1], eigenvalues: [[1, 2], [1, 2]], bending_hz: [[0.9], [0.9]], stable: [true, true] } },
    { joint_z: 0.5, job_id: 'j2', result: { roll_deg: [0], eigenvalues: [[3]], bending_hz: [[0.8]], stable: [false] } },
  ]).trim().split('\n');
  const data = multi.filter((l) => !l.startsWith('#'));
  assert.equal(data.filter((l) => l.startsWith('joint_z_ft')).length, 1, 'one header');
  assert.equal(data[0], 'joint_z_ft,roll_deg,eigenvalue_1_rad2_per_s2,eigenvalue_2_rad2_per_s2,bending_1_hz,stable');
  assert.equal(data[3], '0.5,0,3,,0.8,false');
  assert.ok(multi.some((l) => l.includes('0.49 ft: j1')));
});

test('study result: one row per case, inputs then outputs; seed and cases in the metadata', async () => {
  const { studyCsv } = await import('../js/csv.js');
  const result = {
    study: { mode: 'monte_carlo', base_kind: 'modes', cases: 2, seed: 7, inputs: ['model.overrides.gravity'], outputs: ['frequencies_hz[0]'] },
    rows: [
      { case: 0, inputs: { 'model.overrides.gravity': 32.1 }, outputs: { 'frequencies_hz[0]': 0.5 }, status: 'succeeded', job: 'a' },
      { case: 1, inputs: { 'model.overrides.gravity': 33 }, outputs: { 'frequencies_hz[0]': null }, status: 'failed', job: 'b', error: { code: 'invalid_field', message: 'x, y' } },
    ],
  };
  const text = studyCsv(result, { job_id: 'j' });
  const lines = text.trim().split('\n');
  assert.ok(lines.includes('# seed: 7') && lines.includes('# cases: 2') && lines.includes('# job_id: j'));
  const data = lines.filter((l) => !l.startsWith('#'));
  assert.equal(data[0], 'case,model.overrides.gravity,frequencies_hz[0],status,job,error_code,error_message');
  assert.equal(data[1], '0,32.1,0.5,succeeded,a,,');
  assert.equal(data[2], '1,33,,failed,b,invalid_field,"x, y"');
  assert.equal(resultToCsv('study', result).split('\n')[0], data[0]);
});
