// Maneuver view: the minimum-time rigid maneuver plan (the paper's Fig. 11) and the 20-deg
// roll of the laboratory structure with shape and vibration control (Figs. 12-16): energy,
// hub rotation, shuttle moments and control effort vs time, several runs overlaid, a summary
// against the paper and a time-lapse of the perturbation on the 3D structure.
import { el, clear, fmt, download } from '../dom.js';
import { ensureMeta, kindMissing, jobPanel, errorNotice, remountView, numberField, checkFields, showServerFieldError } from './common.js';
import { linePlot, plotCard, hline, vline, purge, PALETTE, RUN_COLORS, jobCaption, figurePack, linkCursors, paperItem } from '../plot.js';
import { load, save, writeHash, mountQuery, idList } from '../store.js';
import { resultToCsv } from '../csv.js';
import { webglAvailable } from '../style3d.js';
import { peakTranslation } from '../modeshape.js';
import {
  PHASE_PLOTS, controlOptions, gainScheduleDefaults, scenariosOf, paperNote, schemaDefaults, simulationParams, checkSimulationParams,
  checkPlanParams, runLabel, matchScenario, addRun as keepRuns, pickColor, cleanRoundoff, energySeries, xyzSeries, phaseSeries, planCurves, planFacts, summaryRows, nearestSnapshot,
} from '../maneuver.js';
import { paramSchema, labelWithUnit, inputBounds, choiceOptions } from '../params.js';

export const MAX_RUNS = 8;
const STORE = 'scole.maneuver';
const MODE_COLORS = ['#0f766e', '#b45309', '#6d28d9', '#be123c', '#0369a1', '#4d7c0f', '#a21caf', '#c2410c', '#1d4ed8', '#15803d', '#9f1239', '#475569'];
let state = null;

const field = (id, label, input, hint) => el('div', { class: 'field' }, el('label', { for: id }, label), input, hint ? el('span', { class: 'hint' }, hint) : null);
const check = (id, label, checked = false) => {
  const box = el('input', { type: 'checkbox', id, checked });
  return { box, node: el('label', { class: 'check', for: id }, box, el('span', {}, label)) };
};

async function mount(root, ctx) {
  state = { ctx, root, alive: true, plots: [], runs: [], current: null, seq: 0, plan: null, planRun: 0, scene: null, timer: null, fact: 1, overlay: false }; // FACT 1: true scale, as the paper's Fig. 12
  const s = state;
  root.append(el('div', { class: 'view-head' },
    el('div', {}, el('h1', {}, 'Maneuver'),
      el('p', {}, 'A 20° roll of the laboratory structure about x_O in minimum time with first-order actuators (Eq. 19), then the appendage\'s response in the quasimodal equations (Eqs. 14-18): without vibration control, with natural control, pole placement, uniform damping or decentralized collocated control (Eq. 34), with or without the open-loop shape control that opposes gravity (total structural shape control by default).')),
    el('div', { class: 'row' }, el('button', { class: 'btn', id: 'maneuver-pack', title: 'Every figure of this view as SVG and PNG (title and caption included) and the CSVs, in one zip', onclick: () => pack() }, 'Figure pack (zip)'))));
  if (!(await ensureMeta(ctx, root, () => remountView(root, ctx, { mount, unmount })))) return;
  if (state !== s) return;
  const ref = ctx.reference?.maneuver || {};
  s.paperEnd = ref.maneuver_ends_s;
  s.paperMoment = ref.shape_control_steady_moment_ft_lb;
  const paperText = (x, unit) => (typeof x === 'number' ? `${String(x).replace('-', '−')} ${unit}` : '—');

  // ---- simulation controls
  const simSchema = ctx.kindInfo('maneuver')?.params_schema;
  s.simSchema = simSchema;
  s.simDefaults = schemaDefaults(simSchema);
  const sched = gainScheduleDefaults(simSchema);
  const pct = (x) => `${Math.round(x * 100)} %`;
  s.scenarios = scenariosOf(ctx.presets, 'maneuver');
  if (!s.scenarios.length) s.scenarios = [{ name: 'maneuver/default', short: 'default', title: 'Default', summary: 'the server\'s default maneuver', params: {} }];
  const scenario = el('select', { id: 'maneuver-scenario', 'aria-label': 'Scenario' },
    s.scenarios.map((sc) => el('option', { value: sc.name }, `${sc.title} · ${sc.summary || sc.short}`)));
  const note = el('p', { class: 'hint small muted', id: 'maneuver-paper-note', style: { marginTop: '-4px', marginBottom: '12px', lineHeight: '1.4' } });
  s.controls = controlOptions(simSchema);
  const control = el('select', { id: 'maneuver-control' }, s.controls.map((c) => el('option', { value: c.value }, c.label)));
  const shape = check('maneuver-shape', 'Shape control (open-loop, opposes gravity)');
  const gravity = check('maneuver-gravity', 'Gravity correction of the maneuver moments (Fig. 12a)');
  const schedule = check('maneuver-schedule', `Gain schedule: R lowered ${pct(sched.decrease)} per ${sched.sample_dt_s} s to ${sched.R_to} from ${sched.start_s} s (Fig. 16)`);
  const Rf = numberField({ id: 'maneuver-R', label: 'R (Eq. 24a)', prop: paramSchema(simSchema, 'R'), step: '0.001' });
  const durationF = numberField({ id: 'maneuver-duration', label: 'Duration', prop: paramSchema(simSchema, 'duration_s'), step: '1' });
  const R = Rf.input, duration = durationF.input;
  s.simFields = { R: Rf, duration_s: durationF };
  const runBtn = el('button', { class: 'btn primary', id: 'maneuver-run', onclick: () => runSimulation() }, 'Run maneuver');
  const job = jobPanel(ctx, { label: 'Maneuver simulation' });
  const msg = el('div', { id: 'maneuver-msg' });
  const runsBox = el('div', { id: 'maneuver-runs', class: 'runs' });
  const runsNote = el('div', { id: 'maneuver-runs-note', 'aria-live': 'polite' });
  const simControls = el('section', { class: 'card' },
    el('header', { class: 'card-head' }, el('h3', {}, 'Simulation (Figs. 12-16)')),
    el('div', { class: 'card-body' },
      ctx.hasKind('maneuver') ? null : kindMissing(ctx, 'maneuver'),
      field('maneuver-scenario', 'Scenario', scenario), note,
      field('maneuver-control', 'Vibration control', control),
      shape.node, gravity.node, schedule.node,
      el('div', { class: 'row' }, Rf.node, durationF.node),
      el('div', { class: 'row' }, runBtn), job.node, msg),
    el('div', { class: 'card-body', style: { borderTop: '1px solid var(--line)' } },
      el('div', { class: 'row', style: { justifyContent: 'space-between', marginBottom: '6px' } },
        el('h3', {}, 'Runs'),
        el('button', { class: 'btn small ghost', id: 'maneuver-clear', onclick: () => { s.runs = []; s.current = null; clear(s.runsNote); renderRuns(); } }, 'Clear')),
      el('p', { class: 'small muted', style: { marginBottom: '8px' } }, 'Ticked runs are overlaid on the energy, hub-rotation and effort plots; the selected one (bold) fills the moments, the summary and the 3D time-lapse.'),
      runsBox, runsNote,
      el('div', { class: 'row', style: { marginTop: '10px' } },
        el('button', { class: 'btn small', id: 'maneuver-csv', onclick: () => exportRun('csv') }, 'Download CSV'),
        el('button', { class: 'btn small ghost', onclick: () => exportRun('json') }, 'Download JSON'))));

  // ---- simulation plots
  const shownMeta = () => ({ caption: captionFor(s.runs.filter((r) => r.visible)) });
  const currentMeta = () => ({ caption: captionFor(s.current ? [s.current] : []) });
  const energy = plotCard('Energy vs time (Figs. 13-16a)', 'scole-maneuver-energy', { meta: shownMeta, subtitle: `Vibration energy: kinetic plus strain energy of the motion about the moving quasi-static equilibrium (the static shape at the current attitude), zero before the maneuver; per-mode shares of the selected run, or the energy measured from the undeformed structure (it starts at the static deflection's), on request. Green dashed: maneuver end; purple dotted: the paper's ${paperText(s.paperEnd, 's')}.` });
  energy.plot.id = 'maneuver-energy-plot';
  const logBox = check('energy-log', 'log scale');
  const modesBox = check('energy-modes', 'per-mode energies (selected run)');
  const undeformedBox = check('energy-undeformed', 'from the undeformed structure');
  energy.card.insertBefore(el('div', { class: 'row plot-options' }, logBox.node, modesBox.node, undeformedBox.node), energy.plot);
  logBox.box.addEventListener('change', () => renderRuns());
  modesBox.box.addEventListener('change', () => renderRuns());
  undeformedBox.box.addEventListener('change', () => renderRuns());
  const hub = plotCard('Hub rotation about x_O vs time (Figs. 15b, 16c)', 'scole-maneuver-hub-rotation', { meta: shownMeta, subtitle: 'From the undeformed structure at the commanded attitude (the premaneuver static deflection included).' });
  hub.plot.id = 'maneuver-hub-plot';
  const moment = plotCard('Command moments on the shuttle vs time (Fig. 14b)', 'scole-maneuver-shuttle-moments', { meta: currentMeta, subtitle: `Selected run. Dashed: the rigid maneuver moment alone; dotted: the paper's steady ${paperText(s.paperMoment, 'ft lb')} with shape control.` });
  moment.plot.id = 'maneuver-moment-plot';
  const effort = plotCard('Modal control effort vs time (Fig. 16b)', 'scole-maneuver-effort', { meta: shownMeta, subtitle: 'Running integral of the squared modal control forces.' });
  effort.plot.id = 'maneuver-effort-plot';
  const summary = el('section', { class: 'card', id: 'maneuver-summary-card' });

  // ---- time-lapse (Fig. 12)
  const viewport = el('div', { class: 'viewport short', id: 'maneuver-viewport' });
  const snapTitle = el('div', { class: 'overlay mode-title', id: 'snap-title' }, el('div', { class: 'big' }, 'Time-lapse (Fig. 12)'), el('div', { class: 'freq muted' }, 'Run a maneuver to see the structure roll.'));
  const snapRange = el('input', { type: 'range', id: 'snap-index', min: '0', max: '0', step: '1', value: '0', 'aria-label': 'Snapshot' });
  const playBtn = el('button', { class: 'btn small', id: 'snap-play', onclick: () => togglePlay() }, 'Play');
  const factRange = el('input', { type: 'range', id: 'maneuver-fact', min: '0', max: '100', step: '1', value: String(s.fact), 'aria-label': 'FACT' });
  const factOut = el('output', { for: 'maneuver-fact' }, String(s.fact));
  snapRange.addEventListener('input', () => {
    showSnapshot(Number(snapRange.value));
    const t = s.current?.result.snapshots?.[Number(snapRange.value)]?.t_s;
    if (Number.isFinite(t)) s.moveCursor?.(t); // the history plots' readout follows the time-lapse
  });
  factRange.addEventListener('input', () => {
    s.fact = Number(factRange.value);
    factOut.textContent = fmt(s.fact, 3);
    showSnapshot(Number(snapRange.value));
  });
  const pngBtn = el('button', { class: 'btn small', title: 'Save the 3D view as a PNG image', onclick: () => {
    if (!s.scene) return;
    const a = el('a', { href: s.scene.pngDataUrl(), download: `scole-maneuver-t${s.snapT ?? 0}s.png` });
    document.body.append(a); a.click(); a.remove();
  } }, 'Export PNG');
  const factHint = el('span', { class: 'small muted', id: 'maneuver-fact-hint' }, '× true perturbation');
  // The paper's Fig. 12 draws its snapshots at once: the overlay draws every snapshot of the run
  // as a line drawing at its attitude, the chosen one solid.
  const overlayBtn = el('button', { class: 'btn small', id: 'snap-overlay', 'aria-pressed': 'false', title: 'Draw all snapshots at once, as the paper\'s Fig. 12', onclick: () => {
    s.overlay = !s.overlay;
    overlayBtn.setAttribute('aria-pressed', String(s.overlay));
    overlayBtn.textContent = s.overlay ? 'One snapshot' : 'Overlay all';
    showSnapshot(Number(snapRange.value));
  } }, 'Overlay all');
  const vpCard = el('section', { class: 'card viewport-card', id: 'maneuver-3d' }, viewport, snapTitle,
    el('div', { class: 'overlay view-buttons' },
      el('div', { class: 'seg' }, [['side', 'y–z (roll plane)'], ['iso', 'Iso'], ['front', 'x–z']].map(([v, t]) =>
        el('button', { type: 'button', title: `View ${t}`, onclick: () => { s.view3d = v; s.scene?.fit(v); } }, t))),
      overlayBtn, pngBtn),
    el('div', { class: 'overlay fact-bar' }, el('label', { for: 'snap-index' }, 'TIME'), snapRange, playBtn,
      el('label', { for: 'maneuver-fact' }, 'FACT'), factRange, factOut, factHint));

  root.append(el('div', { class: 'split' }, simControls,
    el('div', { class: 'stack' }, el('div', { class: 'grid-plots', id: 'maneuver-plots' }, energy.card, hub.card, moment.card, effort.card), summary, vpCard)));

  // ---- plan (Fig. 11)
  const planSchema = ctx.kindInfo('maneuver-plan')?.params_schema;
  const planScenario = scenariosOf(ctx.presets, 'maneuver-plan')[0];
  s.planSchema = planSchema;
  s.planDefaults = schemaDefaults(planSchema);
  const pd = { ...s.planDefaults, ...(planScenario?.params || {}) };
  const nf = (id, key, label, step, hint) => numberField({ id, label, prop: paramSchema(planSchema, key), value: pd[key], step, hint });
  s.planFields = {
    angle_deg: nf('plan-angle', 'angle_deg', 'Angle', '1'),
    moment_max_ft_lb: nf('plan-mmax', 'moment_max_ft_lb', 'M_max', '0.5'),
    actuator_a: nf('plan-a', 'actuator_a', 'Actuator a', '1'),
    actuator_b: nf('plan-b', 'actuator_b', 'Actuator b', '0.1'),
    sample_dt_s: nf('plan-dt', 'sample_dt_s', 'Sampling time', '0.01', '0 = continuous switching; > 0: switches on multiples of it, plotted against the continuous solution.'),
  };
  const pf = s.planFields;
  const [angle, mmax, pa, pb, dt] = ['angle_deg', 'moment_max_ft_lb', 'actuator_a', 'actuator_b', 'sample_dt_s'].map((k) => pf[k].input);
  const boundLabels = { 'steady-output': 'steady actuator output ≤ M_max', command: 'command |F_c| ≤ M_max' };
  const bound = el('select', { id: 'plan-bound' },
    choiceOptions(paramSchema(planSchema, 'moment_bound'), boundLabels).map((o) => el('option', { value: o.value }, o.label)));
  if (pd.moment_bound) bound.value = pd.moment_bound;
  const planBtn = el('button', { class: 'btn primary', id: 'plan-run', onclick: () => runPlan() }, 'Plan maneuver');
  const planJob = jobPanel(ctx, { label: 'Minimum-time plan' });
  const planMsg = el('div', { id: 'plan-msg' });
  const facts = el('div', { id: 'plan-facts' });
  const planControls = el('section', { class: 'card' },
    el('header', { class: 'card-head' }, el('h3', {}, 'Minimum-time plan (Fig. 11)')),
    el('div', { class: 'card-body' },
      ctx.hasKind('maneuver-plan') ? null : kindMissing(ctx, 'maneuver-plan'),
      el('div', { class: 'row' }, pf.angle_deg.node, pf.moment_max_ft_lb.node),
      el('div', { class: 'row' }, pf.actuator_a.node, pf.actuator_b.node),
      field('plan-bound', 'Moment bound', bound),
      pf.sample_dt_s.node,
      el('div', { class: 'row' }, planBtn,
        el('button', { class: 'btn small ghost', id: 'plan-csv', onclick: () => (s.plan ? download('scole-maneuver-plan.csv', resultToCsv('maneuver-plan', s.plan, csvMeta(s.planJobId, { kind: 'maneuver-plan', params: s.planParams }, 'Minimum-time maneuver plan (Fig. 11)')), 'text/csv') : ctx.toast('Plan a maneuver first.', 'info')) }, 'Download CSV')),
      planJob.node, planMsg, facts));
  const planMeta = () => ({ caption: [jobCaption(s.planJobId, 'maneuver-plan', ctx.serverVersion), paramsCaption(s.planParams)] });
  const planCards = PHASE_PLOTS.map((p) => {
    const c = plotCard(`Fig. 11${p.title}`, `scole-fig11${p.id}`, { meta: planMeta });
    c.plot.id = `fig11${p.id}-plot`;
    c.plot.classList.add('fig11-plot');
    return c;
  });
  const planMoment = plotCard('Fig. 11 · Actuator moment and command vs time', 'scole-fig11-moment', { meta: planMeta, subtitle: 'Moment F (Eq. 19) on the left axis, command F_c on the right.' });
  planMoment.plot.id = 'fig11d-plot';
  planMoment.plot.classList.add('fig11-plot');
  root.append(el('div', { class: 'split' }, planControls, el('div', { class: 'grid-plots' }, ...planCards.map((c) => c.card), planMoment.card)));

  Object.assign(s, { scenario, note, control, shape: shape.box, gravity: gravity.box, schedule: schedule.box, R, duration, runBtn, job, msg, runsBox, runsNote,
    logBox: logBox.box, modesBox: modesBox.box, undeformedBox: undeformedBox.box, energy, hub, moment, effort, summary, viewport, snapTitle, snapRange, playBtn, factRange, factOut, factHint,
    angle, mmax, pa, pb, dt, bound, planBtn, planJob, planMsg, facts, planCards, planMoment });
  s.plots = [energy.plot, hub.plot, moment.plot, effort.plot, ...planCards.map((c) => c.plot), planMoment.plot];

  scenario.addEventListener('change', () => fillForm());
  control.addEventListener('change', () => syncForm());
  // deep link: #/maneuver?scenario=fig15-shape-and-natural&runs=ID,ID&sel=ID&plan=ID (open=ID: add a job's run)
  const q = mountQuery('maneuver');
  const want = q.get('scenario');
  const pick = s.scenarios.find((sc) => sc.short === want || sc.name === want) || s.scenarios.find((sc) => /fig15/.test(sc.short)) || s.scenarios[0];
  scenario.value = pick.name;
  fillForm({ keepLink: true });
  s.restoring = true; // nothing is saved until the stored runs are back (an empty list would overwrite them)
  renderRuns();
  renderPlan();
  const restoring = restoreRuns(q);
  const planId = q.get('plan') || load(STORE, {})?.plan;

  if (webglAvailable()) {
    try {
      const mod = await import('../scene3d.js');
      if (state !== s) return;
      s.scene = new mod.StructureScene(viewport);
      if (s.current) showCurrent3d();
    } catch (e) {
      clear(viewport, errorNotice(ctx, new Error(`the 3D library failed to load (${e.message}); run \`npm ci\` in web/`)));
    }
  } else {
    clear(viewport, el('div', { class: 'empty' }, 'This browser cannot draw 3D graphics (WebGL is off or unsupported). The plots still work.'));
  }
  await restoring;
  if (state !== s) return;
  if (planId && (await restorePlan(planId))) return;
  if (state === s && ctx.hasKind('maneuver-plan')) runPlan();
}

// ---- what survives a view switch, a reload, a shared link: job ids (URL and localStorage)
function persist() {
  const s = state;
  if (!s || s.restoring) return;
  save(STORE, {
    seq: s.seq,
    current: s.current?.id || null,
    plan: s.planJobId || null,
    runs: s.runs.filter((r) => r.id).map((r) => ({ id: r.id, n: r.n, visible: r.visible, color: r.color })),
  });
  const q = new URLSearchParams({ scenario: selectedScenario().short });
  const ids = s.runs.filter((r) => r.id).map((r) => r.id);
  if (ids.length) q.set('runs', ids.join(','));
  if (s.current?.id) q.set('sel', s.current.id);
  if (s.planJobId) q.set('plan', s.planJobId);
  writeHash('maneuver', q);
}

async function restoreRuns(q) {
  const s = state;
  const stored = load(STORE, {}) || {};
  const known = new Map((stored.runs || []).map((r) => [r.id, r]));
  let ids = q.has('runs') ? idList(q.get('runs')) : (stored.runs || []).map((r) => r.id);
  const open = q.get('open');
  if (open && !ids.includes(open)) ids.push(open);
  ids = ids.slice(-MAX_RUNS);
  const sel = open || q.get('sel') || stored.current;
  if (!ids.length) {
    s.restoring = false;
    return;
  }
  s.seq = Math.max(stored.seq || 0, 0);
  s.msg.replaceChildren(el('div', { class: 'notice', id: 'maneuver-restoring' }, el('span', {}, el('span', { class: 'spinner' }), ` Reopening ${ids.length} run${ids.length > 1 ? 's' : ''} from the server…`)));
  const got = await Promise.all(ids.map((id) => s.ctx.fetchJob(id).then((x) => x, (e) => ({ error: e, id }))));
  if (state !== s) return;
  clear(s.msg);
  const failed = [];
  got.forEach((g, k) => {
    if (g.error) return failed.push(`${ids[k].slice(0, 12)}: ${s.ctx.errorText(g.error)}`);
    if (g.job.kind !== 'maneuver') return failed.push(`${ids[k].slice(0, 12)} is a ${g.job.kind} job`);
    const meta = known.get(ids[k]) || {};
    addRun(g.job.spec || { kind: 'maneuver', params: {} }, g.result, null, { id: ids[k], n: meta.n, visible: meta.visible, color: meta.color, select: false, quiet: true });
  });
  s.restoring = false;
  s.current = s.runs.find((r) => r.id === sel) || s.runs[s.runs.length - 1] || null;
  if (failed.length) s.msg.append(el('div', { class: 'notice warn' }, `Some runs could not be reopened: ${failed.join('; ')}.`));
  renderRuns();
}

async function restorePlan(id) {
  const s = state;
  try {
    const { job, result } = await s.ctx.fetchJob(id);
    if (state !== s) return true;
    if (job.kind !== 'maneuver-plan') return false;
    s.plan = result;
    s.planJobId = id;
    s.planParams = job.spec?.params || {};
    for (const [k, f] of Object.entries(s.planFields)) if (s.planParams[k] !== undefined) f.input.value = String(s.planParams[k]);
    if (s.planParams.moment_bound) s.bound.value = s.planParams.moment_bound;
    renderPlan();
    persist();
    return true;
  } catch {
    return false; // gone from the server's database: plan afresh
  }
}

// Caption lines of an exported figure: per run its job, label, paper figure.
function captionFor(runs) {
  const s = state;
  if (!runs.length) return [];
  return [jobCaption('', 'maneuver', s.ctx.serverVersion), ...runs.slice(0, 6).map((r) => `${runName(r)} · job ${r.id || '—'}${r.spec.params.R !== undefined && r.spec.params.control === 'natural' ? ` · R ${r.spec.params.R}` : ''} · ${r.spec.params.duration_s ?? ''} s`)];
}

async function pack() {
  const s = state;
  const extra = [];
  if (s.current) extra.push({ name: `scole-maneuver-run-${s.current.n}.csv`, data: resultToCsv('maneuver', s.current.result, csvMeta(s.current.id, s.current.spec, `Maneuver run ${runName(s.current)}`)) });
  if (s.plan) extra.push({ name: 'scole-maneuver-plan.csv', data: resultToCsv('maneuver-plan', s.plan, csvMeta(s.planJobId, { kind: 'maneuver-plan', params: s.planParams }, 'Minimum-time maneuver plan (Fig. 11)')) });
  const n = await figurePack(s.root, 'scole-maneuver-figures', extra);
  if (!n) s.ctx.toast('No figures yet: run a maneuver or plan one first.', 'info');
}

function paramsCaption(p) {
  return Object.entries(p || {}).filter(([, v]) => v !== null && typeof v !== 'object').map(([k, v]) => `${k} ${v}`).join(', ');
}

function csvMeta(jobId, spec, title) {
  return { title, job_id: jobId || '', spec, scole_version: state.ctx.serverVersion || '', exported: new Date().toISOString() };
}


function selectedScenario() {
  const s = state;
  return s.scenarios.find((sc) => sc.name === s.scenario.value) || s.scenarios[0];
}

// The form shows the scenario's values (the kind's defaults where the scenario is silent).
function fillForm({ keepLink = false } = {}) {
  const s = state;
  const sc = selectedScenario();
  const d = { ...s.simDefaults, ...sc.params };
  s.control.value = s.controls.some((c) => c.value === d.control) ? d.control : s.simDefaults.control ?? s.controls[0]?.value;
  s.shape.checked = !!d.shape_control;
  s.gravity.checked = !!d.gravity_correction;
  s.schedule.checked = !!d.gain_schedule;
  s.R.value = String(d.R ?? '');
  s.duration.value = String(d.duration_s ?? '');
  const paper = paperNote(s.ctx.reference, sc.short);
  s.note.textContent = paper ? `Paper: ${paper}.` : '';
  s.note.hidden = !paper;
  syncForm();
  for (const f of Object.values(s.simFields)) f.showError('');
  if (!keepLink) persist();
}

function syncForm() {
  const s = state;
  const natural = s.control.value === 'natural';
  s.R.disabled = !natural;
  s.schedule.disabled = !natural;
  if (!natural) s.schedule.checked = false;
}

function formParams() {
  const s = state;
  const natural = s.control.value === 'natural';
  const sc = selectedScenario();
  const form = {
    control: s.control.value,
    shape_control: s.shape.checked,
    gravity_correction: s.gravity.checked,
    gain_schedule: natural && s.schedule.checked,
    duration_s: s.duration.value.trim() === '' ? NaN : Number(s.duration.value),
  };
  if (natural) form.R = s.R.value.trim() === '' ? NaN : Number(s.R.value);
  const base = { ...sc.params };
  if (!natural) delete base.R;
  return simulationParams(base, form, s.simSchema);
}

async function runSimulation() {
  const s = state;
  const { ctx } = s;
  if (!ctx.hasKind('maneuver')) return ctx.toast('The server does not offer the "maneuver" computation yet.', 'error');
  const fields = s.control.value === 'natural' ? s.simFields : { duration_s: s.simFields.duration_s };
  if (!checkFields(fields)) return;
  const params = formParams();
  const problem = checkSimulationParams(params, s.simSchema);
  if (problem) return clear(s.msg, el('div', { class: 'notice error', role: 'alert' }, problem));
  const spec = { kind: 'maneuver', params };
  const key = JSON.stringify(spec);
  const had = s.runs.find((r) => r.key === key);
  if (had) {
    had.visible = true;
    s.current = had;
    renderRuns();
    return ctx.toast('That run is already on the plots; it is now the selected one.', 'info', 3000);
  }
  const sc = selectedScenario();
  s.runBtn.disabled = true;
  clear(s.msg);
  s.job.start(`Simulating: ${runLabel(params, s.simDefaults)}`);
  try {
    const { job, result } = await ctx.runCached(spec, { onUpdate: (j) => state === s && s.job.update(j), onSubmitted: (id) => s.job.submitted(id) });
    if (state !== s) return;
    addRun(spec, result, sc, { id: job.id });
  } catch (e) {
    if (state !== s) return;
    if (!showServerFieldError(e, s.simFields)) clear(s.msg, errorNotice(ctx, e, () => runSimulation()));
  } finally {
    if (state === s) {
      s.job.done();
      s.runBtn.disabled = false;
    }
  }
}

function addRun(spec, result, sc, { id = null, n, visible = true, color, select = true, quiet = false } = {}) {
  const s = state;
  const params = spec.params || {};
  const scen = matchScenario(s.scenarios, params, s.simDefaults) || null;
  const num = Number.isInteger(n) ? n : ++s.seq;
  s.seq = Math.max(s.seq, num);
  const run = { id, key: JSON.stringify(spec), n: num, spec: { ...spec, params }, result, visible: visible !== false,
    color: color && !s.runs.some((r) => r.color === color) ? color : pickColor(s.runs, RUN_COLORS),
    label: runLabel(params, s.simDefaults), figure: scen?.title || '', scenario: scen ? scen.title : (sc && matchScenario([sc], params, s.simDefaults) ? sc.title : 'own settings') };
  const { runs, dropped } = keepRuns(s.runs, run, MAX_RUNS, s.current);
  s.runs = runs;
  if (dropped.length && !quiet) {
    const text = `Run ${dropped.map(runName).join(', ')} was dropped: at most ${MAX_RUNS} runs are kept. Remove runs you no longer need to choose which go.`;
    clear(s.runsNote, el('div', { class: 'notice warn small dropped', role: 'status' }, text));
  }
  if (select) s.current = run;
  if (!s.restoring) renderRuns();
}

// Legend name: number, what the params say, the paper figure it reproduces.
const runName = (r) => `#${r.n} ${r.label}${r.figure ? ` (${r.figure})` : ''}`;

function renderRunList() {
  const s = state;
  if (!s.runs.length) {
    clear(s.runsBox, el('p', { class: 'small muted' }, 'No runs yet. Pick a scenario and press Run maneuver.'));
    return;
  }
  clear(s.runsBox, s.runs.map((r) => {
    const box = el('input', { type: 'checkbox', checked: r.visible, 'aria-label': `Overlay run ${r.n}`, onchange: () => { r.visible = box.checked; renderRuns(); } });
    return el('div', { class: `run-row${r === s.current ? ' current' : ''}`, dataset: { run: String(r.n), id: r.id || '', color: r.color } },
      box, el('span', { class: 'swatch', style: { background: r.color } }),
      el('button', { class: 'run-name', title: `Select: ${runName(r)}${r.id ? ` · job ${r.id}` : ''}`, 'aria-pressed': String(r === s.current), onclick: () => { s.current = r; r.visible = true; renderRuns(); } },
        runName(r)),
      el('button', { class: 'run-remove', 'aria-label': `Remove run ${r.n}`, title: 'Remove', onclick: () => {
        s.runs = s.runs.filter((x) => x !== r);
        if (s.current === r) s.current = s.runs[s.runs.length - 1] || null;
        renderRuns();
      } }, '×'));
  }));
}

function emptyPlot(node, text) {
  purge(node);
  node.dataset.points = '0';
  clear(node, el('div', { class: 'empty' }, text));
}

function endShapes(run, paperEnd) {
  const shapes = [], annotations = [];
  const end = run?.result?.maneuver?.final_time_s;
  if (Number.isFinite(end)) {
    shapes.push(vline(end, { color: '#059669' }));
    annotations.push({ xref: 'x', yref: 'paper', x: end, y: 1, yanchor: 'bottom', xanchor: 'right', text: `ends ${fmt(end, 3)} s`, showarrow: false, font: { size: 11, color: '#047857' } });
  }
  if (Number.isFinite(paperEnd)) {
    shapes.push(paperItem(vline(paperEnd, { color: '#9333ea', dash: 'dot' })));
    annotations.push(paperItem({ xref: 'x', yref: 'paper', x: paperEnd, y: 1, yanchor: 'bottom', xanchor: 'left', text: `paper ${paperEnd} s`, showarrow: false, font: { size: 11, color: '#7e22ce' } }));
  }
  return { shapes, annotations };
}

function renderRuns() {
  const s = state;
  persist();
  renderRunList();
  const shown = s.runs.filter((r) => r.visible);
  const cur = s.current;
  const none = 'Run a maneuver to plot it.';
  const drawn = [];
  if (!shown.length) {
    for (const c of [s.energy, s.hub, s.effort]) emptyPlot(c.plot, s.runs.length ? 'Tick a run to show it.' : none);
  }
  const marks = endShapes(cur, s.paperEnd);
  if (shown.length) {
    // energy: every ticked run's total, the selected run's modes on request
    const log = s.logBox.checked;
    const undeformed = s.undeformedBox.checked;
    const traces = shown.map((r) => ({ ...energySeries(r.result, { log, undeformed })[0], name: runName(r), line: { color: r.color, width: r === cur ? 2.6 : 1.8 } }));
    if (s.modesBox.checked && cur && !undeformed) {
      energySeries(cur.result, { perMode: true, log }).slice(1).forEach((m, k) => traces.push({
        ...m, name: `#${cur.n} ${m.name}`, legendgroup: 'modes', line: { color: MODE_COLORS[k % MODE_COLORS.length], width: 1.1, dash: 'dot' },
      }));
    }
    if (cur && !undeformed) {  // Fig. 16 with discrete actuators: the spillover into the modes without feedback
      energySeries(cur.result, { log, spillover: true }).forEach((m) => traces.push({ ...m, name: `#${cur.n} ${m.name}`, line: { color: cur.color, width: 1.4, dash: 'dash' } }));
    }
    const perMode = s.modesBox.checked && !!cur && !undeformed;
    s.energy.card.classList.toggle('wide', perMode);
    s.energy.plot.classList.toggle('tall', perMode);
    drawn.push(linePlot(s.energy.plot, { traces, ...marks, legendRight: perMode, x: { label: 'Time t', unit: 's' }, y: { label: undeformed ? 'Energy from the undeformed structure' : 'Vibration energy', unit: 'ft lb', extra: log ? { type: 'log', exponentformat: 'power' } : {} }, filename: 'scole-maneuver-energy' }));
    drawn.push(linePlot(s.hub.plot, {
      traces: shown.map((r) => ({ name: runName(r), x: r.result.time_s, y: r.result.hub_rotation_rad?.x || [], line: { color: r.color, width: r === cur ? 2.4 : 1.6 } })),
      ...marks, shapes: [...marks.shapes, hline(0)], x: { label: 'Time t', unit: 's' }, y: { label: 'Hub rotation about x_O', unit: 'rad' }, filename: 'scole-maneuver-hub-rotation',
    }));
    drawn.push(linePlot(s.effort.plot, {
      traces: shown.map((r) => ({ name: runName(r), x: r.result.time_s, y: r.result.modal_effort || [], line: { color: r.color, width: r === cur ? 2.4 : 1.6 } })),
      ...marks, x: { label: 'Time t', unit: 's' }, y: { label: 'Modal control effort ∫|f|² dt', unit: 'modal units' }, filename: 'scole-maneuver-effort',
    }));
  }
  if (!cur) {
    emptyPlot(s.moment.plot, none);
  } else {
    const r = cur.result;
    const comps = xyzSeries(r.shuttle_moment_ft_lb, r.time_s, { prefix: 'shuttle moment about ' });
    const traces = comps.map((c, i) => ({ ...c, line: { color: PALETTE[i], width: 2 } }));
    const mx = xyzSeries(r.maneuver_moment_ft_lb, r.time_s, { prefix: 'maneuver moment about ' })[0];
    if (mx) traces.push({ ...mx, line: { color: '#6b7280', width: 1.4, dash: 'dash' } });
    const shapes = [...marks.shapes, hline(0)];
    const annotations = [...marks.annotations];
    if (cur.spec.params.shape_control) {
      const pm = r.summary?.paper_shape_control_moment_ft_lb ?? s.paperMoment;
      if (Number.isFinite(pm)) {
        shapes.push(paperItem(hline(pm, { color: '#9333ea', dash: 'dot' })));
        annotations.push(paperItem({ xref: 'paper', yref: 'y', x: 1, y: pm, xanchor: 'right', yanchor: 'top', text: `paper: ${pm} ft lb`, showarrow: false, font: { size: 11, color: '#7e22ce' } }));
      }
    }
    const pmText = Number.isFinite(s.paperMoment) ? `${String(s.paperMoment).replace('-', '−')} ft lb` : '—';
    s.moment.card.querySelector('.card-head p').textContent = `${runName(cur)}. Dashed: the rigid maneuver moment alone${cur.spec.params.shape_control ? `; dotted: the paper's steady ${pmText} with shape control` : ''}.`;
    drawn.push(linePlot(s.moment.plot, { traces, shapes, annotations, x: { label: 'Time t', unit: 's' }, y: { label: 'Moment', unit: 'ft lb' }, filename: 'scole-maneuver-shuttle-moments' }));
  }
  renderSummary();
  showCurrent3d();
  // One time readout across the histories; the 3D time-lapse follows it to the nearest snapshot.
  Promise.all(drawn).then(() => {
    if (state !== s) return;
    s.moveCursor = linkCursors([s.energy.plot, s.hub.plot, s.moment.plot, s.effort.plot], { onX: (t) => followTime(t) });
  });
}

function followTime(t) {
  const s = state;
  const snaps = s?.current?.result.snapshots || [];
  if (!snaps.length) return;
  const i = nearestSnapshot(snaps, t);
  if (i < 0 || String(i) === s.snapRange.value) return;
  stopPlay();
  s.snapRange.value = String(i);
  showSnapshot(i);
}

function cellText(v, unit) {
  if (v === null || v === undefined) return '—';
  if (Array.isArray(v)) return `${v.map((x) => fmt(cleanRoundoff(x), 3)).join(', ')}${unit ? ` ${unit}` : ''}`;
  if (typeof v === 'number') return `${fmt(cleanRoundoff(v), 4)}${unit ? ` ${unit}` : ''}`;
  return String(v);
}

function renderSummary() {
  const s = state;
  const runs = s.runs.filter((r) => r.visible || r === s.current);
  const head = el('header', { class: 'card-head' }, el('div', {}, el('h3', {}, 'Summary against the paper'),
    el('p', { class: 'small muted' }, `The paper gives the maneuver end (${s.paperEnd ?? '—'} s), the mode the uncontrolled maneuver mainly excites, and the steady shape-control moment (${Number.isFinite(s.paperMoment) ? String(s.paperMoment).replace('-', '−') : '—'} ft lb).`)));
  if (!runs.length) {
    clear(s.summary, head, el('div', { class: 'empty', id: 'maneuver-summary-empty' }, 'No runs yet.'));
    return;
  }
  const rows = runs.map((r) => summaryRows(r.result, s.ctx.reference));
  const body = el('tbody');
  rows[0].forEach((row, i) => {
    body.append(el('tr', { dataset: { key: row.key } },
      el('td', { class: 'l' }, row.label),
      el('td', { class: 'num muted' }, row.paper === undefined ? '—' : cellText(row.paper, row.unit)),
      runs.map((r, k) => {
        const x = rows[k][i];
        return el('td', { class: 'num' }, cellText(x.value, x.unit), x.note && row.key === 'peak' ? el('span', { class: 'muted' }, ` ${x.note}`) : null);
      })));
  });
  body.append(el('tr', {}, el('td', { class: 'l' }, 'Integration'), el('td', { class: 'num muted' }, '—'),
    runs.map((r) => el('td', { class: 'num' }, `${r.result.solver?.steps ?? '—'} steps, ${fmt(r.result.timing_ms?.total, 3)} ms`))));
  clear(s.summary, head, el('div', { class: 'table-wrap' }, el('table', { class: 'data', id: 'maneuver-summary' },
    el('thead', {}, el('tr', {}, el('th', { class: 'l' }, 'Quantity'), el('th', {}, 'Paper'),
      runs.map((r) => el('th', { title: runName(r), style: r === s.current ? { color: 'var(--brand)' } : {} }, el('span', { class: 'swatch', style: { background: r.color, marginRight: '6px' } }), `#${r.n}`)))),
    body)));
}

// ---- time-lapse on the 3D structure
function showCurrent3d() {
  const s = state;
  if (!s.scene) return;
  const cur = s.current;
  stopPlay();
  if (!cur) {
    s.shownRun = null;
    s.snapRange.max = '0';
    return;
  }
  const snaps = cur.result.snapshots || [];
  if (s.shownRun !== cur) {
    s.shownRun = cur;
    s.scene.setModel(cur.result);
    s.scene.setCableVisible(false); // the cable hangs from the ceiling; the structure rolls about the joint below it
    s.scene.fit(s.view3d || 'side');
    s.viewport.dataset.nodes = String((cur.result.nodes || []).length);
    s.snapRange.max = String(Math.max(0, snaps.length - 1));
    s.snapRange.value = String(Math.max(0, nearestSnapshot(snaps, 2))); // mid-maneuver
  }
  showSnapshot(Number(s.snapRange.value));
}

function showSnapshot(i) {
  const s = state;
  const cur = s.current;
  if (!s.scene || !cur) return;
  const snap = (cur.result.snapshots || [])[i];
  const big = s.snapTitle.querySelector('.big');
  const sub = s.snapTitle.querySelector('.freq');
  if (!snap) {
    big.textContent = 'Time-lapse (Fig. 12)';
    sub.textContent = 'This run has no snapshots.';
    return;
  }
  const axis = cur.spec.params.axis === 'pitch' ? [0, 1, 0] : [1, 0, 0];
  const pivot = cur.result.shuttle?.joint || [0, 0, 0];
  s.scene.setField(snap.shape, s.fact, { animate: false });
  s.scene.setAttitude(((snap.theta_deg || 0) * Math.PI) / 180, axis, pivot);
  const snaps = cur.result.snapshots || [];
  s.scene.setGhosts(s.overlay ? snaps.filter((x) => x !== snap).map((x) => ({ field: x.shape, amplitude: s.fact, angle: ((x.theta_deg || 0) * Math.PI) / 180, axis, pivot })) : []);
  s.viewport.dataset.ghosts = String(s.overlay ? snaps.length - 1 : 0);
  s.snapT = snap.t_s;
  const peak = peakTranslation(snap.shape);
  big.textContent = `t = ${fmt(snap.t_s, 3)} s · θ = ${fmt(snap.theta_deg, 4)}°`;
  sub.textContent = `${runName(cur)} · peak perturbation ${fmt(peak, 3)} ft · FACT ${fmt(s.fact, 3)}`;
  s.snapTitle.dataset.t = String(snap.t_s);
  s.factHint.textContent = `× true perturbation (peak ${fmt(peak, 3)} ft)`;
}

function togglePlay() {
  const s = state;
  if (s.timer) return stopPlay();
  const n = Number(s.snapRange.max);
  if (!s.scene || !s.current || n < 1) return;
  s.playBtn.textContent = 'Pause';
  s.timer = setInterval(() => {
    if (state !== s) return;
    const next = (Number(s.snapRange.value) + 1) % (n + 1);
    s.snapRange.value = String(next);
    showSnapshot(next);
  }, 900);
}

function stopPlay() {
  const s = state;
  clearInterval(s.timer);
  s.timer = null;
  s.playBtn.textContent = 'Play';
}

function exportRun(format) {
  const s = state;
  const r = s.current;
  if (!r) return s.ctx.toast('Run a maneuver first.', 'info');
  const base = `scole-maneuver-${r.n}-${r.label.replace(/[^a-z0-9]+/gi, '-').replace(/-+$/, '')}`;
  if (format === 'json') download(`${base}.json`, JSON.stringify(r.result, null, 1));
  else download(`${base}.csv`, resultToCsv('maneuver', r.result, csvMeta(r.id, r.spec, `Maneuver run ${runName(r)}`)), 'text/csv');
}

// ---- plan (Fig. 11)
async function runPlan() {
  const s = state;
  const { ctx } = s;
  if (!ctx.hasKind('maneuver-plan')) return ctx.toast('The server does not offer the "maneuver-plan" computation yet.', 'error');
  const checked = checkFields(s.planFields);
  if (!checked) return;
  const params = { ...checked.values, moment_bound: s.bound.value };
  if (s.planDefaults.samples !== undefined) params.samples = s.planDefaults.samples;
  const problem = checkPlanParams(params, s.planSchema);
  if (problem) return clear(s.planMsg, el('div', { class: 'notice error', role: 'alert' }, problem));
  const run = ++s.planRun;
  s.planBtn.disabled = true;
  clear(s.planMsg);
  s.planJob.start(`Planning a ${params.angle_deg}° maneuver`);
  try {
    const { job, result } = await ctx.runCached({ kind: 'maneuver-plan', params }, { onUpdate: (j) => run === s.planRun && s.planJob.update(j), onSubmitted: (id) => s.planJob.submitted(id) });
    if (state !== s || run !== s.planRun) return;
    s.plan = result;
    s.planParams = params;
    s.planJobId = job.id;
    renderPlan();
    persist();
  } catch (e) {
    if (state !== s || run !== s.planRun) return;
    if (!showServerFieldError(e, s.planFields)) clear(s.planMsg, errorNotice(ctx, e, () => runPlan()));
  } finally {
    if (state === s && run === s.planRun) {
      s.planJob.done();
      s.planBtn.disabled = false;
    }
  }
}

function renderPlan() {
  const s = state;
  const plan = s.plan;
  if (!plan) {
    for (const c of [...s.planCards, s.planMoment]) emptyPlot(c.plot, 'Plan a maneuver to plot it.');
    clear(s.facts);
    return;
  }
  const style = (t) => (t.kind === 'discrete'
    ? { ...t, mode: 'markers', marker: { size: 5, symbol: 'circle-open' }, line: { color: '#dc2626' } }
    : { ...t, line: { color: '#2563eb', width: 2 } });
  PHASE_PLOTS.forEach((p, k) => {
    linePlot(s.planCards[k].plot, { traces: phaseSeries(plan, p).map(style), shapes: [hline(0)], x: p.x, y: p.y, filename: `scole-fig11${p.id}`, hovermode: 'closest' });
  });
  const { discrete, continuous } = planCurves(plan);
  const traces = [];
  if (continuous) {
    traces.push({ name: 'moment F, continuous', x: continuous.t_s, y: continuous.moment_ft_lb, line: { color: '#2563eb' } });
    traces.push({ name: 'command F_c, continuous', x: continuous.t_s, y: continuous.command_ft_lb, yaxis: 'y2', line: { color: '#93c5fd', width: 1.4, dash: 'dash', shape: 'hv' } });
  }
  if (discrete) {
    traces.push({ name: 'moment F, discrete', x: discrete.t_s, y: discrete.moment_ft_lb, mode: 'markers', marker: { size: 5, symbol: 'circle-open' }, line: { color: '#dc2626' } });
    traces.push({ name: 'command F_c, discrete', x: discrete.t_s, y: discrete.command_ft_lb, yaxis: 'y2', line: { color: '#fca5a5', width: 1.4, dash: 'dot', shape: 'hv' } });
  }
  const paper = plan.paper?.final_time_s ?? s.paperEnd;
  const marks = endShapes({ result: { maneuver: { final_time_s: plan.final_time_s } } }, paper);
  linePlot(s.planMoment.plot, { traces, ...marks, shapes: [...marks.shapes, hline(0)], x: { label: 'Time t', unit: 's' }, y: { label: 'Actuator moment F', unit: 'ft lb' }, y2: { label: 'Command F_c', unit: 'ft lb' }, filename: 'scole-fig11-moment' });
  const te = plan.terminal_error || {};
  const u = plan.units || {};
  const facts = planFacts(plan, s.ctx.reference);
  clear(s.facts, el('dl', { class: 'kv', style: { marginTop: '12px' } },
    facts.map((f) => [el('dt', {}, f.label), el('dd', { dataset: { fact: f.key } }, f.key === 'diff' ? `${f.value > 0 ? '+' : ''}${fmt(f.value, 3)} %` : `${fmt(f.value, 4)} ${f.unit}`)]),
    el('dt', {}, 'Switch times'), el('dd', {}, `${(plan.switch_times_s || []).map((t) => fmt(t, 4)).join(', ') || '—'} s`),
    el('dt', {}, 'Command level F_c'), el('dd', {}, `±${fmt(plan.command_level_ft_lb, 4)} ${u.moment || 'ft lb'}`),
    el('dt', {}, 'Output bound'), el('dd', {}, `±${fmt(plan.output_bound_ft_lb, 4)} ${u.moment || 'ft lb'}`),
    el('dt', {}, 'Inertia I_B'), el('dd', {}, `${fmt(plan.inertia_slug_ft2, 6)} ${u.inertia || 'slug ft²'}`),
    el('dt', {}, 'Terminal error'), el('dd', {}, `${fmt(((te.angle_rad ?? NaN) * 180) / Math.PI, 3)}°, ${fmt(((te.rate_rad_s ?? NaN) * 180) / Math.PI, 3)}°/s, ${fmt(te.moment_ft_lb, 3)} ft lb`)));
}

function unmount() {
  if (!state) return;
  const s = state;
  s.alive = false;
  clearInterval(s.timer);
  for (const p of s.plots) purge(p);
  s.scene?.dispose();
  state = null;
}

export default { id: 'maneuver', title: 'Maneuver', mount, unmount };
