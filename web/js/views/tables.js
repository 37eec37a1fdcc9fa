// Table view: the paper's Tables 4 and 5 beside the engine's frequencies (modes jobs),
// with the difference and a highlight where it exceeds the tolerance.
import { el, clear, fmt, download } from '../dom.js';
import { ensureMeta, kindMissing, jobPanel, errorNotice, remountView } from './common.js';
import { TABLE4_COLUMNS, TABLE5_COLUMNS, compareColumn, summarize } from '../compare.js';
import { toCsvRows, metaLines } from '../csv.js';

let state = null;

const specFor = (col, count) => ({ kind: 'modes', model: { preset: 'lab' }, params: { ...col.spec, count } });

async function mount(root, ctx) {
  state = { ctx, root, results: {}, errors: {}, jobIds: {}, alive: true };
  const s0 = state;
  root.append(el('div', { class: 'view-head' },
    el('div', {}, el('h1', {}, 'Paper tables'),
      el('p', {}, 'Natural frequencies of the paper (Tables 4 and 5, served by /api/reference) beside this engine\'s, from modes jobs. Δ is (ours − paper) / paper. Cells outside the tolerance are red. Entries the paper leaves empty are not compared. Table 4 pairs by shape, not by position: the paper\'s rows and our modes each belong to a family (rigid: 0 Hz; cable string: the rows the massless-cable column leaves empty, 12, 13, 16, 17, and our modes with more than half their kinetic energy in the cable; structure: the rest), and the k-th row of a family is compared with our k-th mode of that family (hover a frequency for the mode it is paired with).')),
    el('div', { class: 'row' },
      el('button', { class: 'btn primary', id: 'tables-compute', onclick: () => computeAll(true) }, 'Recompute all'),
      el('button', { class: 'btn', id: 'tables-csv', onclick: () => exportCsv() }, 'Download CSV'))));
  if (!(await ensureMeta(ctx, root, () => remountView(root, ctx, { mount, unmount })))) return;
  if (state !== s0) return;
  if (!ctx.hasKind('modes')) root.append(kindMissing(ctx, 'modes'));
  state.job = jobPanel(ctx, { label: 'Computing' });
  state.msg = el('div', {});
  root.append(el('div', {}, state.job.node, state.msg));
  state.t4 = el('section', { class: 'card', id: 'table4' });
  state.t5 = el('section', { class: 'card', id: 'table5' });
  state.t3 = el('section', { class: 'card', id: 'table3' });
  root.append(state.t4, el('div', { class: 'grid-t5' }, state.t5, state.t3),
    el('div', { class: 'legend-line' },
      el('span', { class: 'key' }, el('span', { class: 'box', style: { background: 'var(--ok-soft)' } }), 'within tolerance'),
      el('span', { class: 'key' }, el('span', { class: 'box', style: { background: 'var(--bad-soft)' } }), 'outside tolerance'),
      el('span', {}, 'Tolerances (the tests\' and docs/validation.md\'s): Table 4 modes 2–3 of actual and massless cable 3 %, cable-string modes 12, 13, 16, 17 1.5 %, zero gravity 0.5 %, all others (and Table 5) 1 %; a paper value of 0.0 Hz passes when |ours| < 0.001 Hz.')));
  render();
  if (ctx.hasKind('modes')) computeAll(false);
}


async function computeAll(force) {
  const s = state;
  const { ctx } = s;
  if (!ctx.hasKind('modes')) return ctx.toast('The server does not offer the "modes" computation yet.', 'error');
  const cols = [...TABLE4_COLUMNS, ...TABLE5_COLUMNS];
  clear(s.msg);
  if (force) s.results = {};
  s.errors = {};
  render();
  // All cases at once: the server queues them and runs as many as it has workers.
  const todo = cols.filter((c) => !s.results[c.key]);
  if (!todo.length) return;
  const progress = Object.fromEntries(todo.map((c) => [c.key, 0]));
  let done = 0;
  const update = () => {
    const frac = Object.values(progress).reduce((a, b) => a + b, 0) / todo.length;
    s.job.update({ status: 'running', progress: frac, stage: `${done} of ${todo.length} cases done` });
  };
  s.job.start(`Computing ${todo.length} cases of Tables 4 and 5`);
  let offline = null;
  await Promise.all(todo.map(async (col) => {
    try {
      const { job, result } = await ctx.runCached(specFor(col, 20), {
        force,
        onSubmitted: (id) => s.alive && s.job.submitted(id),
        onUpdate: (j) => { if (s.alive) { progress[col.key] = j.progress || 0; update(); } },
      });
      if (!s.alive) return;
      s.results[col.key] = result;
      s.jobIds[col.key] = job.id;
    } catch (e) {
      if (!s.alive) return;
      s.errors[col.key] = ctx.errorText(e);
      if (e.kind === 'network' || e.kind === 'timeout') offline = e;
    }
    progress[col.key] = 1;
    done += 1;
    if (s.alive) { update(); render(); }
  }));
  if (!s.alive) return;
  s.job.done();
  const failed = Object.entries(s.errors);
  if (offline) clear(s.msg, errorNotice(ctx, offline, () => computeAll(false)));
  else if (failed.length) clear(s.msg, errorNotice(ctx, new Error(`${failed.length} case(s) failed: ${failed.map(([k, m]) => `${k}: ${m}`).join('; ')}`), () => computeAll(false)));
  render();
}


function cellClass(e) {
  return e.status;
}

function diffText(e) {
  if (e.status === 'none') return '';
  if (e.status === 'missing') return 'n/a';
  if (e.diffPct === null || e.diffPct === undefined) return `${fmt(e.absDiff, 2)} Hz`;
  const d = e.diffPct;
  const txt = d.toFixed(Math.abs(d) < 10 ? 3 : 1);
  return `${d > 0 && Number(txt) !== 0 ? '+' : ''}${Number(txt) === 0 ? '0.000' : txt} %`;
}

function buildTable(table, cols, paperCols, caption) {
  const s = state;
  const nrows = Math.max(...cols.map((c) => paperCols[c.key]?.length || 0));
  const comps = {};
  for (const c of cols) {
    const paper = paperCols[c.key] || [];
    const ours = s.results[c.key]?.frequencies_hz;
    // Table 4: paired by shape (each mode's family in the modes result; compare.js states the rule).
    const byShape = table === 4 && s.results[c.key]?.modes ? { modes: s.results[c.key].modes, massless: paperCols.massless_cable } : null;
    comps[c.key] = compareColumn(table, c.key, paper, ours || [], byShape);
  }
  const groupRow = el('tr', {}, el('td', { 'aria-hidden': 'true' }));
  let g = null;
  for (const c of cols) {
    if (c.group !== g) {
      const span = cols.filter((x) => x.group === c.group).length * 3;
      groupRow.append(el('th', { class: 'group', colspan: String(span) }, c.group));
      g = c.group;
    }
  }
  const colRow = el('tr', {}, el('td', { 'aria-hidden': 'true' }));
  const subRow = el('tr', {}, el('th', { class: 'l' }, 'Mode'));
  for (const c of cols) {
    const err = s.errors[c.key];
    colRow.append(el('th', { class: 'sep', colspan: '3', style: { textAlign: 'center' } }, c.label, err ? el('span', { class: 'badge failed', title: err, style: { marginLeft: '6px' } }, 'error') : null));
    subRow.append(el('th', { class: 'sep' }, 'Paper (Hz)'), el('th', {}, 'Ours (Hz)'), el('th', {}, 'Δ'));
  }
  const body = el('tbody');
  for (let i = 0; i < nrows; i++) {
    const tr = el('tr', {}, el('td', { class: 'l' }, String(i + 1)));
    for (const c of cols) {
      const e = comps[c.key][i] || { status: 'none', paper: null };
      const title = (e.tol ? `tolerance ${e.tol.text}` : '') + (e.oursMode ? `; paired with our mode ${e.oursMode} (${e.family})` : '');
      tr.append(
        el('td', { class: 'num sep' }, e.paper === null ? '—' : fmt(e.paper, 9)),
        el('td', { class: `num ${e.status === 'none' ? 'none' : ''}`, title: e.oursMode ? `our mode ${e.oursMode} (${e.family})` : '', dataset: e.oursMode ? { mode: String(e.oursMode) } : {} }, e.ours === null || e.ours === undefined ? (s.results[c.key] ? '—' : '…') : fmt(e.ours, 7)),
        el('td', { class: `num ${cellClass(e)}`, title, dataset: { status: e.status } }, diffText(e)));
    }
    body.append(tr);
  }
  const foot = el('tr', {}, el('td', { class: 'l' }, el('strong', {}, 'Within')));
  for (const c of cols) {
    const sm = summarize(comps[c.key]);
    const done = !!s.results[c.key];
    foot.append(el('td', { class: 'sep', colspan: '3', style: { textAlign: 'center' } },
      done ? el('span', { class: `badge ${sm.fail ? 'failed' : 'succeeded'}` }, `${sm.pass} / ${sm.compared}`) : el('span', { class: 'muted' }, s.errors[c.key] ? 'failed' : 'pending')));
  }
  body.append(foot);
  return { node: el('div', { class: 'table-wrap' }, el('table', { class: 'data', dataset: { table: String(table) } }, el('thead', {}, groupRow, colRow, subRow), body)), comps, caption };
}

function render() {
  const s = state;
  const ref = s.ctx.reference || {};
  const t4 = buildTable(4, TABLE4_COLUMNS, ref.table4_natural_frequencies_hz || {});
  const t5 = buildTable(5, TABLE5_COLUMNS, ref.table5_cantilever_frequencies_hz || {});
  s.last = { t4, t5 };
  clear(s.t4, el('header', { class: 'card-head' }, el('div', {}, el('h3', {}, 'Table 4 · Natural frequencies (Hz)'),
    el('p', { class: 'small muted' }, ref.table4_natural_frequencies_hz?.note || ''))), t4.node);
  clear(s.t5, el('header', { class: 'card-head' }, el('div', {}, el('h3', {}, 'Table 5 · Cantilever natural frequencies (Hz)'),
    el('p', { class: 'small muted' }, ref.table5_cantilever_frequencies_hz?.note || ''))), t5.node);
  // Table 3: static deflection signature (true mass centre)
  const paper = ref.locations_table3 || {};
  const ours = s.results.actual?.static?.true_mass_center;
  const rb = paper.rigid_body_mass_center;
  const shift = (p) => (p && rb ? p.map((x, k) => x - rb[k]) : null);
  const rows = [
    ['Rigid-body mass centre', 'paper', rb],
    ['True mass centre', 'paper', paper.true_mass_center],
    ['True mass centre', 'ours', ours],
    ['Shift by the static deflection', 'paper', shift(paper.true_mass_center)],
    ['Shift by the static deflection', 'ours', shift(ours)],
  ];
  clear(s.t3, el('header', { class: 'card-head' }, el('div', {}, el('h3', {}, 'Table 3 · Mass centre after the static deflection (ft)'),
    el('p', { class: 'small muted' }, 'The static deflection moves the whole mass centre toward the hub side and down; the actual case\'s static solution should reproduce the shift.'))),
  el('div', { class: 'table-wrap' }, el('table', { class: 'data', id: 'table3-data' },
    el('thead', {}, el('tr', {}, el('th', { class: 'l' }, 'Location'), el('th', { class: 'l' }, 'Source'), el('th', {}, 'x (ft)'), el('th', {}, 'y (ft)'), el('th', {}, 'z (ft)'))),
    el('tbody', {}, rows.map(([name, src, p]) => el('tr', {}, el('td', { class: 'l' }, name), el('td', { class: 'l muted' }, src),
      ...(p || [null, null, null]).map((x) => el('td', { class: 'num' }, p ? fmt(x, 6) : (src === 'ours' ? '…' : '—')))))))));
}

function exportCsv() {
  const s = state;
  if (!s?.last) return;
  const rows = [['table', 'column', 'mode', 'paper_hz', 'ours_hz', 'ours_mode', 'diff_pct', 'tolerance', 'status']];
  for (const [table, cols, key] of [[4, TABLE4_COLUMNS, 't4'], [5, TABLE5_COLUMNS, 't5']]) {
    for (const c of cols) {
      s.last[key].comps[c.key].forEach((e, i) => rows.push([table, c.key, i + 1, e.paper, e.ours, e.oursMode ?? '', e.diffPct, e.tol?.text, e.status]));
    }
  }
  const ids = [...TABLE4_COLUMNS, ...TABLE5_COLUMNS].map((c) => `${c.key}: ${s.jobIds[c.key] || '—'}`).join(', ');
  download('scole-tables-4-5.csv', metaLines({
    title: 'Paper Tables 4 and 5 beside this engine (modes jobs, 20 modes, lab preset)', kind: 'modes', jobs: ids,
    scole_version: s.ctx.serverVersion || '', exported: new Date().toISOString() }) + toCsvRows(rows), 'text/csv');
}

function unmount() {
  if (state) state.alive = false;
  state = null;
}

export default { id: 'tables', title: 'Tables', mount, unmount };
