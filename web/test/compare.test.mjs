import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { toleranceFor, matchByRank, compareColumn, compareEntry, summarize } from '../js/compare.js';

const ref = JSON.parse(readFileSync(new URL('../../docs/reference/paper-values.json', import.meta.url)));
const t4 = ref.table4_natural_frequencies_hz;

test('tolerances are the tests\' and docs/validation.md\'s', () => {
  assert.deepEqual(toleranceFor(4, 'actual', 1, 0), { type: 'abs', value: 0.001, text: '|f| < 0.001 Hz' });
  assert.equal(toleranceFor(4, 'actual', 2, 0.0266).value, 3);
  assert.equal(toleranceFor(4, 'massless_cable', 3, 0.0333).value, 3);
  assert.equal(toleranceFor(4, 'actual', 4, 0.275).value, 1);
  assert.equal(toleranceFor(4, 'actual', 12, 11.99).value, 1.5);
  assert.equal(toleranceFor(4, 'actual', 16, 23.99).value, 1.5);
  assert.equal(toleranceFor(4, 'zero_gravity', 6, 0.956).value, 0.5);
  assert.equal(toleranceFor(4, 'rigid_antenna', 7, 1.02).value, 1);
  assert.equal(toleranceFor(4, 'actual', 8, 2.87).value, 1);
  assert.equal(toleranceFor(5, 'roll_0_deg', 1, 0.903).value, 1);
});

test('zero paper entries pass when |ours| < 0.001 Hz', () => {
  assert.equal(compareEntry(4, 'zero_gravity', 15, 0, 0.0009).status, 'pass');
  assert.equal(compareEntry(4, 'zero_gravity', 15, 0, -0.0011).status, 'fail');
  assert.equal(compareEntry(4, 'actual', 1, 0, 0.0004).status, 'pass');
});

test('relative differences and limits', () => {
  const e = compareEntry(4, 'actual', 8, 2.86993771, 2.86993771 * 1.0099);
  assert.equal(e.status, 'pass');
  assert.ok(Math.abs(e.diffPct - 0.99) < 1e-9);
  assert.equal(compareEntry(4, 'actual', 8, 2.86993771, 2.86993771 * 1.011).status, 'fail');
  assert.equal(compareEntry(4, 'actual', 2, 0.026618, 0.0272).status, 'pass'); // 2.2 % < 3 %
  assert.equal(compareEntry(4, 'actual', 2, 0.026618, 0.03).status, 'fail'); // 12.7 % > 3 %
  assert.equal(compareEntry(4, 'actual', 6, 1.0, 0.985).status, 'fail'); // 1.5 % > 1 %
  assert.equal(compareEntry(4, 'actual', 6, 1.0, null).status, 'missing');
  assert.equal(compareEntry(4, 'massless_cable', 12, null, 12).status, 'none');
});

test('zero-gravity rigid-body rows 1-5 and 15 are matched by rank', () => {
  const ours = [0, 0, 0, 1e-5, 0, 0, 0.956, 1.022, 2.858, 4.122, 7.136, 11.807, 14.47, 29.38, 31.87, 35.57, 40, 41];
  const m = matchByRank(t4.zero_gravity, ours);
  assert.ok(Math.abs(m[14]) < 0.001); // row 15 takes one of the six near-zero values
  assert.equal(m[5], 0.956);
  assert.equal(m[13], 14.47);
  assert.equal(m[17], 29.38);
  assert.equal(m[11], null); // no paper entry
  const s = summarize(compareColumn(4, 'zero_gravity', t4.zero_gravity, ours));
  assert.equal(s.compared, 16);
  assert.equal(s.fail, 0);
});

test('massless cable skips the cable rows', () => {
  const ours = t4.massless_cable.filter((x) => x !== null);
  const c = compareColumn(4, 'massless_cable', t4.massless_cable, ours);
  assert.equal(c[11].status, 'none');
  assert.equal(c[13].ours, 14.5271319);
  assert.equal(summarize(c).pass, 16);
});

test('an engine with fewer modes leaves the rest missing', () => {
  const c = compareColumn(4, 'actual', t4.actual, t4.actual.slice(0, 5));
  assert.equal(summarize(c).missing, 15);
});

test('stabilityVerdict flags the paper disagreements of the issue (z_B2 -46..34, z_B1 stable at 0)', async () => {
  const { stabilityVerdict } = await import('../js/compare.js');
  const paper = { zB1: 0.490662, zB2: 0.493662, zB2_stable_roll_range_deg: [-35, 20] };
  assert.equal(stabilityVerdict(0.493662, [[-46, 34]], paper, { stepDeg: 2 }).status, 'differs');
  assert.equal(stabilityVerdict(0.493662, [[-36, 21]], paper, { stepDeg: 2 }).status, 'agrees');
  assert.equal(stabilityVerdict(0.493662, [[10, 30]], paper).status, 'differs');
  assert.equal(stabilityVerdict(0.490662, [[-20, 5]], paper).status, 'differs');
  assert.equal(stabilityVerdict(0.490662, [[10, 40]], paper).status, 'agrees');
  assert.equal(stabilityVerdict(0.490662, [[-20, 0]], paper).status, 'differs', 'stable at 0 deg, if only at the edge');
  assert.match(stabilityVerdict(0.490662, [[-20, 0]], paper).note, /edge/);
  assert.equal(stabilityVerdict(0.6, [[-20, 0]], paper).status, 'none');
});

test('Table 4 pairs by shape: paper row 11 (appendage) with our appendage mode 13, rows 12-13 with our cable modes 11-12', async () => {
  const { matchByFamily, paperFamilies } = await import('../js/compare.js');
  const fams = paperFamilies(t4.actual, t4.massless_cable);
  assert.deepEqual([fams[0], fams[10], fams[11], fams[12], fams[14], fams[15], fams[16]],
    ['rigid', 'structure', 'cable-string', 'cable-string', 'structure', 'cable-string', 'cable-string']);
  // The engine's actual case (frequencies from docs/validation.md; families from the modes result).
  const f = [0, 0.0267, 0.0333, 0.2737, 0.2737, 1.0186, 1.0893, 2.883, 4.1408, 7.2096, 11.8476, 11.8490, 11.8802, 14.5149,
    17.8863, 23.6954, 23.6954, 29.4127, 31.9310, 35.5064];
  const cable = new Set([11, 12, 16, 17]);
  const modes = f.map((x, k) => ({ index: k + 1, frequency_hz: x, family: k === 0 ? 'rigid' : cable.has(k + 1) ? 'cable-string' : 'structure' }));
  const m = matchByFamily(t4.actual, t4.massless_cable, modes);
  assert.equal(m[10].mode, 13);
  assert.equal(m[11].mode, 11);
  assert.equal(m[12].mode, 12);
  assert.equal(m[13].mode, 14);
  assert.equal(m[15].mode, 16);
  const c = compareColumn(4, 'actual', t4.actual, f, { modes, massless: t4.massless_cable });
  assert.equal(c[10].oursMode, 13);
  assert.ok(Math.abs(c[10].diffPct) < 0.1, 'row 11 against the appendage mode: -0.07 %');
  assert.equal(summarize(c).fail, 0);
  // By rank, row 11 would take the cable mode.
  assert.equal(compareColumn(4, 'actual', t4.actual, f)[10].ours, 11.8476);
  // Without families (an older result) the rank pairing is kept.
  assert.equal(compareColumn(4, 'actual', t4.actual, f, { modes: f.map((x) => ({ frequency_hz: x })), massless: t4.massless_cable })[10].ours, 11.8476);
});
