// Job results as CSV (pure: no DOM). Known kinds (modes, stability, maneuver, maneuver-plan)
// get a tidy table; anything else a two-column path,value listing of every scalar in the result.

function cell(v) {
  if (v === null || v === undefined) return '';
  if (typeof v === 'number') return Number.isFinite(v) ? String(v) : '';
  if (typeof v === 'boolean') return v ? 'true' : 'false';
  const s = typeof v === 'string' ? v : JSON.stringify(v);
  return /[",\n\r]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

export function toCsvRows(rows) {
  return rows.map((r) => r.map(cell).join(',')).join('\n') + '\n';
}

function modesCsv(r) {
  const modes = Array.isArray(r.modes) && r.modes.length
    ? r.modes
    : (r.frequencies_hz || []).map((f, i) => ({ index: i + 1, frequency_hz: f, eigenvalue: r.eigenvalues?.[i] }));
  const rows = [['mode', 'frequency_hz', 'eigenvalue_rad2_per_s2', 'stable', 'description']];
  modes.forEach((m, i) => rows.push([m.index ?? i + 1, m.frequency_hz, m.eigenvalue, m.stable, m.description]));
  return toCsvRows(rows);
}

const widthOf = (rows) => Math.max(0, ...(rows || []).map((e) => (Array.isArray(e) ? e.length : 0)));

function stabilityRows(r, ne, nb, prefix = []) {
  const rows = [];
  for (let i = 0; i < r.roll_deg.length; i++) {
    const row = [...prefix, r.roll_deg[i]];
    for (let k = 0; k < ne; k++) row.push(r.eigenvalues?.[i]?.[k]);
    for (let k = 0; k < nb; k++) row.push(r.bending_hz?.[i]?.[k]);
    row.push(r.stable?.[i]);
    rows.push(row);
  }
  return rows;
}

function stabilityHead(ne, nb, prefix = []) {
  const head = [...prefix, 'roll_deg'];
  for (let k = 0; k < ne; k++) head.push(`eigenvalue_${k + 1}_rad2_per_s2`);
  for (let k = 0; k < nb; k++) head.push(`bending_${k + 1}_hz`);
  head.push('stable');
  return head;
}

function stabilityCsv(r) {
  const ne = widthOf(r.eigenvalues), nb = widthOf(r.bending_hz);
  return toCsvRows([stabilityHead(ne, nb), ...stabilityRows(r, ne, nb)]);
}

// Maneuver simulation: one row per output time, modal energies last.
function maneuverCsv(r) {
  const t = r.time_s;
  const xyz = (name, o) => ['x', 'y', 'z'].filter((a) => Array.isArray(o?.[a])).map((a) => [`${name}_${a}`, o[a]]);
  const nm = Math.max(0, ...(r.modal_energy || []).map((e) => (Array.isArray(e) ? e.length : 0)));
  const cols = [['theta_deg', r.theta_deg], ['energy_ft_lb', r.energy],
    ...xyz('hub_rotation_rad', r.hub_rotation_rad), ...xyz('shuttle_moment_ft_lb', r.shuttle_moment_ft_lb),
    ...xyz('maneuver_moment_ft_lb', r.maneuver_moment_ft_lb), ['modal_effort', r.modal_effort], ['R', r.R]].filter(([, v]) => Array.isArray(v));
  const head = ['time_s', ...cols.map(([n]) => n)];
  for (let k = 0; k < nm; k++) head.push(`mode_${k + 1}_energy_ft_lb`);
  const rows = [head];
  t.forEach((x, i) => rows.push([x, ...cols.map(([, v]) => v[i]), ...Array.from({ length: nm }, (_, k) => r.modal_energy?.[i]?.[k])]));
  return toCsvRows(rows);
}

// Maneuver plan: the samples; the continuous-switching samples after them when sampled.
function planCsv(r) {
  const keys = ['t_s', 'theta_deg', 'omega_deg_s', 'alpha_deg_s2', 'moment_ft_lb', 'command_ft_lb'];
  const rows = [['switching', ...keys]];
  const add = (label, s) => (s?.t_s || []).forEach((_, i) => rows.push([label, ...keys.map((k) => s[k]?.[i])]));
  add(r.continuous ? 'discrete' : 'continuous', r.samples);
  if (r.continuous) add('continuous', r.continuous.samples);
  return toCsvRows(rows);
}

function flatten(value, path, out) {
  if (Array.isArray(value)) value.forEach((v, i) => flatten(v, `${path}[${i}]`, out));
  else if (value && typeof value === 'object') for (const [k, v] of Object.entries(value)) flatten(v, path ? `${path}.${k}` : k, out);
  else out.push([path, value]);
  return out;
}

function resultBody(kind, result) {
  if (result && typeof result === 'object') {
    if ((kind === 'modes' || (!kind && result.frequencies_hz)) && (result.modes || result.frequencies_hz)) return modesCsv(result);
    if ((kind === 'stability' || (!kind && result.roll_deg)) && Array.isArray(result.roll_deg)) return stabilityCsv(result);
    if (kind === 'maneuver' && Array.isArray(result.time_s)) return maneuverCsv(result);
    if (kind === 'maneuver-plan' && Array.isArray(result.samples?.t_s)) return planCsv(result);
    if ((kind === 'study' || (!kind && result.study)) && Array.isArray(result.rows)) return studyRowsCsv(result);
  }
  return toCsvRows([['path', 'value'], ...flatten(result, '', [])]);
}

// A study's table: one row per case, the varied inputs then the collected outputs, its status
// and error (api/kinds/study.hpp).
function studyRowsCsv(r) {
  const ins = r.study?.inputs || [], outs = r.study?.outputs || [];
  const rows = [['case', ...ins, ...outs, 'status', 'job', 'error_code', 'error_message']];
  for (const row of r.rows) {
    if (!row) continue;
    rows.push([row.case, ...ins.map((p) => row.inputs?.[p]), ...outs.map((p) => row.outputs?.[p]), row.status, row.job, row.error?.code, row.error?.message]);
  }
  return toCsvRows(rows);
}

// A study result as CSV with its metadata (seed, cases, base kind) in the commented header.
export function studyCsv(result, meta = {}) {
  const st = result?.study || {};
  return metaLines({ kind: 'study', ...meta, mode: st.mode, base_kind: st.base_kind, cases: st.cases, seed: st.seed, prng: st.prng }) + studyRowsCsv(result);
}

// Commented metadata lines that start every CSV: "# key: value" (job id, kind, spec, server
// version, export time). Spreadsheet tools and pandas (comment='#') skip them.
export function metaLines(meta = {}) {
  const out = [];
  for (const [k, v] of Object.entries(meta)) {
    if (v === undefined || v === null || v === '') continue;
    const text = typeof v === 'string' ? v : JSON.stringify(v);
    out.push(`# ${k}: ${text.replace(/[\r\n]+/g, ' ')}`);
  }
  return out.length ? `${out.join('\n')}\n` : '';
}

// meta: {title, job_id, kind, spec, scole_version, exported} (any subset) -> the commented header.
export function resultToCsv(kind, result, meta = null) {
  return (meta ? metaLines({ kind, ...meta }) : '') + resultBody(kind, result);
}

// Several stability sweeps (one per joint height) as one table with one header: joint_z_ft first.
// entries: [{joint_z, result, job_id}]
export function stabilitySweepsCsv(entries, meta = {}) {
  const ne = Math.max(0, ...entries.map((e) => widthOf(e.result.eigenvalues)));
  const nb = Math.max(0, ...entries.map((e) => widthOf(e.result.bending_hz)));
  const rows = [stabilityHead(ne, nb, ['joint_z_ft'])];
  for (const e of entries) rows.push(...stabilityRows(e.result, ne, nb, [e.joint_z]));
  const ids = entries.map((e) => `${e.joint_z} ft: ${e.job_id || '?'}`).join(', ');
  return metaLines({ kind: 'stability', ...meta, jobs: ids }) + toCsvRows(rows);
}
