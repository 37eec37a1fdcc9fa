// Stability view: lowest eigenvalues vs roll angle for joint heights z_B the user picks
// (the paper's Fig. 10), first two bending frequencies vs roll (Fig. 9), stable ranges shaded.
import { el, clear, fmt, download } from '../dom.js';
import { ensureMeta, kindMissing, jobPanel, errorNotice, remountView, numberField, checkFields, showServerFieldError } from './common.js';
import { linePlot, plotCard, bands, hline, purge, PALETTE, jobCaption, figurePack, paperItem } from '../plot.js';
import { stabilitySweepsCsv } from '../csv.js';
import { paramSchema, schemaDefaults } from '../params.js';
import { stabilityVerdict } from '../compare.js';
import { load, save, writeHash, mountQuery, idList } from '../store.js';

let state = null;
const STORE = 'scole.stability';
const DEFAULT_STEP = 2; // the dashboard's sweep: coarser than the kind's default step (one job per z_B)

function fmtRanges(r) {
  if (!r || !r.length) return 'nowhere in the sweep';
  return r.map(([a, b]) => `${fmt(a, 4)}° to ${fmt(b, 4)}°`).join(', ');
}

async function mount(root, ctx) {
  state = { ctx, root, heights: [], results: new Map(), jobIds: new Map(), alive: true, plots: [] };
  const s0 = state;
  root.append(el('div', { class: 'view-head' },
    el('div', {}, el('h1', {}, 'Stability'),
      el('p', {}, 'Rolling the laboratory structure about x_O moves gravity relative to it. The configuration is stable while the static stiffness matrix stays positive semidefinite, i.e. no eigenvalue is negative. The joint height z_B (above the shuttle\'s mass centre O) is the critical parameter.'))));
  if (!(await ensureMeta(ctx, root, () => remountView(root, ctx, { mount, unmount })))) return;
  if (state !== s0) return;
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
  const zbField = numberField({ id: 'zb-input', label: 'Add a joint height z_B', prop: prop('joint_z'), step: '0.001' });
  const zbInput = zbField.input;
  zbInput.placeholder = 'e.g. 0.4967';
  const addBtn = el('button', { class: 'btn small', type: 'button', id: 'zb-add', onclick: () => addHeight() }, 'Add');
  zbInput.addEventListener('keydown', (e) => e.key === 'Enter' && addHeight());
  const nf = (id, key, label, step, value = defaults[key]) => numberField({ id, label, prop: prop(key), value, step });
  state.fields = {
    roll_from_deg: nf('roll-from', 'roll_from_deg', 'Roll from', '1'),
    roll_to_deg: nf('roll-to', 'roll_to_deg', 'to', '1'),
    step_deg: nf('roll-step', 'step_deg', 'Step', '0.5', DEFAULT_STEP),
    count: nf('eig-count', 'count', 'Eigenvalues', '1'),
  };
  state.zbField = zbField;
  const F = state.fields;
  const [from, to, step, count] = [F.roll_from_deg.input, F.roll_to_deg.input, F.step_deg.input, F.count.input];
  // The engine offers two readings of the gravity moment (docs/stability.md): the paper's S_B
  // (Eq. 10f, nominal positions; the engine default) and the deformed one.
  const reading = el('select', { id: 'stability-reading', 'aria-label': 'Reading' },
    el('option', { value: 'paper' }, 'Paper\'s S_B, Eq. 10f (engine default)'),
    el('option', { value: 'deformed' }, 'Deformed first moment (consistent alternative)'));
  const readingField = el('div', { class: 'field', hidden: !schema?.properties?.joint_reference },
    el('label', { for: 'stability-reading' }, 'Gravity moment'), reading,
    el('span', { class: 'hint' }, 'Default: S_B from the nominal positions, as the paper defines it (Eq. 10f). Alternative: S_B includes the static deflection at each angle, which keeps the held structure stable far wider.'));
  // The stability matrix's appendage stiffness (params_schema `stiffness`; docs/stability.md): the
  // preloaded matrix of the eigenvalue tables (engine default) or Eq. 13b read literally (elastic
  // only), the reading that reproduces Fig. 10.
  const stiffProp = prop('stiffness');
  const STIFFNESS_LABELS = { preloaded: 'Preloaded K_A + K_G (engine default; the tables\' matrix)', 'elastic-only': 'Elastic K_A only (Eq. 13b literally: the paper\'s Fig. 10)' };
  const stiffness = el('select', { id: 'stability-stiffness', 'aria-label': 'Stiffness' },
    (stiffProp?.enum || []).map((v) => el('option', { value: v }, STIFFNESS_LABELS[v] || v)));
  if (stiffProp?.default !== undefined) stiffness.value = stiffProp.default;
  const stiffnessField = el('div', { class: 'field', hidden: !stiffProp },
    el('label', { for: 'stability-stiffness' }, 'Stability matrix stiffness'), stiffness,
    el('span', { class: 'hint' }, stiffProp?.description || ''));
  const runBtn = el('button', { class: 'btn primary', id: 'stability-run', onclick: () => runAll() }, 'Run sweep');
  const csvBtn = el('button', { class: 'btn', id: 'stability-csv', onclick: () => exportCsv() }, 'Download CSV');
  const jobs = el('div', { id: 'stability-jobs' });
  const msg = el('div', {});
  const summary = el('tbody');
  const controls = el('section', { class: 'card' },
    el('header', { class: 'card-head' }, el('h3', {}, 'Sweep')),
    el('div', { class: 'card-body' },
      el('div', { class: 'field' }, el('span', { class: 'field-label' }, 'Joint heights z_B (ft)'), chips,
        el('span', { class: 'hint' }, `Paper: z_B1 = ${f10.zB1 ?? '—'} ft (unstable at 0°), z_B2 = ${f10.zB2 ?? '—'} ft (the laboratory's), z_B3 larger (value not given).`)),
      el('div', { class: 'row', style: { alignItems: 'flex-end' } }, zbField.node, el('div', { class: 'field', style: { flex: '0 0 auto' } }, addBtn)),
      el('div', { class: 'row' }, F.roll_from_deg.node, F.roll_to_deg.node),
      el('div', { class: 'row' }, F.step_deg.node, F.count.node),
      readingField,
      stiffnessField,
      el('div', { class: 'row' }, runBtn, csvBtn,
        el('button', { class: 'btn', id: 'stability-pack', title: 'Figs. 9 and 10 as SVG and PNG (title and caption included) and the CSV, in one zip', onclick: () => pack() }, 'Figure pack (zip)')), jobs, msg),
    el('div', { class: 'card-body' }, el('h2', { class: 'h3', style: { marginBottom: '6px' } }, 'Stable roll ranges against the paper'),
      el('div', { class: 'table-wrap' }, el('table', { class: 'data', id: 'stable-ranges' }, el('thead', {}, el('tr', {}, el('th', { class: 'l' }, 'z_B (ft)'), el('th', { class: 'l' }, 'Ours'), el('th', { class: 'l' }, 'Paper'), el('th', { class: 'l' }, 'Verdict'))), summary)),
      el('p', { class: 'small muted', style: { marginTop: '6px' } }, 'z_B2: the range holding 0° against the paper\'s, within the larger of the step and 2°. z_B1: the paper finds it unstable at 0°.')));
  const fig10 = el('div', { class: 'grid-2', id: 'fig10' });
  const fig9 = plotCard('Fig. 9 · First two bending frequencies vs roll angle', 'scole-fig9-bending-vs-roll', { subtitle: 'Shaded: stable range of the laboratory\'s z_B.', meta: () => ({ caption: captionLines() }) });
  fig9.plot.id = 'fig9-plot';
  const plots = el('div', { style: { display: 'flex', flexDirection: 'column', gap: '16px' } },
    el('div', { class: 'card card-body', style: { padding: '10px 16px' } }, el('h3', {}, 'Fig. 10 · Lowest eigenvalues vs roll angle'),
      el('p', { class: 'small muted' }, 'One panel per joint height. Green bands: stable ranges (no negative eigenvalue). Dotted line: λ = 0.')),
    fig10, fig9.card);
  root.append(el('div', { class: 'split' }, controls, plots));
  Object.assign(state, { reading, stiffness, stiffProp, chips, zbInput, from, to, step, count, runBtn, jobs, msg, summary, fig10, fig9 });
  renderChips();
  renderPlots();
  // the last sweep (a link's jobs=ID,ID, else this browser's), or the default sweep
  const q = mountQuery('stability');
  const stored = load(STORE, null);
  const ids = q.has('jobs') ? idList(q.get('jobs')) : (stored?.runs || []).map((r) => r.id);
  if (ids.length && (await restore(ids))) return;
  if (state === s0 && ctx.hasKind('stability')) runAll();
}

function persist() {
  const s = state;
  const runs = s.heights.filter((z) => s.jobIds.has(z)).map((z) => ({ z, id: s.jobIds.get(z) }));
  save(STORE, { runs });
  writeHash('stability', runs.length ? { jobs: runs.map((r) => r.id).join(',') } : {});
}

async function restore(ids) {
  const s = state;
  clear(s.msg, el('div', { class: 'notice', id: 'stability-restoring' }, el('span', {}, el('span', { class: 'spinner' }), ` Reopening the last sweep (${ids.length} job${ids.length > 1 ? 's' : ''})…`)));
  const got = await Promise.all(ids.map((id) => s.ctx.fetchJob(id).then((x) => x, (e) => ({ error: e }))));
  if (state !== s) return true;
  clear(s.msg);
  const ok = got.filter((g) => !g.error && g.job.kind === 'stability');
  if (!ok.length) return false;
  const p = ok[0].job.spec?.params || {};
  for (const [k, f] of Object.entries(s.fields)) if (p[k] !== undefined) f.input.value = String(p[k]);
  s.reading.value = ok[0].job.spec?.model?.overrides?.gravity_moment === 'deformed' ? 'deformed' : 'paper';
  s.readingUsed = s.reading.value;
  if (s.stiffProp) s.stiffness.value = p.stiffness ?? s.stiffProp.default;
  s.stiffnessUsed = s.stiffProp ? s.stiffness.value : undefined;
  s.stepUsed = p.step_deg;
  s.lastParams = { roll_from_deg: p.roll_from_deg, roll_to_deg: p.roll_to_deg, step_deg: p.step_deg, count: p.count };
  s.heights = [];
  s.results = new Map();
  s.jobIds = new Map();
  for (const g of ok) {
    const z = g.job.spec?.params?.joint_z;
    if (!Number.isFinite(z) || s.heights.includes(z)) continue;
    s.heights.push(z);
    s.results.set(z, g.result);
    s.jobIds.set(z, g.job.id);
  }
  if (ok.length < got.length) s.msg.append(el('div', { class: 'notice warn' }, `${got.length - ok.length} of the sweep's jobs could not be reopened; run the sweep again to fill them in.`));
  renderChips();
  renderPlots();
  persist();
  return true;
}

function captionLines() {
  const s = state;
  const ids = s.heights.filter((z) => s.jobIds.has(z)).map((z) => `z_B ${fmt(z, 7)} ft: job ${s.jobIds.get(z)}`);
  const p = s.lastParams || {};
  return [jobCaption('', 'stability', s.ctx.serverVersion), `roll ${p.roll_from_deg ?? '?'}° to ${p.roll_to_deg ?? '?'}° step ${s.stepUsed ?? p.step_deg ?? '?'}°, ${s.readingUsed === 'deformed' ? 'deformed S_B' : 'paper\'s S_B (Eq. 10f)'}${s.stiffnessUsed ? `, stiffness ${s.stiffnessUsed}` : ''}`, ids.join(' · ')];
}


function renderChips() {
  const s = state;
  clear(s.chips, s.heights.map((z) => el('span', { class: 'chip' }, fmt(z, 7),
    el('button', { 'aria-label': `Remove ${z}`, title: 'Remove', onclick: () => { s.heights = s.heights.filter((x) => x !== z); renderChips(); } }, '×'))));
}

function addHeight() {
  const s = state;
  const v = s.zbField.check();
  if (v === undefined) return;
  if (!s.heights.includes(v)) s.heights.push(v);
  s.zbInput.value = '';
  renderChips();
}

async function runAll() {
  const s = state;
  const { ctx } = s;
  if (!ctx.hasKind('stability')) return ctx.toast('The server does not offer the "stability" computation yet.', 'error');
  const checked = checkFields(s.fields);
  if (!checked) return;
  const p = checked.values;
  if (s.stiffProp) p.stiffness = s.stiffness.value;
  s.stiffnessUsed = p.stiffness;
  if (p.roll_to_deg <= p.roll_from_deg) return s.fields.roll_to_deg.showError('"to" must be larger than "Roll from".');
  if (!s.heights.length) return clear(s.msg, el('div', { class: 'notice error', role: 'alert' }, 'Add at least one joint height z_B.'));
  s.runBtn.disabled = true;
  clear(s.msg);
  clear(s.jobs);
  s.results = new Map();
  s.jobIds = new Map();
  s.readingUsed = s.reading.value;
  s.stepUsed = p.step_deg;
  s.lastParams = p;
  renderPlots();
  const runs = s.heights.map((z) => {
    const panel = jobPanel(ctx, { label: `z_B = ${fmt(z, 7)} ft` });
    s.jobs.append(panel.node);
    panel.start();
    const spec = s.reading.value === 'deformed'
      ? { kind: 'stability', model: { preset: 'lab', overrides: { gravity_moment: 'deformed' } }, params: { joint_z: z, ...p } }
      : { kind: 'stability', params: { joint_z: z, ...p } };
    return ctx.runCached(spec, { onUpdate: (j) => s.alive && panel.update(j), onSubmitted: (id) => panel.submitted(id) })
      .then(({ job, result }) => {
        if (!s.alive) return;
        s.results.set(z, result);
        s.jobIds.set(z, job.id);
        panel.done();
        renderPlots();
        persist();
      })
      .catch((e) => {
        if (!s.alive) return;
        panel.done();
        if (showServerFieldError(e, s.fields)) return;
        const err = Object.assign(new Error(`z_B = ${fmt(z, 7)} ft: ${ctx.errorText(e)}`), { retryable: e.retryable, status: e.status });
        s.msg.append(errorNotice(ctx, err, () => runAll()));
      });
  });
  await Promise.all(runs);
  if (s.alive) s.runBtn.disabled = false;
}

// The jobs of a run finish within milliseconds of each other (a sweep takes ~30 ms), and each
// result renders the plots anew. A render purges the plots the previous one drew; purging one
// that plotly is still laying out (its automargin redraw) threw inside plotly ("reading
// '_redrawFromAutoMarginCount'"). So renders run one after the other, each after the previous
// one's drawings have finished.
function renderPlots() {
  const s = state;
  s.rendering = (s.rendering || Promise.resolve()).then(() => (state === s && s.alive !== false ? renderPlotsNow() : undefined)).catch(() => {});
  return s.rendering;
}

function renderPlotsNow() {
  const s = state;
  const draws = [];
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
    const verdict = stabilityVerdict(z, r.stable_ranges_deg, s.paper, { stepDeg: s.stepUsed || 1 });
    const card = plotCard(`${letter}) z_B = ${fmt(z, 7)} ft`, `scole-fig10${letter}-eigenvalues-zB-${z}`, {
      subtitle: `Stable: ${fmtRanges(r.stable_ranges_deg)}${s.readingUsed === 'deformed' ? ' · deformed S_B' : ''}${s.stiffnessUsed === 'elastic-only' ? ' · elastic-only K_A' : ''}${verdict.status === 'differs' ? ` · differs from the paper (${verdict.paper})` : ''}`,
      meta: () => ({ title: `Fig. 10${letter} · Lowest eigenvalues vs roll angle, z_B = ${fmt(z, 7)} ft`, caption: captionLines() }) });
    card.card.dataset.verdict = verdict.status;
    card.plot.classList.add('fig10-plot');
    s.fig10.append(card.card);
    const n = Math.max(0, ...(r.eigenvalues || []).map((e) => e.length));
    const traces = [];
    for (let k = 0; k < n; k++) traces.push({ name: `λ${k + 1}`, x: r.roll_deg, y: r.eigenvalues.map((e) => e[k]) });
    const shapes = [...bands(r.stable_ranges_deg), hline(0)];
    const annotations = [];
    const flag = verdict.status === 'differs' ? ' ✗ differs' : verdict.status === 'agrees' ? ' ✓ agrees' : '';
    const purple = { size: 11, color: '#7e22ce' };
    if (paperRange && Math.abs(z - s.paper.zB2) < 1e-9) {
      for (const a of paperRange) shapes.push(paperItem({ type: 'line', xref: 'x', yref: 'paper', x0: a, x1: a, y0: 0, y1: 1, line: { color: '#9333ea', width: 1.2, dash: 'dash' } }));
      annotations.push(paperItem({ xref: 'x', yref: 'paper', x: (paperRange[0] + paperRange[1]) / 2, y: 1, yanchor: 'bottom', text: `paper: stable ${paperRange[0]}° to ${paperRange[1]}°${flag}`, showarrow: false, font: purple }));
    }
    if (Math.abs(z - s.paper.zB1) < 1e-9) {
      shapes.push(paperItem({ type: 'line', xref: 'x', yref: 'paper', x0: 0, x1: 0, y0: 0, y1: 1, line: { color: '#9333ea', width: 1.2, dash: 'dash' } }));
      annotations.push(paperItem({ xref: 'x', yref: 'paper', x: 0, y: 1, yanchor: 'bottom', text: `paper: first two modes unstable at 0°${flag}`, showarrow: false, font: purple }));
    }
    draws.push(linePlot(card.plot, { traces, shapes, annotations, x: { label: 'Roll angle θ', unit: 'deg' }, y: { label: 'Eigenvalue λ', unit: 'rad²/s²' }, filename: `scole-fig10${letter}` }));
    s.plots.push(card.plot);
    const badge = verdict.status === 'none' ? el('span', { class: 'muted' }, '—')
      : el('span', { class: `badge ${verdict.status}`, title: verdict.note }, verdict.status === 'agrees' ? 'agrees' : 'differs');
    s.summary.append(el('tr', { dataset: { verdict: verdict.status } }, el('td', { class: 'l num' }, fmt(z, 7)), el('td', { class: 'l' }, fmtRanges(r.stable_ranges_deg)),
      el('td', { class: 'l' }, verdict.paper || 'no statement'), el('td', { class: 'l' }, badge, verdict.note ? el('div', { class: 'small muted' }, verdict.note) : null)));
  });
  // Fig. 9: first two bending frequencies for every z_B
  const traces = [];
  entries.forEach(([z, r], idx) => {
    const color = PALETTE[idx % PALETTE.length];
    for (let k = 0; k < 2; k++) {
      if (!(r.bending_hz || []).some((b) => Number.isFinite(b?.[k]))) continue;
      // z_B1 and z_B2 give nearly the same curves: the first heights are drawn wider and with
      // markers underneath, so that none hides under another
      const under = entries.length - 1 - idx;
      traces.push({ name: `f${k + 1}, z_B = ${fmt(z, 7)} ft`, x: r.roll_deg, y: r.bending_hz.map((b) => b?.[k] ?? null),
        mode: under ? 'lines+markers' : 'lines', marker: { size: 4 + 2 * under, symbol: k ? 'square-open' : 'circle-open' }, line: { color, dash: k ? 'dash' : 'solid', width: 1.6 + 1.4 * under } });
    }
  });
  purge(s.fig9.plot);
  clear(s.fig9.plot);
  // shade the laboratory's joint height (z_B2) when it was swept, else the first one
  const lab = entries.find(([z]) => Math.abs(z - s.paper.zB2) < 1e-9) || entries[0];
  s.fig9.card.querySelector('.card-head p').textContent = `Shaded: stable range for z_B = ${fmt(lab[0], 7)} ft${lab === entries[0] && Math.abs(lab[0] - s.paper.zB2) > 1e-9 ? '' : ' (the laboratory\'s)'}.`;
  draws.push(linePlot(s.fig9.plot, { traces, shapes: bands(lab[1].stable_ranges_deg), x: { label: 'Roll angle θ', unit: 'deg' }, y: { label: 'Bending frequency', unit: 'Hz' }, filename: 'scole-fig9' }));
  return Promise.all(draws);
}

async function pack() {
  const s = state;
  if (!s.results.size) return s.ctx.toast('Run a sweep first.', 'info');
  await figurePack(s.root, 'scole-stability-figures', [{ name: 'scole-stability.csv', data: sweepsCsv() }]);
}

function exportCsv() {
  const s = state;
  if (!s.results.size) return s.ctx.toast('Run a sweep first.', 'info');
  download('scole-stability.csv', sweepsCsv(), 'text/csv');
}

function sweepsCsv() {
  const s = state;
  const entries = s.heights.filter((z) => s.results.has(z)).map((z) => ({ joint_z: z, result: s.results.get(z), job_id: s.jobIds.get(z) }));
  const p = s.lastParams || {};
  return stabilitySweepsCsv(entries, {
    title: 'Stability sweep: lowest eigenvalues and bending frequencies vs roll angle (Figs. 9, 10)',
    spec: { kind: 'stability', params: { ...p, step_deg: s.stepUsed ?? p.step_deg, ...(s.stiffnessUsed ? { stiffness: s.stiffnessUsed } : {}) }, gravity_moment: s.readingUsed || 'paper' },
    scole_version: s.ctx.serverVersion || '', exported: new Date().toISOString() });
}

function unmount() {
  if (!state) return;
  state.alive = false;
  for (const p of state.plots) purge(p);
  purge(state.fig9?.plot);
  state = null;
}

export default { id: 'stability', title: 'Stability', mount, unmount };
