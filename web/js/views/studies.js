// Studies view: a parameter sweep or a Monte Carlo dispersion of any job kind as one "study"
// job (api/kinds/study.hpp): define it from the kind's params (the schema gives the ranges) or
// pick a named example, watch its progress as the cases finish, plot an output against an input
// (a line for a sweep; scatter and histogram for Monte Carlo) and export the table as CSV.
import { el, clear, fmt, download } from '../dom.js';
import { ensureMeta, kindMissing, jobPanel, errorNotice, remountView, numberField } from './common.js';
import { linePlot, plotCard, purge } from '../plot.js';
import { studyCsv } from '../csv.js';
import { paramSchema, unitOf } from '../params.js';
import { writeHash, mountQuery } from '../store.js';

let state = null;

const num = (x) => typeof x === 'number' && Number.isFinite(x);

// Evenly spaced values from a to b (count >= 2), integers when the parameter is one.
export function sweepValues(a, b, count, integer = false) {
  const n = Math.max(1, Math.floor(count));
  const out = [];
  for (let i = 0; i < n; i++) {
    const v = n === 1 ? a : a + ((b - a) * i) / (n - 1);
    out.push(integer ? Math.round(v) : Number(v.toPrecision(12)));
  }
  return integer ? [...new Set(out)] : out;
}

// The numeric parameters of a kind's schema: [{key, prop}].
function numericParams(schema) {
  return Object.entries(schema?.properties || {})
    .filter(([, p]) => p && (p.type === 'number' || p.type === 'integer' || (Array.isArray(p.type) && p.type.includes('number'))))
    .map(([key, prop]) => ({ key, prop }));
}

async function mount(root, ctx) {
  state = { ctx, root, alive: true, plots: [] };
  const s0 = state;
  root.append(el('div', { class: 'view-head' },
    el('div', {}, el('h1', {}, 'Studies'),
      el('p', {}, 'A parameter sweep or a Monte Carlo dispersion of any computation: each case is a job of its own (cached like any job), the study collects the outputs you name into one table with statistics.'))));
  if (!(await ensureMeta(ctx, root, () => remountView(root, ctx, { mount, unmount })))) return;
  if (state !== s0) return;
  if (!ctx.hasKind('study')) {
    root.append(kindMissing(ctx, 'study'));
    return;
  }
  const examples = (ctx.presets?.scenarios || []).filter((s) => s.kind === 'study');
  const kinds = ctx.kinds.filter((k) => k.name !== 'study' && numericParams(k.params_schema).length);
  const example = el('select', { id: 'study-example', 'aria-label': 'Example study' },
    el('option', { value: '' }, 'Custom study (below)'), examples.map((s, i) => el('option', { value: String(i) }, `${s.name.replace(/^study\//, '')}: ${s.summary}`)));
  const kind = el('select', { id: 'study-kind', 'aria-label': 'Kind' }, kinds.map((k) => el('option', { value: k.name }, k.name)));
  const param = el('select', { id: 'study-param', 'aria-label': 'Parameter' });
  const mode = el('select', { id: 'study-mode', 'aria-label': 'Study type' },
    el('option', { value: 'grid' }, 'Sweep (evenly spaced values)'), el('option', { value: 'mc' }, 'Monte Carlo (normal dispersion)'));
  const outputs = el('input', { id: 'study-outputs', type: 'text', placeholder: 'e.g. stable_ranges_deg[0][1], summary.final_energy' });
  // The server's limit on a study's cases (its params_schema), for a sweep's values as for samples.
  const maxCases = ctx.kindInfo('study')?.params_schema?.properties?.monte_carlo?.properties?.samples?.maximum ?? 10000;
  const fields = {
    from: numberField({ id: 'study-from', label: 'From' }),
    to: numberField({ id: 'study-to', label: 'To' }),
    count: numberField({ id: 'study-count', label: 'Values', prop: { type: 'integer', minimum: 1, maximum: maxCases }, value: 8 }),
    samples: numberField({ id: 'study-samples', label: 'Samples', prop: { type: 'integer', minimum: 1, maximum: maxCases }, value: 40 }),
    seed: numberField({ id: 'study-seed', label: 'Seed', prop: { type: 'integer', minimum: 0 }, value: 1 }),
    sigma: numberField({ id: 'study-sigma', label: 'Relative sigma', prop: { type: 'number', minimum: 0, maximum: 10 }, value: 0.05 }),
  };
  const gridRow = el('div', { class: 'row' }, fields.from.node, fields.to.node, fields.count.node);
  const mcRow = el('div', { class: 'row', hidden: true }, fields.samples.node, fields.seed.node, fields.sigma.node);
  const runBtn = el('button', { class: 'btn primary', id: 'study-run', onclick: () => run() }, 'Run study');
  const csvBtn = el('button', { class: 'btn', id: 'study-csv', disabled: true, onclick: () => exportCsv() }, 'Download CSV');
  const panel = jobPanel(ctx, { label: 'Study' });
  const msg = el('div', { id: 'study-msg' });
  const xSel = el('select', { id: 'study-x', 'aria-label': 'Input (x axis)', onchange: () => draw() });
  const ySel = el('select', { id: 'study-y', 'aria-label': 'Output (y axis)', onchange: () => draw() });
  const stats = el('tbody');
  const main = plotCard('Output against input', 'scole-study', { meta: () => ({ caption: caption() }) });
  main.plot.id = 'study-plot';
  const hist = plotCard('Histogram of the output', 'scole-study-histogram', { meta: () => ({ caption: caption() }) });
  hist.plot.id = 'study-histogram';
  hist.card.hidden = true;
  root.append(el('div', { class: 'split' },
    el('section', { class: 'card' }, el('header', { class: 'card-head' }, el('h3', {}, 'Study')),
      el('div', { class: 'card-body' },
        el('div', { class: 'field' }, el('label', { for: 'study-example' }, 'Example'), example),
        el('div', { class: 'row' }, el('div', { class: 'field' }, el('label', { for: 'study-kind' }, 'Computation'), kind),
          el('div', { class: 'field' }, el('label', { for: 'study-param' }, 'Parameter'), param)),
        el('div', { class: 'field' }, el('label', { for: 'study-mode' }, 'Type'), mode),
        gridRow, mcRow,
        el('div', { class: 'field' }, el('label', { for: 'study-outputs' }, 'Outputs (paths into each case\'s result, comma separated)'), outputs),
        el('div', { class: 'row' }, runBtn, csvBtn), panel.node, msg),
      el('div', { class: 'card-body' }, el('div', { class: 'row' },
        el('div', { class: 'field' }, el('label', { for: 'study-x' }, 'x'), xSel), el('div', { class: 'field' }, el('label', { for: 'study-y' }, 'y'), ySel)),
        el('div', { class: 'table-wrap', tabindex: '0', role: 'region', 'aria-label': 'Statistics of the outputs (scrolls sideways)' }, el('table', { class: 'data', id: 'study-stats' },
          el('thead', {}, el('tr', {}, ...['Output', 'n', 'mean', 'std', 'min', 'p50', 'max'].map((h, i) => el('th', { class: i ? '' : 'l' }, h)))), stats)))),
    el('div', { style: { display: 'flex', flexDirection: 'column', gap: '16px' } }, main.card, hist.card)));
  Object.assign(state, { examples, example, kind, param, mode, outputs, fields, gridRow, mcRow, runBtn, csvBtn, panel, msg, xSel, ySel, stats, main, hist });

  const fillParams = () => {
    const schema = ctx.kindInfo(kind.value)?.params_schema;
    clear(param, numericParams(schema).map(({ key, prop }) => el('option', { value: key }, unitOf(prop) ? `${key} (${unitOf(prop)})` : key)));
    fillRange();
  };
  const fillRange = () => {
    const prop = paramSchema(ctx.kindInfo(kind.value)?.params_schema, param.value);
    for (const [k, v] of [['from', prop.minimum], ['to', prop.maximum]]) {
      fields[k].prop = prop;
      fields[k].input.value = num(v) ? String(v) : num(prop.default) ? String(prop.default) : '';
      fields[k].showError('');
    }
  };
  // The base case of a study opened from the address (restoreForm); the form's runs keep it
  // until another computation or an example is chosen.
  const forgetOpenedBase = () => { state.openedBase = null; };
  kind.addEventListener('change', () => { forgetOpenedBase(); fillParams(); });
  param.addEventListener('change', fillRange);
  mode.addEventListener('change', () => { gridRow.hidden = mode.value !== 'grid'; mcRow.hidden = mode.value === 'grid'; });
  example.addEventListener('change', () => {
    forgetOpenedBase();
    const ex = examples[Number(example.value)];
    if (!ex) return;
    const p = ex.spec.params;
    if (p.base?.kind && [...kind.options].some((o) => o.value === p.base.kind)) kind.value = p.base.kind;
    fillParams();
    outputs.value = (p.outputs || []).join(', ');
  });
  fillParams();
  if (kind.value === 'stability') param.value = 'joint_z';
  fillRange();
  outputs.value = kind.value === 'stability' ? 'stable_ranges_deg[0][1]' : '';
  const q = mountQuery('studies');
  if (q.has('job')) openJob(q.get('job'));
}

// The study spec the form describes (or the chosen example's), or null after showing why not.
function specFromForm() {
  const s = state;
  const ex = s.examples[Number(s.example.value)];
  const outs = s.outputs.value.split(',').map((x) => x.trim()).filter(Boolean);
  if (ex && s.example.value !== '') {
    const params = structuredClone(ex.spec.params);
    if (outs.length) params.outputs = outs;
    return { kind: 'study', params };
  }
  if (!outs.length) {
    clear(s.msg, el('div', { class: 'notice error', role: 'alert' }, 'Name at least one output: a path into each case\'s result, e.g. stable_ranges_deg[0][1].'));
    return null;
  }
  const path = `params.${s.param.value}`;
  const base = s.openedBase?.kind === s.kind.value ? structuredClone(s.openedBase) : { kind: s.kind.value, params: {} };
  base.params ??= {};
  if (!s.openedBase && s.kind.value === 'stability') Object.assign(base.params, { step_deg: 2, bending: false });
  if (s.mode.value === 'grid') {
    const a = s.fields.from.check(), b = s.fields.to.check(), n = s.fields.count.check();
    if (a === undefined || b === undefined || n === undefined) return null;
    const values = sweepValues(a, b, n, s.fields.from.prop?.type === 'integer');
    return { kind: 'study', params: { base, grid: { [path]: values }, outputs: outs } };
  }
  const n = s.fields.samples.check(), seed = s.fields.seed.check(), sigma = s.fields.sigma.check();
  if (n === undefined || seed === undefined || sigma === undefined) return null;
  // A parameter without a default (e.g. joint_z) is dispersed about the middle of its range.
  const prop = paramSchema(s.ctx.kindInfo(s.kind.value)?.params_schema, s.param.value);
  const disp = { dist: 'normal', rel_sigma: sigma };
  // (An opened study's base keeps its own value.)
  if (!num(prop.default) && !num(base.params[s.param.value])) {
    const mid = num(prop.minimum) && num(prop.maximum) ? (prop.minimum + prop.maximum) / 2 : 1;
    base.params[s.param.value] = mid;
  }
  return { kind: 'study', params: { base, monte_carlo: { samples: n, seed, dispersions: { [path]: disp } }, outputs: outs } };
}

async function run() {
  const s = state;
  const spec = specFromForm();
  if (!spec) return;
  clear(s.msg);
  s.runBtn.disabled = true;
  s.panel.start('Study');
  try {
    const { job, result } = await s.ctx.runCached(spec, {
      onSubmitted: (id) => { s.panel.submitted(id); writeHash('studies', { job: id }); },
      onUpdate: (j) => s.panel.update(j),
      giveUpMs: 60000,
    });
    if (state !== s) return;
    show(job, result);
  } catch (e) {
    if (state !== s) return;
    s.msg.append(errorNotice(s.ctx, e, () => run()));
  } finally {
    if (state === s) {
      s.panel.done();
      s.runBtn.disabled = false;
    }
  }
}

async function openJob(id) {
  const s = state;
  try {
    const { job, result } = await s.ctx.fetchJob(id);
    if (state !== s || job.kind !== 'study') return;
    show(job, result);
    const left = restoreForm(job.spec);
    if (left) s.msg.append(el('div', { class: 'notice warn', id: 'study-form-note' }, left));
  } catch (e) {
    if (state === s) s.msg.append(errorNotice(s.ctx, e));
  }
}

// The form set to the opened study's spec (the stored, normalized one), so that it can be read
// and run again with changes on the same base case. Returns what the form cannot show (e.g. a
// grid of two parameters, unevenly spaced values, a dispersion of the model), or ''.
export function formFromSpec(spec) {
  const p = spec?.params || {};
  const f = { kind: p.base?.kind, outputs: (p.outputs || []).join(', '), base: p.base };
  const param = (path) => /^params\.([A-Za-z0-9_]+)$/.exec(path || '')?.[1];
  if (p.grid) {
    const entries = Object.entries(p.grid);
    const [path, values] = entries[0] || [];
    f.mode = 'grid';
    const numeric = Array.isArray(values) && values.length > 0 && values.every(num);
    f.param = numeric ? param(path) : undefined;  // the form sweeps numbers only
    if (numeric) Object.assign(f, { from: values[0], to: values[values.length - 1], count: values.length });
    const same = (integer) => {
      const v = sweepValues(f.from, f.to, f.count, integer);
      return v.length === values.length && v.every((x, i) => Math.abs(x - values[i]) <= 1e-9 * Math.max(1, Math.abs(x)));
    };
    const even = numeric && (same(false) || same(true));
    if (entries.length !== 1 || !f.param || !even)
      f.left = `This study's grid (${entries.map(([k, v]) => `${k}: ${Array.isArray(v) ? v.length : '?'} values`).join('; ')}) is not one evenly spaced sweep of a parameter: the form shows ${f.param ? 'its first' : 'none'} of it.`;
  } else if (p.monte_carlo) {
    const mc = p.monte_carlo;
    const entries = Object.entries(mc.dispersions || {});
    const [path, d] = entries[0] || [];
    Object.assign(f, { mode: 'mc', param: param(path), samples: mc.samples, seed: mc.seed, sigma: d?.rel_sigma });
    // The form sets a normal dispersion of one parameter with a relative sigma about the base's value.
    const shown = entries.length === 1 && f.param && d?.dist === 'normal' && num(d?.rel_sigma) && !num(d?.mean);
    const what = ([k, v]) => `${k} (${v?.dist}${num(v?.sigma) ? `, sigma ${v.sigma}` : ''}${num(v?.mean) ? `, mean ${v.mean}` : ''})`;
    if (!shown)
      f.left = `This study disperses ${entries.map(what).join(', ')}: the form sets a normal dispersion of one parameter with a relative sigma about the base case's value, so running it changes the study.`;
  }
  return f;
}

function restoreForm(spec) {
  const s = state;
  const f = formFromSpec(spec);
  if (!f.kind || ![...s.kind.options].some((o) => o.value === f.kind)) return `The form cannot show this study: its computation (${f.kind}) has no numeric parameter here.`;
  s.example.value = '';
  s.kind.value = f.kind;
  s.kind.dispatchEvent(new Event('change'));  // the kind's parameters
  s.openedBase = f.base;
  if (f.param && [...s.param.options].some((o) => o.value === f.param)) {
    s.param.value = f.param;
    s.param.dispatchEvent(new Event('change'));
  }
  if (f.mode) {
    s.mode.value = f.mode;
    s.mode.dispatchEvent(new Event('change'));
  }
  for (const k of ['from', 'to', 'count', 'samples', 'seed', 'sigma'])
    if (num(f[k])) s.fields[k].input.value = String(f[k]);
  s.outputs.value = f.outputs;
  return f.left || '';
}

function show(job, result) {
  const s = state;
  s.job = job;
  s.result = result;
  const st = result.study || {};
  clear(s.xSel, (st.inputs || []).map((p) => el('option', { value: p }, p)));
  clear(s.ySel, (st.outputs || []).map((p) => el('option', { value: p }, p)));
  const c = (x) => el('td', {}, num(x) ? fmt(x, 5) : '—');
  clear(s.stats, Object.entries(result.statistics || {}).map(([k, v]) => el('tr', {}, el('td', { class: 'l' }, k), el('td', {}, String(v.count ?? 0)),
    c(v.mean), c(v.std), c(v.min), c(v.percentiles?.p50), c(v.max))));
  s.csvBtn.disabled = false;
  clear(s.msg, el('div', { class: 'notice', id: 'study-summary' },
    `${st.cases} cases (${st.mode === 'monte_carlo' ? `Monte Carlo, seed ${st.seed}` : 'sweep'}): ${st.succeeded} succeeded, ${st.failed} failed.`,
    (result.failures || []).slice(0, 3).map((f) => el('div', { class: 'small' }, `case ${f.case}: ${f.code}: ${f.message}`))));
  draw();
}

function unitFor(path) {
  const m = /^params\.([A-Za-z0-9_]+)$/.exec(path || '');
  const kind = state.result?.study?.base_kind;
  const u = m ? unitOf(paramSchema(state.ctx.kindInfo(kind)?.params_schema, m[1])) : '';
  return u || 'as in the result';
}

function caption() {
  const s = state;
  const st = s.result?.study || {};
  return [`study job ${s.job?.id || '?'} · ${st.base_kind} · ${st.cases} cases${st.mode === 'monte_carlo' ? ` · seed ${st.seed}` : ''}`];
}

function draw() {
  const s = state;
  if (!s?.result) return;
  const xp = s.xSel.value, yp = s.ySel.value;
  const pts = (s.result.rows || []).filter((r) => r && num(r.inputs?.[xp]) && num(r.outputs?.[yp])).map((r) => [r.inputs[xp], r.outputs[yp]]);
  const mc = s.result.study?.mode === 'monte_carlo';
  if (!mc) pts.sort((a, b) => a[0] - b[0]);
  linePlot(s.main.plot, {
    traces: [{ name: yp, x: pts.map((p) => p[0]), y: pts.map((p) => p[1]), mode: mc ? 'markers' : 'lines+markers' }],
    x: { label: xp, unit: unitFor(xp) }, y: { label: yp, unit: unitFor(yp) }, legend: false, hovermode: 'closest', filename: 'scole-study',
  });
  s.hist.card.hidden = !mc;
  if (mc) {
    linePlot(s.hist.plot, {
      traces: [{ name: yp, type: 'histogram', x: pts.map((p) => p[1]), nbinsx: Math.max(5, Math.round(Math.sqrt(pts.length))) }],
      x: { label: yp, unit: unitFor(yp) }, y: { label: 'cases', unit: 'count' }, legend: false, hovermode: 'closest', filename: 'scole-study-histogram',
    });
  }
}

function exportCsv() {
  const s = state;
  if (!s.result) return;
  const text = studyCsv(s.result, { title: 'SCOLE Lab study', job_id: s.job?.id, spec: s.job?.spec, exported: new Date().toISOString() });
  download(`scole-study-${String(s.job?.id || 'result').slice(0, 12)}.csv`, text, 'text/csv');
}

function unmount() {
  if (state) {
    purge(state.main?.plot);
    purge(state.hist?.plot);
  }
  state = null;
}

export default { id: 'studies', title: 'Studies', mount, unmount };
