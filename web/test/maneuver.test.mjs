import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import {
  scenarioTitle, scenariosOf, paperNote, schemaDefaults, simulationParams, checkSimulationParams, checkPlanParams, runLabel, matchScenario, addRun, pickColor, cleanRoundoff,
  modeFrequencies, energySeries, logSafe, xyzSeries, steadyMoment, planCurves, phaseSeries, PHASE_PLOTS, planFacts, summaryRows, belowRoundoff,
  nearestSnapshot, controlOptions, gainScheduleDefaults, CONTROL_LABELS,
} from '../js/maneuver.js';
import { resultToCsv } from '../js/csv.js';

const ref = JSON.parse(readFileSync(new URL('../../docs/reference/paper-values.json', import.meta.url)));

// A maneuver params_schema in miniature, in the form the server publishes (api/param_table.hpp).
const schedule = { start_s: 5, R_to: 0.0005, decrease: 0.1, sample_dt_s: 0.01 };
const simSchema = {
  type: 'object',
  properties: {
    R: { type: 'number', minimum: 1e-6, maximum: 1e6, default: 0.01 },
    duration_s: { type: 'number', minimum: 0.01, maximum: 60, default: 8, 'x-unit': 's' },
    control: { type: 'string', enum: ['none', 'natural', 'uniform-damping'], default: 'none' },
    gain_schedule: { type: 'object', nullable: true, default: null,
      properties: Object.fromEntries(Object.entries(schedule).map(([k, v]) => [k, { type: 'number', default: v }])) },
  },
};
const planSchema = {
  type: 'object',
  properties: {
    angle_deg: { type: 'number', minimum: -90, maximum: 90, anyOf: [{ maximum: -0.01 }, { minimum: 0.01 }], default: 20, 'x-unit': 'deg' },
    moment_max_ft_lb: { type: 'number', minimum: 1e-3, maximum: 1000, default: 5, 'x-unit': 'ft lb' },
    actuator_a: { type: 'number', minimum: -1e4, maximum: -1e-3, default: -10, 'x-unit': '1/s' },
    actuator_b: { type: 'number', minimum: -1e4, maximum: 1e4, anyOf: [{ maximum: -1e-3 }, { minimum: 1e-3 }], default: 1, 'x-unit': '1/s' },
    sample_dt_s: { type: 'number', minimum: 0, maximum: 1, anyOf: [{ enum: [0] }, { minimum: 1e-3 }], default: 0, 'x-unit': 's' },
  },
};

// the shape of GET /api/presets
const presets = {
  kinds: [
    { name: 'maneuver', params_schema: { properties: { R: { default: 0.01 }, control: { default: 'none' }, duration_s: { default: 8 }, gain_schedule: { default: null } },
      'x-scenarios': [{ name: 'fig14-shape-control', params: { shape_control: true }, summary: 'shape only' }] } },
    { name: 'maneuver-plan', params_schema: { properties: { angle_deg: { default: 20 } }, 'x-scenarios': [{ name: 'fig11-20deg-roll', params: { sample_dt_s: 0.05 }, summary: 'Fig. 11' }] } },
  ],
  scenarios: [
    { kind: 'modes', name: 'modes/actual', spec: { kind: 'modes', params: { case: 'actual' } } },
    { kind: 'maneuver', name: 'maneuver/fig12b-no-correction', spec: { kind: 'maneuver', params: {} }, summary: 'no correction (Fig. 13a)' },
    { kind: 'maneuver', name: 'maneuver/fig15-shape-and-natural', spec: { kind: 'maneuver', params: { control: 'natural', shape_control: true } }, summary: 'shape + natural' },
    { kind: 'maneuver', name: 'maneuver/fig16-gain-schedule', spec: { kind: 'maneuver', params: { control: 'natural', shape_control: true, gain_schedule: { start_s: 5, R_to: 0.0005, decrease: 0.1, sample_dt_s: 0.01 } } } },
    { kind: 'maneuver', name: 'maneuver/uniform-damping', spec: { kind: 'maneuver', params: { control: 'uniform-damping' } } },
  ],
};

test('scenario titles name the paper\'s figure', () => {
  assert.equal(scenarioTitle('fig12c-natural-control'), 'Fig. 12c');
  assert.equal(scenarioTitle('fig15-shape-and-natural'), 'Fig. 15');
  assert.equal(scenarioTitle('fig11-20deg-roll'), 'Fig. 11');
  assert.equal(scenarioTitle('uniform-damping'), 'Uniform damping');
  assert.equal(scenarioTitle('pole-placement'), 'Pole placement');
});

test('scenarios of a kind from /api/presets, schema x-scenarios as fallback', () => {
  const m = scenariosOf(presets, 'maneuver');
  assert.deepEqual(m.map((s) => s.short), ['fig12b-no-correction', 'fig15-shape-and-natural', 'fig16-gain-schedule', 'uniform-damping']);
  assert.deepEqual(m[1].params, { control: 'natural', shape_control: true });
  assert.equal(m[1].name, 'maneuver/fig15-shape-and-natural');
  assert.equal(m[0].summary, 'no correction (Fig. 13a)');
  const p = scenariosOf(presets, 'maneuver-plan');
  assert.deepEqual(p.map((s) => [s.name, s.params.sample_dt_s]), [['maneuver-plan/fig11-20deg-roll', 0.05]]);
  assert.deepEqual(scenariosOf({ kinds: presets.kinds }, 'maneuver').map((s) => s.short), ['fig14-shape-control']);
  assert.deepEqual(scenariosOf(null, 'maneuver'), []);
});

test('paper notes found by figure tag', () => {
  assert.match(paperNote(ref, 'fig15-shape-and-natural'), /nullified/);
  assert.match(paperNote(ref, 'fig12b-no-correction'), /mode 7/);
  assert.match(paperNote(ref, 'fig14-shape-control'), /-26 ft lb/);
  assert.equal(paperNote(ref, 'uniform-damping'), '');
});

test('form values over the scenario params', () => {
  assert.deepEqual(schemaDefaults(presets.kinds[0].params_schema), { R: 0.01, control: 'none', duration_s: 8, gain_schedule: null });
  const fig16 = scenariosOf(presets, 'maneuver')[2].params;
  const p = simulationParams(fig16, { control: 'natural', shape_control: true, gravity_correction: false, R: 0.02, gain_schedule: true, duration_s: 10 });
  assert.deepEqual(p, { control: 'natural', shape_control: true, gravity_correction: false, R: 0.02, duration_s: 10, gain_schedule: fig16.gain_schedule });
  assert.notEqual(p.gain_schedule, fig16.gain_schedule); // a copy
  assert.deepEqual(simulationParams({}, { gain_schedule: true }, simSchema).gain_schedule, schedule); // the schema's defaults
  assert.deepEqual(gainScheduleDefaults(simSchema), schedule);
  assert.equal(simulationParams(fig16, { gain_schedule: false }).gain_schedule, null);
  assert.deepEqual(simulationParams({ control: 'natural' }, {}), { control: 'natural' });
});

test('params the server would refuse are caught in plain words', () => {
  const check = (p) => checkSimulationParams(p, simSchema);
  assert.equal(check({ control: 'natural', R: 0.01, duration_s: 8 }), '');
  assert.equal(check({ R: 0 }), 'The natural-control weight R must be a number between 0.000001 and 1000000.');
  assert.match(check({ R: NaN }), /R must be/);
  assert.equal(check({ duration_s: 61 }), 'The duration (s) must be a number between 0.01 and 60 s.');
  assert.match(check({ control: 'none', gain_schedule: schedule }), /choose natural control/);
  assert.match(check({ control: 'natural', R: 0.0001, gain_schedule: schedule }), /at least that high/);
  assert.match(check({ control: 'natural', R: 0.01, duration_s: 4, gain_schedule: schedule }), /after the run ends/);
  assert.equal(check({ control: 'natural', gain_schedule: { R_to: 0.02 } }), 'The gain schedule lowers R to 0.02; R must start at least that high.'); // R: the schema's default
  const plan = { angle_deg: 20, moment_max_ft_lb: 5, actuator_a: -10, actuator_b: 1, sample_dt_s: 0.05 };
  const checkPlan = (p) => checkPlanParams(p, planSchema);
  assert.equal(checkPlan(plan), '');
  assert.equal(checkPlan({ ...plan, angle_deg: 0 }), 'The maneuver angle must be a number between -90 and 90 deg, at least 0.01 in magnitude.');
  assert.match(checkPlan({ ...plan, actuator_a: 1 }), /actuator pole a must be a number between -10000 and -0.001 1\/s/);
  assert.match(checkPlan({ ...plan, actuator_b: 0 }), /at least 0.001 in magnitude/);
  assert.match(checkPlan({ ...plan, sample_dt_s: -1 }), /sampling time .* either 0 or at least 0.001/);
  assert.equal(checkPlan({ ...plan, sample_dt_s: 0 }), '');
  assert.equal(checkPlanParams(plan), ''); // an older server without schemas: only finiteness
  assert.match(checkPlanParams({ ...plan, angle_deg: NaN }), /angle/);
});

test('run labels', () => {
  assert.equal(runLabel({}), 'no vibration control');
  assert.equal(runLabel({ control: 'natural', shape_control: true }), 'natural control + shape control');
  const d = schemaDefaults(simSchema);
  assert.equal(runLabel({ control: 'natural', R: 0.05, gain_schedule: {}, duration_s: 12 }, d), 'natural control R = 0.05 + R scheduled + 12 s');
  assert.equal(runLabel({ control: 'natural', R: 0.01, duration_s: 8 }, d), 'natural control'); // the defaults go unsaid
  assert.equal(runLabel({ control: 'pole-placement', gravity_correction: true }), 'pole placement + gravity correction');
});

// a maneuver result in miniature: 3 samples, 2 modes
const result = {
  time_s: [0, 0.5, 1],
  theta_deg: [0, 10, 20],
  energy: [0, 0.3, 0.1],
  modal_energy: [[0, 0], [0.1, 0.2], [0.04, 0.06]],
  hub_rotation_rad: { x: [0, 0.01, -0.02], y: [0, 0, 0], z: [0, 0, 0] },
  shuttle_moment_ft_lb: { x: [0, -10, -20], y: [0, 1, 2], z: [0, 0, 0] },
  maneuver_moment_ft_lb: { x: [0, 5, 0], y: [0, 0, 0], z: [0, 0, 0] },
  modal_effort: [0, 1, 3],
  R: [0.01, 0.01, 0.005],
  modes: { count: 2, frequencies_hz: [0.0267, 1.0893, 4.5e-310, 2e-322] }, // the engine's array is trusted up to count
  maneuver: { final_time_s: 4.432, paper_final_time_s: 4.77, inertia_slug_ft2: 65.94 },
  summary: { peak_energy: 0.3, peak_energy_time_s: 0.5, dominant_mode: 2, final_energy: 0.1, rotation_error_deg_at_end: [-0.01, 0, 0.001], hub_rotation_x_rad_at_end: -0.02, steady_shuttle_moment_x_ft_lb: -21.1, paper_shape_control_moment_ft_lb: -26 },
  snapshots: [{ t_s: 0, theta_deg: 0, shape: [] }, { t_s: 1, theta_deg: 20, shape: [] }],
};

test('mode frequencies stop at modes.count', () => {
  assert.deepEqual(modeFrequencies(result), [0.0267, 1.0893]);
  assert.deepEqual(modeFrequencies({ modes: { frequencies_hz: [1, 2] } }), [1, 2]);
  assert.deepEqual(modeFrequencies({}), []);
});

test('energy series: total, per mode, and log-safe', () => {
  const [total] = energySeries(result);
  assert.deepEqual(total, { name: 'total', x: [0, 0.5, 1], y: [0, 0.3, 0.1] });
  const all = energySeries(result, { perMode: true });
  assert.equal(all.length, 3);
  assert.equal(all[2].name, 'mode 2 (1.089 Hz)');
  assert.deepEqual(all[2].y, [0, 0.2, 0.06]);
  const log = energySeries(result, { perMode: true, log: true });
  assert.deepEqual(log[0].y, [null, 0.3, 0.1]);
  assert.deepEqual(log[1].y, [null, 0.1, 0.04]);
  assert.deepEqual(logSafe([1, 0, -1, NaN, null, 2]), [1, null, null, null, null, 2]);
});

test('xyz series and the steady moment', () => {
  const s = xyzSeries(result.shuttle_moment_ft_lb, result.time_s, { prefix: 'M ' });
  assert.deepEqual(s.map((t) => t.name), ['M x_O', 'M y_O', 'M z_O']);
  assert.deepEqual(s[0].y, [0, -10, -20]);
  assert.deepEqual(xyzSeries({ x: [1] }, [0]).map((t) => t.axis), ['x']);
  assert.equal(steadyMoment(result, 0.5), -15);
  assert.equal(steadyMoment({}), null);
});

const plan = {
  final_time_s: 4.45, switch_times_s: [2.15, 4.35], rigid_bang_bang_time_s: 4.2912, paper: { final_time_s: 4.77 },
  samples: { t_s: [0, 4.45], theta_deg: [0, 20.07], omega_deg_s: [0, 0.1], alpha_deg_s2: [0, 1.1], moment_ft_lb: [0, 1.3], command_ft_lb: [50, 0] },
  continuous: { final_time_s: 4.432, switch_times_s: [2.1467, 4.3627], samples: { t_s: [0, 4.432], theta_deg: [0, 20], omega_deg_s: [0, 0], alpha_deg_s2: [0, 0], moment_ft_lb: [0, 0], command_ft_lb: [50, 0] } },
};

test('plan curves: discrete vs continuous switching', () => {
  const a = phaseSeries(plan, PHASE_PLOTS[0]);
  assert.deepEqual(a.map((t) => t.kind), ['continuous', 'discrete']);
  assert.deepEqual(a[1].x, [0, 20.07]);
  assert.deepEqual(a[1].y, [0, 0.1]);
  const c = phaseSeries(plan, PHASE_PLOTS[2]);
  assert.deepEqual(c[0].x, [0, 0]); // omega
  assert.deepEqual(c[1].y, [0, 1.1]); // alpha
  // continuous switching only (sample_dt_s = 0): the samples are the continuous solution
  const only = planCurves({ samples: plan.continuous.samples });
  assert.equal(only.discrete, null);
  assert.equal(only.continuous, plan.continuous.samples);
  assert.deepEqual(PHASE_PLOTS.map((p) => [p.x.unit, p.y.unit]), [['deg', 'deg/s'], ['deg', 'deg/s²'], ['deg/s', 'deg/s²']]);
});

test('plan facts beside the paper\'s 4.77 s', () => {
  const f = Object.fromEntries(planFacts(plan, ref).map((x) => [x.key, x.value]));
  assert.equal(f.final, 4.45);
  assert.equal(f['final-continuous'], 4.432);
  assert.equal(f.paper, 4.77);
  assert.equal(f.rigid, 4.2912);
  assert.ok(Math.abs(f.diff - (100 * (4.45 - 4.77)) / 4.77) < 1e-12);
  assert.equal(planFacts({ final_time_s: 4.43 }, ref).find((x) => x.key === 'paper').value, ref.maneuver.maneuver_ends_s);
});

test('summary rows against the paper', () => {
  const rows = Object.fromEntries(summaryRows(result, ref).map((r) => [r.key, r]));
  assert.equal(rows.end.value, 4.432);
  assert.equal(rows.end.paper, 4.77);
  assert.equal(rows.dominant.value, 'mode 2 (1.089 Hz)');
  assert.equal(rows.steady.value, -21.1);
  assert.equal(rows.steady.paper, -26);
  assert.deepEqual(rows.error.value, [-0.01, 0, 0.001]);
  assert.equal(rows['final-energy'].value, 0.1);
  const bare = Object.fromEntries(summaryRows({ time_s: [0, 1], shuttle_moment_ft_lb: { x: [-4, -6] } }, ref).map((r) => [r.key, r]));
  assert.equal(bare.steady.value, -5); // computed when the summary lacks it
  assert.equal(bare.end.paper, 4.77);
});

test('control options: the schema\'s enum, labelled', () => {
  assert.deepEqual(controlOptions(simSchema).map((o) => o.value), ['none', 'natural', 'uniform-damping']);
  assert.equal(controlOptions(simSchema)[1].label, CONTROL_LABELS.natural);
  assert.deepEqual(controlOptions(null).map((o) => o.value), Object.keys(CONTROL_LABELS)); // an older server
});

test('summary rows: the paper\'s values only from the reference', () => {
  const rows = Object.fromEntries(summaryRows(result, ref).map((r) => [r.key, r]));
  assert.equal(rows.dominant.paper, `mode ${ref.maneuver.mainly_excited_mode_fig13a} (Fig. 13a)`);
  const none = Object.fromEntries(summaryRows({}, null).map((r) => [r.key, r]));
  assert.equal(none.end.paper, undefined);
  assert.equal(none.steady.paper, undefined);
  assert.equal(none.dominant.paper, undefined);
  assert.equal(planFacts({ final_time_s: 4.43 }, null).find((x) => x.key === 'paper').value, undefined);
});

test('nearest snapshot', () => {
  assert.equal(nearestSnapshot(result.snapshots, 0.7), 1);
  assert.equal(nearestSnapshot(result.snapshots, 0.2), 0);
  assert.equal(nearestSnapshot([], 1), -1);
});

test('maneuver and plan results as CSV', () => {
  const lines = resultToCsv('maneuver', result).trim().split('\n');
  assert.equal(lines[0], 'time_s,theta_deg,energy_ft_lb,hub_rotation_rad_x,hub_rotation_rad_y,hub_rotation_rad_z,shuttle_moment_ft_lb_x,shuttle_moment_ft_lb_y,shuttle_moment_ft_lb_z,maneuver_moment_ft_lb_x,maneuver_moment_ft_lb_y,maneuver_moment_ft_lb_z,modal_effort,R,mode_1_energy_ft_lb,mode_2_energy_ft_lb');
  assert.equal(lines.length, 4);
  assert.equal(lines[2], '0.5,10,0.3,0.01,0,0,-10,1,0,5,0,0,1,0.01,0.1,0.2');
  const p = resultToCsv('maneuver-plan', plan).trim().split('\n');
  assert.equal(p[0], 'switching,t_s,theta_deg,omega_deg_s,alpha_deg_s2,moment_ft_lb,command_ft_lb');
  assert.equal(p[1], 'discrete,0,0,0,0,0,50');
  assert.equal(p[3], 'continuous,0,0,0,0,0,50');
  assert.equal(p.length, 5);
  assert.equal(resultToCsv('maneuver-plan', { samples: plan.continuous.samples }).trim().split('\n')[1].split(',')[0], 'continuous');
});

test('runLabel names every control law from the params (decentralized is not "uniform damping")', () => {
  assert.equal(runLabel({ control: 'decentralized' }), 'decentralized control');
  assert.equal(runLabel({ control: 'uniform-damping', shape_control: true }), 'uniform damping + shape control');
  assert.equal(runLabel({ control: 'pole-placement' }), 'pole placement');
});

test('matchScenario finds the paper figure a run reproduces, defaults filled in', () => {
  const scenarios = [
    { name: 'maneuver/fig12b-no-correction', title: 'Fig. 12b', params: { control: 'none', shape_control: false } },
    { name: 'maneuver/fig15-shape-and-natural', title: 'Fig. 15', params: { control: 'natural', shape_control: true } },
  ];
  const d = { control: 'none', shape_control: false, gravity_correction: false, R: 0.01, duration_s: 10, gain_schedule: null };
  assert.equal(matchScenario(scenarios, { control: 'natural', shape_control: true, R: 0.01, duration_s: 10 }, d)?.title, 'Fig. 15');
  assert.equal(matchScenario(scenarios, { ...d }, d)?.title, 'Fig. 12b');
  assert.equal(matchScenario(scenarios, { control: 'natural', shape_control: true, R: 0.02 }, d), null);
  assert.equal(matchScenario(scenarios, { control: 'decentralized' }, d), null);
});

test('addRun keeps at most max runs, drops the oldest (not the selected one) and says so; colours stay unique', async () => {
  const { RUN_COLORS } = await import('../js/plot.js');
  let runs = [];
  const all = [];
  for (let n = 1; n <= 9; n++) {
    const run = { n, color: pickColor(runs, RUN_COLORS) };
    all.push(run);
    const r = addRun(runs, run, 8, all[0]);
    runs = r.runs;
    if (n < 9) assert.equal(r.dropped.length, 0);
    else assert.deepEqual(r.dropped.map((x) => x.n), [2], 'the oldest unselected run goes');
  }
  assert.equal(runs.length, 8);
  assert.equal(new Set(runs.map((r) => r.color)).size, 8, 'no two kept runs share a colour');
  assert.ok(RUN_COLORS.length > 8);
});

test('cleanRoundoff prints numerical noise as 0 and leaves real figures alone', () => {
  assert.equal(cleanRoundoff(6.76e-28), 0);
  assert.equal(cleanRoundoff(-3e-15), 0);
  assert.equal(cleanRoundoff(1.2e-6), 1.2e-6);
  assert.equal(cleanRoundoff(-26.1), -26.1);
  assert.equal(cleanRoundoff(null), null);
});

test('vibration energy: round-off below the summary\'s thresholds prints as 0, the undeformed measure on request (issue 13 item 6)', () => {
  const r = {
    time_s: [0, 1, 2], energy: [1.5e-19, 0.02, 6.8e-28], energy_from_undeformed: [0.178, 0.2, 0.19], modal_energy: [[1e-19, 5e-20], [0.01, 0.01], [6e-28, 8e-29]],
    summary: { peak_energy: 0.02, peak_energy_time_s: 1, final_energy: 0, final_energy_from_undeformed: 0.19, energy_round_off_ft_lb: 2e-15,
      steady_shuttle_moment_x_ft_lb: 6.76e-28, moment_round_off_ft_lb: 2.6e-11 },
  };
  const [total] = energySeries(r);
  assert.deepEqual(total.y, [0, 0.02, 0]);
  const modes = energySeries(r, { perMode: true, log: true });
  assert.deepEqual(modes[1].y, [null, 0.01, null]);
  assert.deepEqual(energySeries(r, { undeformed: true })[0].y, [0.178, 0.2, 0.19]);
  const rows = Object.fromEntries(summaryRows(r, null).map((x) => [x.key, x]));
  assert.equal(rows.steady.value, 0);
  assert.match(rows.peak.label, /vibration/i);
  assert.equal(rows.peak.note, 'at 1 s');
  assert.equal(rows['final-energy-undeformed'].value, 0.19);
  assert.equal(belowRoundoff(-1e-3, 2.6e-11), -1e-3);
  assert.equal(belowRoundoff(1e-30, undefined), 1e-30);
});

test('discrete actuators (Fig. 16): spillover series, summary rows and label', () => {
  const r = { time_s: [0, 1], energy: [0, 1e-3], uncontrolled_energy: [0, 4e-4], actuators: { count: 19, influence_rank: 18, allocation_exact: false }, summary: { energy_round_off_ft_lb: 1e-15 } };
  assert.deepEqual(energySeries(r, { spillover: true })[0].y, [0, 4e-4]);
  assert.deepEqual(energySeries({ time_s: [0] }, { spillover: true }), []);
  const rows = Object.fromEntries(summaryRows(r, null).map((x) => [x.key, x]));
  assert.equal(rows.actuators.value, '19, rank 18');
  assert.equal(rows.spillover.value, 4e-4);
  assert.equal(Object.fromEntries(summaryRows({}, null).map((x) => [x.key, x])).spillover.value, null);
  assert.match(runLabel({ control: 'natural', shape_control: true, actuator_realization: 'discrete', modes: 24 }, { modes: 12, R: 0.01 }), /discrete actuators \+ 24 modes/);
});
