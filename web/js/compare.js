// Paper-vs-engine comparison for Tables 4 and 5 (pure: no DOM, unit-tested in web/test/).
//
// Tolerances: the ones the engine's tests assert and docs/validation.md states, so the
// dashboard's highlighting and the validation report agree. Table 4: modes 2-3 (the suspended
// rotations) of the actual and massless-cable columns 3 %; the cable-string modes 12, 13, 16,
// 17 1.5 %; the zero-gravity column 0.5 %; every other entry (and Table 5) 1 %.
// A paper entry of 0.0 Hz passes when |ours| < 0.001 Hz.

export const ZERO_ABS_HZ = 0.001;

export const TABLE4_COLUMNS = [
  { key: 'actual', label: 'Actual', group: 'Equilibrium position', spec: { case: 'actual' } },
  { key: 'massless_cable', label: 'Massless cable', group: 'Equilibrium position', spec: { case: 'massless-cable' } },
  { key: 'zero_gravity', label: 'Actual', group: 'Zero gravity (space)', spec: { case: 'zero-gravity' } },
  { key: 'rigid_antenna', label: 'Rigid antenna', group: 'Zero gravity (space)', spec: { case: 'rigid-antenna' } },
];

export const TABLE5_COLUMNS = [
  { key: 'roll_0_deg', label: '0 deg', group: 'Roll angle', spec: { case: 'cantilever', roll_deg: 0 } },
  { key: 'roll_180_deg', label: '180 deg', group: 'Roll angle', spec: { case: 'cantilever', roll_deg: 180 } },
];

// Tolerance rule for one entry: {type:'abs'|'rel', value, text}
export function toleranceFor(table, column, mode, paperValue) {
  if (paperValue === 0) return { type: 'abs', value: ZERO_ABS_HZ, text: '|f| < 0.001 Hz' };
  const rel = (v) => ({ type: 'rel', value: v, text: `${v}%` });
  if (table !== 4) return rel(1);
  if (column === 'zero_gravity') return rel(0.5);
  if ((column === 'actual' || column === 'massless_cable') && mode <= 3) return rel(3);
  if ([12, 13, 16, 17].includes(mode)) return rel(1.5);
  return rel(1);
}

// Pairs the engine's ascending frequencies with the paper's non-null entries by rank,
// then puts them back in the paper's rows. (The paper lists the zero-gravity rigid-body
// modes as rows 1-5 and 15, and leaves cable rows empty for the massless cable.)
export function matchByRank(paper, ours) {
  const rows = paper.map((v, i) => ({ v, i })).filter((r) => r.v !== null && r.v !== undefined);
  rows.sort((a, b) => a.v - b.v || a.i - b.i);
  const out = paper.map(() => null);
  const sorted = (ours || []).filter((f) => typeof f === 'number' && Number.isFinite(f)).slice().sort((a, b) => a - b);
  rows.forEach((r, k) => {
    out[r.i] = k < sorted.length ? sorted[k] : null;
  });
  return out;
}

// Table 4's pairing by shape, not by position (docs/validation.md states the rule): a paper
// row's family is 'rigid' (0 Hz), 'cable-string' (a row the massless-cable column leaves empty:
// 12, 13, 16, 17) or 'structure'; each engine mode carries its family in the modes result
// (`family`, from its kinetic-energy split `energy_share`). The k-th paper row of a family is
// paired with the engine's k-th mode of that family (ascending frequency).
export function paperFamilies(paper, massless) {
  return paper.map((v, i) => {
    if (v === null || v === undefined) return null;
    if (v === 0) return 'rigid';
    return massless && (massless[i] === null || massless[i] === undefined) ? 'cable-string' : 'structure';
  });
}

// -> per paper row {ours, mode (1-based engine mode), family} or null.
export function matchByFamily(paper, massless, modes) {
  const fams = paperFamilies(paper, massless);
  const next = {};
  const list = (modes || []).filter((m) => m && typeof m.frequency_hz === 'number' && Number.isFinite(m.frequency_hz));
  return fams.map((f) => {
    if (f === null) return null;
    let k = next[f] || 0;
    while (k < list.length && list[k].family !== f) k += 1;
    next[f] = k + 1;
    return k < list.length ? { ours: list[k].frequency_hz, mode: list[k].index ?? k + 1, family: f } : null;
  });
}

// One compared entry: {paper, ours, diffPct, absDiff, tol, status:'pass'|'fail'|'missing'|'none'}
export function compareEntry(table, column, mode, paper, ours) {
  if (paper === null || paper === undefined) return { paper: null, ours, status: 'none' };
  const tol = toleranceFor(table, column, mode, paper);
  if (ours === null || ours === undefined) return { paper, ours: null, tol, status: 'missing' };
  const absDiff = ours - paper;
  const diffPct = paper !== 0 ? (100 * absDiff) / paper : null;
  const ok = tol.type === 'abs' ? Math.abs(paper === 0 ? ours : absDiff) < tol.value : Math.abs(diffPct) <= tol.value;
  return { paper, ours, absDiff, diffPct, tol, status: ok ? 'pass' : 'fail' };
}

// oursFrequencies: ascending frequencies, paired by rank (Table 5); or, for Table 4, pass
// { modes, massless } (the modes result's `modes` with their `family`, and the paper's
// massless-cable column) to pair by shape. Entries paired by shape carry `oursMode`.
export function compareColumn(table, column, paper, oursFrequencies, byShape = null) {
  if (byShape && Array.isArray(byShape.modes) && byShape.modes.every((m) => typeof m.family === 'string')) {
    const matched = matchByFamily(paper, byShape.massless, byShape.modes);
    return paper.map((p, i) => {
      const e = compareEntry(table, column, i + 1, p, matched[i] ? matched[i].ours : null);
      if (matched[i]) {
        e.oursMode = matched[i].mode;
        e.family = matched[i].family;
      }
      return e;
    });
  }
  const matched = matchByRank(paper, oursFrequencies);
  return paper.map((p, i) => compareEntry(table, column, i + 1, p, matched[i]));
}

export function summarize(entries) {
  const s = { pass: 0, fail: 0, missing: 0, compared: 0 };
  for (const e of entries) {
    if (e.status === 'pass' || e.status === 'fail') s.compared += 1;
    if (e.status in s) s[e.status] += 1;
  }
  return s;
}

// Stable roll ranges against the paper's statements (Sec. VIII, Fig. 10), flagged as the Tables
// view flags frequencies. paper: reference.stability_fig10. ranges: [[a, b], ...] in deg.
// z_B2: the range holding 0 deg vs the paper's (tolerance: the larger of the sweep step and 2 deg);
// z_B1: the paper says the first two modes are unstable at 0 deg. -> {status, paper, ours, note}
export function stabilityVerdict(z, ranges, paper, { stepDeg = 1, eps = 1e-9 } = {}) {
  const tol = Math.max(stepDeg, 2);
  const holds0 = (ranges || []).find(([a, b]) => a <= 0 && b >= 0) || null;
  if (paper && Number.isFinite(paper.zB2) && Math.abs(z - paper.zB2) < eps && Array.isArray(paper.zB2_stable_roll_range_deg)) {
    const [pa, pb] = paper.zB2_stable_roll_range_deg;
    const text = `stable from ${pa}° to ${pb}°`;
    if (!holds0) return { status: 'differs', paper: text, note: 'not stable at 0° here' };
    const [a, b] = holds0;
    const ok = Math.abs(a - pa) <= tol && Math.abs(b - pb) <= tol;
    return { status: ok ? 'agrees' : 'differs', paper: text, note: ok ? `within ${tol}°` : `ends differ by ${Math.round(a - pa)}° and ${Math.round(b - pb)}° (tolerance ${tol}°)` };
  }
  if (paper && Number.isFinite(paper.zB1) && Math.abs(z - paper.zB1) < eps) {
    const text = 'first two modes unstable at 0°';
    const edge = holds0 && (Math.abs(holds0[0]) < eps || Math.abs(holds0[1]) < eps);
    return { status: holds0 ? 'differs' : 'agrees', paper: text, note: holds0 ? (edge ? 'stable at 0° here (the edge of its stable range)' : 'stable at 0° here') : 'unstable at 0° here too' };
  }
  return { status: 'none', paper: '', note: '' };
}
