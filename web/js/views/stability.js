// Stability view: lowest eigenvalues vs roll angle for joint heights z_B the user picks
// (the paper's Fig. 10), first two bending frequencies vs roll (Fig. 9), stable ranges shaded.
import { el, clear, fmt, download } from '../dom.js';
import { ensureMeta, kindMissing, jobPanel, errorNotice, remountView } from './common.js';
import { linePlot, plotCard, bands, hline, purge, PALETTE } from '../plot.js';
import { resultToCsv } from '../csv.js';
import { paramSchema, schemaDefaults, inputBounds, labelWithUnit, rangeProblem } from '../params.js';

let state = null;

function fmtRanges(r) {
  if (!r || !r.length) return 'nowhere in the sweep';
  return r.map(([a, b]) => `${fmt(a, 4)}° to ${fmt(b, 4)}°`).join(', ');
}

async function mount(root, ctx) {
  state = { ctx, root, heights: [], results: new Map(), alive: true, plots: [] };
  root.append(el('div', { class: 'view-head' },
    el('div', {}, el('h2', {}, 'Stability'),
      el('p', {}, 'Rolling the laboratory structure about x_O moves gravity relative to it. The configuration is stable while the static stiffness matrix stays positive semidefinite, i.e. no eigenvalue is negative. The joint height z_B (above the shuttle\'s mass centre O) is the critical parameter.'))));
  if (!(await ensureMeta(ctx, root, () => remountView(root, ctx, { mount, unmount })))) return;
  if (!ctx.hasKind('stability')) root.append(kindMissing(ctx, 'stability'));
  const f10 = ctx.reference?.stability_fig10 || {};
  state.paper = f10;
  state.heights = [f10.zB1, f10.zB2].filter((x) => typeof x === 'number');
  if (!state.heights.length) state.heights = [0.493662];

  const schema = ctx.kindInfo('stability')?.params_schema;
  const defaults = schemaDefaults(schema);
  const prop = (key) => paramSchema(schema, key);
  state.jointZ = prop('joint_z');
  state.schema = schema;
  const chips = el('div', { class: 'chips', id: 'zb-chips' });
  const zbInput = el('input', { type: 'number', id: 'zb-input', step: '0.001', placeholder: 'e.g. 0.4967', ...inputBounds(prop('joint_z')) });
  const addBtn = el('button', { class: 'btn small', type: 'button', onclick: () => addHeight() }, 'Add');
  zbInput.addEventListener('keydown', (e) => e.key === 'Enter' && addHeight());
  const numberInput = (id, key, step, value = defaults[key]) => el('input', { type: 'number', id, value: String(value ?? ''), step, ...inputBounds(prop(key)) });
  const from = numberInput('roll-from', 'roll_from_deg', '1');
  const to = numberInput('roll-to', 'roll_to_deg', '1');
  // The dashboard's sweep is coarser than the kind's default step: one job per joint height, and several heights.
  const step = numberInput('roll-step', 'step_deg', '0.5', 2);
  const count = numberInput('eig-count', 'count', '1');
  // The engine offers two readings of the gravity moment (docs/stability.md): the paper's S_B
  // (Eq. 10f, nominal positions; the engine default) and the deformed one.
  const reading = el('select', { id: 'stability-reading', 'aria-label': 'Reading' },
    el('option', { value: 'paper' }, 'Paper\'s S_B, Eq. 10f (engine default)'),
    el('option', { value: 'deformed' }, 'Deformed first moment (consistent alternative)'));
  const readingField = el('div', { class: 'field', hidden: !schema?.properties?.joint_reference },
    el('label', { for: 'stability-reading' }, 'Gravity moment'), reading,
    el('span', { class: 'hint' }, 'Default: S_B from the nominal positions, as the paper defines it (Eq. 10f). Alternative: S_B includes the static deflection at each angle, which keeps the held structure stable far wider.'));
  const runBtn = el('button', { class: 'btn primary', id: 'stability-run', onclick: () => runAll() }, 'Run sweep');
  const csvBtn = el('button', { class: 'btn', onclick: () => exportCsv() }, 'Download CSV');
  const jobs = el('div', { id: 'stability-jobs' });
  const msg = el('div', {});
  const summary = el('tbody');
  const controls = el('section', { class: 'card' },
    el('header', { class: 'card-head' }, el('h3', {}, 'Sweep')),
    el('div', { class: 'card-body' },
      el('div', { class: 'field' }, el('span', { class: 'field-label' }, 'Joint heights z_B (ft)'), chips,
        el('div', { class: 'row', style: { marginTop: '6px' } }, zbInput, addBtn),
        el('span', { class: 'hint' }, `Paper: z_B1 = ${f10.zB1 ?? '—'} ft (unstable at 0°), z_B2 = ${f10.zB2 ?? '—'} ft (the laboratory's), z_B3 larger (value not given).`)),
      el('div', { class: 'row' },
        el('div', { class: 'field' }, el('label', { for: 'roll-from' }, labelWithUnit('Roll from', prop('roll_from_deg'))), from),
        el('div', { class: 'field' }, el('label', { for: 'roll-to' }, labelWithUnit('to', prop('roll_to_deg'))), to)),
      el('div', { class: 'row' },
        el('div', { class: 'field' }, el('label', { for: 'roll-step' }, labelWithUnit('Step', prop('step_deg'))), step),
        el('div', { class: 'field' }, el('label', { for: 'eig-count' }, 'Eigenvalues'), count)),
      readingField,
      el('div', { class: 'row' }, runBtn, csvBtn), jobs, msg),
    el('div', { class: 'card-body' }, el('h3', { style: { marginBottom: '6px' } }, 'Stable roll ranges'),
      el('table', { class: 'data', id: 'stable-ranges' }, el('thead', {}, el('tr', {}, el('th', { class: 'l' }, 'z_B (ft)'), el('th', { class: 'l' }, 'Ours'), el('th', { class: 'l' }, 'Paper'))), summary)));
  const fig10 = el('div', { class: 'grid-2', id: 'fig10' });
  const fig9 = plotCard('Fig. 9 · First two bending frequencies vs roll angle', 'scole-fig9-bending-vs-roll', { subtitle: 'Shaded: stable range of the laboratory\'s z_B.' });
  fig9.plot.id = 'fig9-plot';
  const plots = el('div', { style: { display: 'flex', flexDirection: 'column', gap: '16px' } },
    el('div', { class: 'card card-body', style: { padding: '10px 16px' } }, el('h3', {}, 'Fig. 10 · Lowest eigenvalues vs roll angle'),
      el('p', { class: 'small muted' }, 'One panel per joint height. Green bands: stable ranges (no negative eigenvalue). Dotted line: λ = 0.')),
    fig10, fig9.card);
  root.append(el('div', { class: 'split' }, controls, plots));
  Object.assign(state, { reading, chips, zbInput, from, to, step, count, runBtn, jobs, msg, summary, fig10, fig9 });
  renderChips();
  renderPlots();
}


function renderChips() {
  const s = state;
  clear(s.chips, s.heights.map((z) => el('span', { class: 'chip' }, fmt(z, 7),
    el('button', { 'aria-label': `Remove ${z}`, title: 'Remove', onclick: () => { s.heights = s.heights.filter((x) => x !== z); renderChips(); } }, '×'))));
}

function addHeight() {
  const s = state;
  const v = Number(s.zbInput.value);
  if (s.zbInput.value.trim() === '' || !Number.isFinite(v)) return s.ctx.toast('Type a joint height in feet, e.g. 0.4967.', 'error');
  const problem = rangeProblem(s.jointZ, v, 'A joint height z_B');
  if (problem) return s.ctx.toast(problem, 'error');
  if (!s.heights.includes(v)) s.heights.push(v);
  s.zbInput.value = '';
  renderChips();
}

async function runAll() {
  const s = state;
  const { ctx } = s;
  if (!ctx.hasKind('stability')) return ctx.toast('The server does not offer the "stability" computation yet.', 'error');
  const p = { roll_from_deg: Number(s.from.value), roll_to_deg: Number(s.to.value), step_deg: Number(s.step.value), count: Math.round(Number(s.count.value)) };
  if (![p.roll_from_deg, p.roll_to_deg, p.step_deg, p.count].every(Number.isFinite)) return ctx.toast('Roll range, step and eigenvalue count must all be numbers.', 'error');
  if (p.roll_to_deg <= p.roll_from_deg) return ctx.toast('"Roll to" must be larger than "roll from".', 'error');
  for (const [key, label] of [['roll_from_deg', '"Roll from"'], ['roll_to_deg', '"Roll to"'], ['step_deg', 'The roll step'], ['count', 'The eigenvalue count']]) {
    const problem = rangeProblem(paramSchema(s.schema, key), p[key], label);
    if (problem) return ctx.toast(problem, 'error');
  }
  if (!s.heights.length) return ctx.toast('Add at least one joint height z_B.', 'error');
  s.runBtn.disabled = true;
  clear(s.msg);
  clear(s.jobs);
  s.results = new Map();
  s.readingUsed = s.reading.value;
  renderPlots();
  const runs = s.heights.map((z) => {
    const panel = jobPanel(ctx, { label: `z_B = ${fmt(z, 7)} ft` });
    s.jobs.append(panel.node);
    panel.start();
    const spec = s.reading.value === 'deformed'
      ? { kind: 'stability', model: { preset: 'lab', overrides: { gravity_moment: 'deformed' } }, params: { joint_z: z, ...p } }
      : { kind: 'stability', params: { joint_z: z, ...p } };
    return ctx.runCached(spec, { onUpdate: (j) => s.alive && panel.update(j), onSubmitted: (id) => panel.submitted(id) })
      .then(({ result }) => {
        if (!s.alive) return;
        s.results.set(z, result);
        panel.done();
        renderPlots();
      })
      .catch((e) => {
        if (!s.alive) return;
        panel.done();
        s.msg.append(errorNotice(ctx, new Error(`z_B = ${fmt(z, 7)} ft: ${ctx.errorText(e)}`)));
      });
  });
  await Promise.all(runs);
  if (s.alive) s.runBtn.disabled = false;
}

function renderPlots() {
  const s = state;
  for (const p of s.plots) purge(p);
  s.plots = [];
  clear(s.fig10);
  clear(s.summary);
  const entries = s.heights.filter((z) => s.results.has(z)).map((z) => [z, s.results.get(z)]);
  if (!entries.length) {
    s.fig10.append(el('div', { class: 'card empty', style: { gridColumn: '1 / -1' } }, 'Run a sweep to plot the eigenvalues against the roll angle.'));
    purge(s.fig9.plot);
    clear(s.fig9.plot, el('div', { class: 'empty' }, 'No sweep yet.'));
    return;
  }
  const paperRange = s.paper.zB2_stable_roll_range_deg;
  entries.forEach(([z, r], idx) => {
    const letter = String.fromCharCode(97 + idx);
    const card = plotCard(`${letter}) z_B = ${fmt(z, 7)} ft`, `scole-fig10${letter}-eigenvalues-zB-${z}`, { subtitle: `Stable: ${fmtRanges(r.stable_ranges_deg)}${s.readingUsed === 'deformed' ? ' · deformed S_B' : ''}` });
    card.plot.classList.add('fig10-plot');
    s.fig10.append(card.card);
    const n = Math.max(0, ...(r.eigenvalues || []).map((e) => e.length));
    const traces = [];
    for (let k = 0; k < n; k++) traces.push({ name: `λ${k + 1}`, x: r.roll_deg, y: r.eigenvalues.map((e) => e[k]) });
    const shapes = [...bands(r.stable_ranges_deg), hline(0)];
    const annotations = [];
    if (paperRange && Math.abs(z - s.paper.zB2) < 1e-9) {
      for (const a of paperRange) shapes.push({ type: 'line', xref: 'x', yref: 'paper', x0: a, x1: a, y0: 0, y1: 1, line: { color: '#9333ea', width: 1.2, dash: 'dash' } });
      annotations.push({ xref: 'x', yref: 'paper', x: (paperRange[0] + paperRange[1]) / 2, y: 1, yanchor: 'bottom', text: `paper: ${paperRange[0]}° to ${paperRange[1]}°`, showarrow: false, font: { size: 11, color: '#7e22ce' } });
    }
    linePlot(card.plot, { traces, shapes, annotations, x: { label: 'Roll angle θ', unit: 'deg' }, y: { label: 'Eigenvalue λ', unit: 'rad²/s²' }, filename: `scole-fig10${letter}` });
    s.plots.push(card.plot);
    if (Math.abs(z - s.paper.zB1) < 1e-9) annotations.push({ xref: 'x', yref: 'paper', x: 0, y: 1, yanchor: 'bottom', text: 'paper: first two modes unstable at 0°', showarrow: false, font: { size: 11, color: '#7e22ce' } });
    const paperText = Math.abs(z - s.paper.zB2) < 1e-9 && paperRange ? `${paperRange[0]}° < θ < ${paperRange[1]}°` : Math.abs(z - s.paper.zB1) < 1e-9 ? 'first two modes unstable at 0°' : '—';
    s.summary.append(el('tr', {}, el('td', { class: 'l num' }, fmt(z, 7)), el('td', { class: 'l' }, fmtRanges(r.stable_ranges_deg)), el('td', { class: 'l' }, paperText)));
  });
  // Fig. 9: first two bending frequencies for every z_B
  const traces = [];
  entries.forEach(([z, r], idx) => {
    const color = PALETTE[idx % PALETTE.length];
    for (let k = 0; k < 2; k++) {
      if (!(r.bending_hz || []).some((b) => Number.isFinite(b?.[k]))) continue;
      traces.push({ name: `f${k + 1}, z_B = ${fmt(z, 7)} ft`, x: r.roll_deg, y: r.bending_hz.map((b) => b?.[k] ?? null), line: { color, dash: k ? 'dash' : 'solid' } });
    }
  });
  purge(s.fig9.plot);
  clear(s.fig9.plot);
  // shade the laboratory's joint height (z_B2) when it was swept, else the first one
  const lab = entries.find(([z]) => Math.abs(z - s.paper.zB2) < 1e-9) || entries[0];
  s.fig9.card.querySelector('.card-head p').textContent = `Shaded: stable range for z_B = ${fmt(lab[0], 7)} ft${lab === entries[0] && Math.abs(lab[0] - s.paper.zB2) > 1e-9 ? '' : ' (the laboratory\'s)'}.`;
  linePlot(s.fig9.plot, { traces, shapes: bands(lab[1].stable_ranges_deg), x: { label: 'Roll angle θ', unit: 'deg' }, y: { label: 'Bending frequency', unit: 'Hz' }, filename: 'scole-fig9' });
}

function exportCsv() {
  const s = state;
  if (!s.results.size) return s.ctx.toast('Run a sweep first.', 'info');
  const parts = [];
  for (const [z, r] of s.results) parts.push(`# joint_z_ft=${z}\n${resultToCsv('stability', r)}`);
  download('scole-stability.csv', parts.join('\n'), 'text/csv');
}

function unmount() {
  if (!state) return;
  state.alive = false;
  for (const p of state.plots) purge(p);
  purge(state.fig9?.plot);
  state = null;
}

export default { id: 'stability', title: 'Stability', mount, unmount };
