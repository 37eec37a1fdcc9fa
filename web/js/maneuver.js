// Maneuver helpers (pure: no DOM, no Plotly, unit-tested in web/test/): the named
// scenarios from /api/presets, the spec a form describes, and the series the Maneuver
// view plots from the "maneuver-plan" (Fig. 11) and "maneuver" (Figs. 12-16) results.

import { paramSchema, schemaDefaults, rangeProblem, choiceOptions } from './params.js';

export { schemaDefaults };

// The vibration-control laws' labels; the values (and which exist) come from the maneuver
// kind's params_schema (controlOptions).
export const CONTROL_LABELS = {
  none: 'None (no vibration control)',
  natural: 'Natural control (Eqs. 20-26)',
  'pole-placement': 'Pole placement (Eq. 29)',
  'uniform-damping': 'Uniform damping (Eq. 32)',
  decentralized: 'Decentralized collocated (Eq. 34)',
};
export const controlOptions = (schema) => choiceOptions(paramSchema(schema, 'control'), CONTROL_LABELS);

// Fig. 16's schedule as the server declares it: the defaults of the gain_schedule object.
export const gainScheduleDefaults = (schema) => schemaDefaults(paramSchema(schema, 'gain_schedule'));

const num = (x) => typeof x === 'number' && Number.isFinite(x);

// "fig12c-natural-control" -> "Fig. 12c"; "uniform-damping" -> "Uniform damping"
export function scenarioTitle(short) {
  const m = /^fig(\d+)([a-z]?)(?:-|$)/i.exec(short || '');
  if (m) return `Fig. ${m[1]}${m[2].toLowerCase()}`;
  const t = String(short || '').replace(/[-_]+/g, ' ').trim();
  return t ? t[0].toUpperCase() + t.slice(1) : '';
}

// Named scenarios of one job kind: [{name, short, title, summary, params}]. Reads the
// top-level "scenarios" list of /api/presets, else the kind's params_schema["x-scenarios"].
export function scenariosOf(presets, kind) {
  const out = [];
  const list = Array.isArray(presets?.scenarios) ? presets.scenarios : [];
  for (const s of list) {
    const k = s?.kind || s?.spec?.kind;
    if (k !== kind || !s.name) continue;
    const short = String(s.name).startsWith(`${kind}/`) ? String(s.name).slice(kind.length + 1) : String(s.name);
    out.push({ name: String(s.name), short, title: scenarioTitle(short), summary: s.summary || '', params: { ...(s.spec?.params || s.params || {}) } });
  }
  if (out.length) return out;
  const kinds = Array.isArray(presets?.kinds) ? presets.kinds : [];
  const info = kinds.find((k) => (k?.name || k?.kind) === kind);
  for (const s of info?.params_schema?.['x-scenarios'] || []) {
    if (!s?.name) continue;
    out.push({ name: `${kind}/${s.name}`, short: s.name, title: scenarioTitle(s.name), summary: s.summary || '', params: { ...(s.params || {}) } });
  }
  return out;
}

// The paper's words on a scenario (reference.maneuver.scenarios is keyed "fig12d_fig15" etc.).
export function paperNote(reference, short) {
  const notes = reference?.maneuver?.scenarios || {};
  const m = /^(fig\d+[a-z]?)/i.exec(short || '');
  if (!m) return '';
  const tag = m[1].toLowerCase();
  const key = Object.keys(notes).find((k) => k.toLowerCase().split('_').includes(tag));
  return key ? String(notes[key]) : '';
}

// The form's values -> the maneuver params. The scenario's other params (e.g. its own gain
// schedule) are kept; the form's fields win. form: {control, shape_control, gravity_correction,
// R, gain_schedule (bool), duration_s}; schema: the maneuver kind's params_schema (the default
// gain schedule).
export function simulationParams(scenarioParams = {}, form = {}, schema = null) {
  const p = { ...scenarioParams };
  if (form.control !== undefined) p.control = form.control;
  if (form.shape_control !== undefined) p.shape_control = !!form.shape_control;
  if (form.gravity_correction !== undefined) p.gravity_correction = !!form.gravity_correction;
  if (form.R !== undefined) p.R = form.R;
  if (form.duration_s !== undefined) p.duration_s = form.duration_s;
  if (form.gain_schedule !== undefined) {
    const base = scenarioParams.gain_schedule && typeof scenarioParams.gain_schedule === 'object' ? scenarioParams.gain_schedule : gainScheduleDefaults(schema);
    p.gain_schedule = form.gain_schedule ? { ...base } : null;
  }
  return p;
}

// A sentence for what is wrong with the params, or '' when the server should accept them
// (ranges from the kind's params_schema; the rules across fields are the server's too).
export function checkSimulationParams(p, schema = null) {
  const labels = { R: 'The natural-control weight R', duration_s: 'The duration (s)' };
  for (const [key, label] of Object.entries(labels)) {
    if (p[key] === undefined) continue;
    const problem = rangeProblem(paramSchema(schema, key), p[key], label);
    if (problem) return problem;
  }
  if (p.gain_schedule) {
    if ((p.control || 'none') !== 'natural') return 'The gain schedule lowers natural control\'s R: choose natural control, or turn the schedule off.';
    const R = num(p.R) ? p.R : schemaDefaults(schema).R;
    if (num(p.gain_schedule.R_to) && num(R) && p.gain_schedule.R_to > R) return `The gain schedule lowers R to ${p.gain_schedule.R_to}; R must start at least that high.`;
    if (num(p.gain_schedule.start_s) && num(p.duration_s) && p.gain_schedule.start_s >= p.duration_s) return `The gain schedule starts at ${p.gain_schedule.start_s} s, after the run ends (${p.duration_s} s).`;
  }
  return '';
}

// The plan form's fields, in the order they are checked.
export const PLAN_FIELDS = [
  { key: 'angle_deg', label: 'The maneuver angle' },
  { key: 'moment_max_ft_lb', label: 'M_max' },
  { key: 'actuator_a', label: 'The actuator pole a' },
  { key: 'actuator_b', label: 'The actuator gain b' },
  { key: 'sample_dt_s', label: 'The sampling time (0: continuous switching)' },
];

export function checkPlanParams(p, schema = null) {
  for (const { key, label } of PLAN_FIELDS) {
    const problem = rangeProblem(paramSchema(schema, key), p[key], label);
    if (problem) return problem;
  }
  return '';
}

const CONTROL_SHORT = { 'pole-placement': 'pole placement', 'uniform-damping': 'uniform damping', decentralized: 'decentralized control' };

// The form's keys: a run matches a scenario when these and the scenario's own params agree.
const FORM_KEYS = ['control', 'shape_control', 'gravity_correction', 'R', 'gain_schedule', 'duration_s'];
const same = (a, b) => JSON.stringify(a ?? null) === JSON.stringify(b ?? null) || (!a && !b);

// The named scenario a run's params are (defaults filled in), or null: the paper figure it reproduces.
export function matchScenario(scenarios, params = {}, defaults = {}) {
  const val = (o, k) => (k in o ? o[k] : defaults[k]);
  const usesR = (o) => (val(o, 'control') || 'none') === 'natural';
  return (scenarios || []).find((sc) => {
    const keys = new Set([...Object.keys(sc.params || {}), ...FORM_KEYS]);
    for (const k of keys) {
      if (k === 'R' && !usesR(params) && !usesR(sc.params || {})) continue;
      if (!same(val(sc.params || {}, k), val(params, k))) return false;
    }
    return true;
  }) || null;
}

// Short legend label of a run: "natural control + shape control", "no vibration control", ...
// R and the duration are named when they differ from `defaults` (the kind's schemaDefaults).
export function runLabel(params = {}, defaults = {}) {
  const c = params.control || 'none';
  const parts = [];
  if (c === 'none') parts.push('no vibration control');
  else if (c === 'natural') parts.push(`natural control${num(params.R) && params.R !== defaults.R ? ` R = ${params.R}` : ''}`);
  else parts.push(CONTROL_SHORT[c] || String(c).replace(/-/g, ' '));
  if (params.shape_control) parts.push('shape control');
  if (params.gravity_correction) parts.push('gravity correction');
  if (params.gain_schedule) parts.push('R scheduled');
  if (params.maneuver_actuation === 'distributed') parts.push('distributed actuation');
  if (params.actuator_realization === 'discrete') parts.push('discrete actuators');
  if (num(params.modes) && num(defaults.modes) && params.modes !== defaults.modes) parts.push(`${params.modes} modes`);
  if (params.time_varying_terms === false) parts.push('no time-varying terms');
  if (num(params.duration_s) && params.duration_s !== defaults.duration_s) parts.push(`${params.duration_s} s`);
  return parts.join(' + ');
}

// The engine's frequencies, trusted only up to modes.count.
export function modeFrequencies(result) {
  const m = result?.modes || {};
  const f = Array.isArray(m.frequencies_hz) ? m.frequencies_hz : [];
  const n = Number.isInteger(m.count) ? Math.min(m.count, f.length) : f.length;
  return f.slice(0, n);
}

export function modeCount(result) {
  const rows = result?.modal_energy || [];
  const widest = rows.reduce((n, r) => Math.max(n, Array.isArray(r) ? r.length : 0), 0);
  return Number.isInteger(result?.modes?.count) ? Math.min(result.modes.count, widest || result.modes.count) : widest;
}

// A log axis cannot show 0 or negative values: they become gaps.
export const logSafe = (ys) => ys.map((y) => (num(y) && y > 0 ? y : null));

// Energy vs time: the total, and optionally each mode's share. [{name, x, y, mode?}]
// `energy`: the vibration energy about the moving quasi-static equilibrium (values at or below
// the summary's round-off threshold are 0); `undeformed: true` gives the energy measured from the
// undeformed structure instead (no per-mode shares in the result); `spillover: true` the
// discrete-actuator runs' energy of the modes without feedback (empty for other runs).
export function energySeries(result, { perMode = false, log = false, undeformed = false, spillover = false } = {}) {
  const t = result?.time_s || [];
  const eps = result?.summary?.energy_round_off_ft_lb;
  const fix = (ys) => { const c = ys.map((y) => (num(y) ? belowRoundoff(y, eps) : null)); return log ? logSafe(c) : c; };
  if (undeformed) return [{ name: 'from undeformed', x: t, y: fix(result?.energy_from_undeformed || []) }];
  if (spillover) return Array.isArray(result?.uncontrolled_energy) ? [{ name: 'uncontrolled modes (spillover)', x: t, y: fix(result.uncontrolled_energy) }] : [];
  const out = [{ name: 'total', x: t, y: fix(result?.energy || []) }];
  if (perMode) {
    const f = modeFrequencies(result);
    const n = modeCount(result);
    for (let k = 0; k < n; k++) {
      const ys = (result.modal_energy || []).map((r) => (Array.isArray(r) ? r[k] : null));
      out.push({ name: `mode ${k + 1}${num(f[k]) ? ` (${f[k].toFixed(3)} Hz)` : ''}`, mode: k + 1, x: t, y: fix(ys) });
    }
  }
  return out;
}

// {x,y,z} time series -> [{name:'x', x: t, y}] for the components present.
export function xyzSeries(obj, t, { prefix = '' } = {}) {
  return ['x', 'y', 'z'].filter((a) => Array.isArray(obj?.[a])).map((a) => ({ name: `${prefix}${a}_O`, axis: a, x: t, y: obj[a] }));
}

// The moment the run settles on: mean of the last second of shuttle_moment x (the engine's
// summary carries the same figure as steady_shuttle_moment_x_ft_lb).
export function steadyMoment(result, seconds = 1) {
  const t = result?.time_s || [], m = result?.shuttle_moment_ft_lb?.x || [];
  if (!t.length || !m.length) return null;
  const end = t[t.length - 1];
  const ys = m.filter((_, i) => t[i] >= end - seconds - 1e-9 && num(m[i]));
  return ys.length ? ys.reduce((a, b) => a + b, 0) / ys.length : null;
}

// Fig. 11: the three phase portraits and the moment history, discrete switching (the
// result's samples) and continuous switching (result.continuous, only when sampled).
export const PHASE_PLOTS = [
  { id: 'a', title: 'a) Angular velocity vs angle', x: { key: 'theta_deg', label: 'Angle θ', unit: 'deg' }, y: { key: 'omega_deg_s', label: 'Angular velocity ω', unit: 'deg/s' } },
  { id: 'b', title: 'b) Angular acceleration vs angle', x: { key: 'theta_deg', label: 'Angle θ', unit: 'deg' }, y: { key: 'alpha_deg_s2', label: 'Angular acceleration α', unit: 'deg/s²' } },
  { id: 'c', title: 'c) Angular acceleration vs velocity', x: { key: 'omega_deg_s', label: 'Angular velocity ω', unit: 'deg/s' }, y: { key: 'alpha_deg_s2', label: 'Angular acceleration α', unit: 'deg/s²' } },
];

// -> {discrete: samples|null, continuous: samples|null}: "discrete" only when the plan was sampled.
export function planCurves(plan) {
  const s = plan?.samples || null;
  const c = plan?.continuous?.samples || null;
  if (c) return { discrete: s, continuous: c };
  return { discrete: null, continuous: s };
}

export function phaseSeries(plan, spec) {
  const { discrete, continuous } = planCurves(plan);
  const out = [];
  if (continuous) out.push({ name: 'continuous switching', kind: 'continuous', x: continuous[spec.x.key] || [], y: continuous[spec.y.key] || [] });
  if (discrete) out.push({ name: 'discrete switching', kind: 'discrete', x: discrete[spec.x.key] || [], y: discrete[spec.y.key] || [] });
  return out;
}

// The plan's headline numbers: [{label, value, unit, note}]
export function planFacts(plan, reference) {
  const paper = plan?.paper?.final_time_s ?? reference?.maneuver?.maneuver_ends_s;
  const sampled = !!plan?.continuous;
  const facts = [
    { key: 'final', label: sampled ? 'Final time, discrete switching' : 'Final time', value: plan?.final_time_s, unit: 's' },
  ];
  if (sampled) facts.push({ key: 'final-continuous', label: 'Final time, continuous switching', value: plan.continuous.final_time_s, unit: 's' });
  facts.push({ key: 'paper', label: 'Paper (Sec. 5)', value: paper, unit: 's' },
    { key: 'rigid', label: 'Ideal rigid bang-bang (instant actuator)', value: plan?.rigid_bang_bang_time_s, unit: 's' });
  if (num(plan?.final_time_s) && num(paper)) facts.push({ key: 'diff', label: 'Ours vs paper', value: (100 * (plan.final_time_s - paper)) / paper, unit: '%' });
  return facts;
}

// Rows of the summary table for one run (paper value where the paper gives one).
export function summaryRows(result, reference) {
  const s = result?.summary || {};
  const man = result?.maneuver || {};
  const f = modeFrequencies(result);
  const dom = s.dominant_mode;
  const paperEnd = man.paper_final_time_s ?? reference?.maneuver?.maneuver_ends_s;
  const paperMoment = s.paper_shape_control_moment_ft_lb ?? reference?.maneuver?.shape_control_steady_moment_ft_lb;
  const paperMode = reference?.maneuver?.mainly_excited_mode_fig13a;
  const err = Array.isArray(s.rotation_error_deg_at_end) ? s.rotation_error_deg_at_end : null;
  const eps = s.energy_round_off_ft_lb;
  const act = result?.actuators && typeof result.actuators === 'object' ? result.actuators : null;
  const unc = Array.isArray(result?.uncontrolled_energy) ? result.uncontrolled_energy : [];
  return [
    { key: 'end', label: 'Maneuver ends', unit: 's', value: man.final_time_s, paper: paperEnd },
    { key: 'dominant', label: 'Dominant mode at peak vibration energy', unit: '', value: num(dom) ? `mode ${dom}${num(f[dom - 1]) ? ` (${f[dom - 1].toFixed(3)} Hz)` : ''}` : null, paper: num(paperMode) ? `mode ${paperMode} (Fig. 13a)` : undefined },
    { key: 'peak', label: 'Peak vibration energy (about the quasi-static equilibrium)', unit: 'ft lb', value: belowRoundoff(s.peak_energy, eps), note: num(s.peak_energy_time_s) ? `at ${s.peak_energy_time_s} s` : '' },
    { key: 'final-energy', label: 'Final vibration energy', unit: 'ft lb', value: belowRoundoff(s.final_energy, eps) },
    { key: 'final-energy-undeformed', label: 'Final energy from the undeformed structure (incl. static deflection)', unit: 'ft lb', value: s.final_energy_from_undeformed },
    { key: 'steady', label: 'Steady shuttle moment about x_O', unit: 'ft lb', value: belowRoundoff(s.steady_shuttle_moment_x_ft_lb ?? steadyMoment(result), s.moment_round_off_ft_lb), paper: paperMoment, note: 'paper: with shape control' },
    { key: 'hub', label: 'Hub rotation about x_O at the end', unit: 'rad', value: s.hub_rotation_x_rad_at_end },
    { key: 'actuators', label: 'Discrete actuators (Fig. 16): count, rank of the influence matrix', unit: '', value: act ? `${act.count}, rank ${act.influence_rank}${act.allocation_exact ? ' (exact allocation)' : ''}` : null },
    { key: 'spillover', label: 'Uncontrolled-mode vibration energy at the end (spillover)', unit: 'ft lb', value: unc.length ? belowRoundoff(unc[unc.length - 1], eps) : null },
    { key: 'error', label: 'Rotation error at the end (x, y, z)', unit: 'deg', value: err },
  ];
}

// Time-lapse frame: index of the snapshot nearest to t (s).
export function nearestSnapshot(snapshots, t) {
  let best = -1, d = Infinity;
  (snapshots || []).forEach((s, i) => {
    const e = Math.abs((s?.t_s ?? Infinity) - t);
    if (e < d) { d = e; best = i; }
  });
  return best;
}

// Keeps at most `max` overlaid runs: adds `run`, drops the oldest ones (never the new run nor the
// selected one) and says which went. -> {runs, dropped}
export function addRun(runs, run, max, current = null) {
  const out = [...runs, run];
  const dropped = [];
  while (out.length > max) {
    const k = out.findIndex((r) => r !== run && r !== current);
    if (k < 0) break;
    dropped.push(...out.splice(k, 1));
  }
  return { runs: out, dropped };
}

// The first colour no kept run uses (the palette is longer than the runs kept).
export function pickColor(runs, palette) {
  const used = new Set(runs.map((r) => r.color));
  return palette.find((c) => !used.has(c)) || palette[runs.length % palette.length];
}

// Numerical round-off printed as what it is: 0 (|x| below 1e-12 in the summary's ft, lb, s units;
// the smallest physical figure the summary shows is ~1e-6).
export const ROUNDOFF = 1e-12;
// The engine's own round-off thresholds (summary.energy_round_off_ft_lb, moment_round_off_ft_lb:
// a fixed fraction of the run's energy / moment scale): a value at or below one is 0.
export const belowRoundoff = (x, eps) => (num(x) && num(eps) && Math.abs(x) <= eps ? 0 : x);
export const cleanRoundoff = (x) => (num(x) && Math.abs(x) < ROUNDOFF ? 0 : x);
