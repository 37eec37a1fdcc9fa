// Model view: the structure in 3D, any eigenmode animated with the paper's FACT scale,
// the static deflection on its own, and a case selector.
import { el, clear, fmt, download } from '../dom.js';
import { ensureMeta, kindMissing, jobPanel, errorNotice, remountView, numberField, showServerFieldError } from './common.js';
import { writeHash, mountQuery } from '../store.js';
import { resultToCsv } from '../csv.js';
import { describeModes, peakTranslation } from '../modeshape.js';
import { GROUP_STYLE, AMPLITUDE_GRADIENT, webglAvailable } from '../style3d.js';
import { paramSchema, schemaDefaults, inputBounds, labelWithUnit, choiceOptions } from '../params.js';

// The cases' labels; which cases exist comes from the modes kind's params_schema.
export const CASE_LABELS = {
  actual: 'Actual (laboratory, gravity + cable)',
  'massless-cable': 'Massless cable',
  'zero-gravity': 'Zero gravity (space)',
  'rigid-antenna': 'Rigid antenna (zero gravity)',
  cantilever: 'Cantilevered appendage',
};

let state = null;

// A structure of one's own: kept in this browser (localStorage) so it survives a reload.
export const CUSTOM_KEY = 'scole.model.custom';
// The example a new user starts from: a 9-ft cantilever tube (the lab mast's section) with a tip
// mass, clamped at node 0 (docs/structure-format.md documents every key).
export const CUSTOM_EXAMPLE = {
  nodes: [[0, 0, 0], [0, 0, 4.5], [0, 0, 9]],
  node_names: { base: 0, tip: 2 },
  members: [
    { from: 'base', to: 1, EI: 1648, GJ: 1263, EA: 3.97e6, mass_per_length: 0.01391, group: 'mast' },
    { from: 1, to: 'tip', EI: 1648, GJ: 1263, EA: 3.97e6, mass_per_length: 0.01391, group: 'mast' },
  ],
  lumped_masses: [{ node: 'tip', mass: 0.05 }],
  supports: ['base'],
};

// Which structure: the lab preset (with its cases), another named preset, or a custom JSON.
function modesSpec({ structure, caseName, roll, count, custom }) {
  if (structure === 'custom') return { kind: 'modes', model: custom, params: { count } };
  const params = { case: structure === 'lab' ? caseName : 'actual', count };
  if (structure === 'lab' && caseName === 'cantilever') params.roll_deg = roll;
  return { kind: 'modes', model: { preset: structure }, params };
}

// The presets the server lists (lab first), then "custom".
function structureOptions(ctx) {
  const models = (ctx.presets?.models || []).filter((m) => m && typeof m.name === 'string');
  const opts = models.map((m) => ({ value: m.name, label: m.name === 'lab' ? 'Laboratory SCOLE (lab)' : `${m.name}: ${m.summary || ''}`.replace(/: $/, '') }));
  if (!opts.some((o) => o.value === 'lab')) opts.unshift({ value: 'lab', label: 'Laboratory SCOLE (lab)' });
  opts.push({ value: 'custom', label: 'Custom structure (JSON)' });
  return opts;
}

// Parses the text area; a syntax error names the line and column.
export function parseCustom(text) {
  try {
    const v = JSON.parse(text);
    if (!v || typeof v !== 'object' || Array.isArray(v)) return { error: 'The structure must be a JSON object {nodes, members, ...}.' };
    return { value: v };
  } catch (e) {
    const m = /position (\d+)/.exec(e.message);
    if (!m) return { error: `Not valid JSON: ${e.message}` };
    const before = text.slice(0, Number(m[1]));
    const line = before.split('\n').length, col = Number(m[1]) - before.lastIndexOf('\n');
    return { error: `Not valid JSON at line ${line}, column ${col}: ${e.message}` };
  }
}

function loadCustomText() {
  try {
    const t = localStorage.getItem(CUSTOM_KEY);
    if (t) return t;
  } catch { /* storage off: start from the example */ }
  return JSON.stringify(CUSTOM_EXAMPLE, null, 2);
}

function saveCustomText(text) {
  try { localStorage.setItem(CUSTOM_KEY, text); } catch { /* storage off or full: the text area keeps it */ }
}

async function mount(root, ctx) {
  state = { ctx, root, scene: null, result: null, selected: null, fact: 0.75, run: 0, sceneMod: null };
  const s0 = state;
  const head = el('div', { class: 'view-head' },
    el('div', {}, el('h1', {}, 'Model'),
      el('p', {}, 'The laboratory SCOLE in its static equilibrium: shuttle plate with its lumped masses, the 10 ft mast, the hexagonal antenna and the 11 ft cable to the universal joint (★). Pick a mode to animate it; FACT scales the deformation as in the paper\'s figures (undeformed shape dashed).')));
  root.append(head);
  if (!(await ensureMeta(ctx, root, () => remountView(root, ctx, { mount, unmount })))) return;
  if (state !== s0) return;
  if (!ctx.hasKind('modes')) root.append(kindMissing(ctx, 'modes'));

  // ---- controls
  const schema = ctx.kindInfo('modes')?.params_schema;
  const defaults = schemaDefaults(schema);
  state.defaults = defaults;
  const cases = choiceOptions(paramSchema(schema, 'case'), CASE_LABELS);
  const structures = structureOptions(ctx);
  const structureSel = el('select', { id: 'model-structure', 'aria-label': 'Structure' }, structures.map((c) => el('option', { value: c.value }, c.label)));
  const customText = el('textarea', { id: 'model-json', rows: '14', spellcheck: 'false', class: 'code',
    'aria-label': 'Custom structure as JSON (ft, slug, lb, s)' });
  customText.value = loadCustomText();
  customText.addEventListener('input', () => saveCustomText(customText.value));
  const customFile = el('input', { type: 'file', id: 'model-json-file', accept: '.json,application/json', 'aria-label': 'Load a structure file' });
  customFile.addEventListener('change', async () => {
    const f = customFile.files?.[0];
    if (!f) return;
    if (f.size > 1024 * 1024) return ctx.toast('The file is larger than the server accepts (1 MiB).', 'error');
    customText.value = await f.text();
    saveCustomText(customText.value);
    compute();
  });
  const customBox = el('div', { class: 'custom-structure', id: 'model-custom', hidden: true },
    el('label', { for: 'model-json' }, 'Structure (JSON: nodes, members, lumped_masses, supports, …; units ft, slug, lb, s)'),
    customText,
    el('div', { class: 'row' }, customFile,
      el('button', { type: 'button', class: 'btn small ghost', id: 'model-json-example', onclick: () => {
        customText.value = JSON.stringify(CUSTOM_EXAMPLE, null, 2);
        saveCustomText(customText.value);
      } }, 'Example')),
    el('p', { class: 'hint small muted' }, 'The format: docs/structure-format.md. The server checks it and names the field of any error.'));
  const caseSel = el('select', { id: 'model-case', 'aria-label': 'Case' }, cases.map((c) => el('option', { value: c.value }, c.label)));
  if (defaults.case !== undefined) caseSel.value = defaults.case;
  const rollF = numberField({ id: 'model-roll', label: 'Roll angle θ', prop: paramSchema(schema, 'roll_deg'), value: defaults.roll_deg ?? 0, step: '1' });
  const roll = rollF.input;
  roll.disabled = true;
  const rollPresets = el('div', { class: 'seg' },
    [0, 180].map((v) => el('button', { type: 'button', onclick: () => { roll.value = String(v); compute(); } }, `${v}°`)));
  const countF = numberField({ id: 'model-count', label: 'Modes', prop: paramSchema(schema, 'count'), value: defaults.count, step: '1' });
  const count = countF.input;
  state.fields = { roll_deg: rollF, count: countF };
  const computeBtn = el('button', { class: 'btn primary', id: 'model-compute', onclick: () => compute() }, 'Compute modes');
  const job = jobPanel(ctx, { label: 'Computing modes' });
  const status = el('div', { class: 'model-status' });
  const modeTable = el('tbody');
  const info = el('div', { class: 'card-body', id: 'model-info' });
  caseSel.addEventListener('change', () => {
    roll.disabled = caseSel.value !== 'cantilever';
    rollPresets.hidden = roll.disabled;
    compute();
  });
  structureSel.addEventListener('change', () => {
    showStructureControls();
    if (structureSel.value !== 'custom') compute();
  });
  rollPresets.hidden = true;
  const controls = el('section', { class: 'card' },
    el('header', { class: 'card-head' }, el('h3', {}, 'Case')),
    el('div', { class: 'card-body' },
      el('div', { class: 'field' }, el('label', { for: 'model-structure' }, 'Structure'), structureSel),
      customBox,
      el('div', { class: 'field', id: 'model-case-field' }, el('label', { for: 'model-case' }, 'Configuration'), caseSel),
      el('div', { class: 'row' }, rollF.node, countF.node),
      el('div', { class: 'row', style: { marginTop: '-4px', marginBottom: '10px' } }, rollPresets,
        el('span', { class: 'hint small muted' }, 'Roll applies to the cantilever case (Table 5: 0° and 180°).')),
      el('div', { class: 'row' }, computeBtn),
      job.node, status),
    // one composite widget: a single tab stop, arrow keys move the selection (roving tabindex)
    el('div', { class: 'mode-list' }, el('table', { class: 'data', id: 'mode-table', role: 'grid', 'aria-label': 'Modes: arrow keys choose the mode shown in 3D' },
      el('thead', {}, el('tr', {}, el('th', {}, '#'), el('th', {}, 'f (Hz)'), el('th', { class: 'l' }, 'Description'))), modeTable)),
    info);

  // ---- viewport
  const viewport = el('div', { class: 'viewport', id: 'model-viewport' });
  const titleBox = el('div', { class: 'overlay mode-title', id: 'mode-title' }, el('div', { class: 'big' }, 'No model yet'), el('div', { class: 'freq muted' }, 'Compute the modes of a case to see the structure.'));
  const factRange = el('input', { type: 'range', id: 'fact', min: '0', max: '3', step: '0.05', value: '0.75', 'aria-label': 'FACT' });
  const factOut = el('output', { for: 'fact' }, '0.75');
  const animBtn = el('button', { class: 'btn small', id: 'anim-toggle', onclick: () => {
    if (!state.scene) return;
    state.scene.setAnimate(!state.scene.animate);
    animBtn.textContent = state.scene.animate ? 'Pause' : 'Animate';
  } }, 'Pause');
  const factHint = el('span', { class: 'small muted', id: 'fact-hint' }, 'peak displacement, ft');
  const factBar = el('div', { class: 'overlay fact-bar' }, el('label', { for: 'fact' }, 'FACT'), factRange, factOut, factHint, animBtn);
  factRange.addEventListener('input', () => {
    state.fact = Number(factRange.value);
    factOut.textContent = fmt(state.fact, 3);
    applyAmplitude();
  });
  const cableBtn = el('button', { class: 'btn small', onclick: () => {
    if (!state.scene) return;
    state.scene.setCableVisible(!state.scene.showCable);
    cableBtn.textContent = state.scene.showCable ? 'Hide cable' : 'Show cable';
    state.scene.fit(state.lastView || 'iso');
  } }, 'Hide cable');
  const colorBtn = el('button', { class: 'btn small', id: 'model-color', 'aria-pressed': 'false', title: 'Colour the structure by the mode\'s amplitude instead of by part', onclick: () => {
    if (!state.scene) return;
    const on = state.scene.colorMode !== 'amplitude';
    state.scene.setColorMode(on ? 'amplitude' : 'part');
    colorBtn.setAttribute('aria-pressed', String(on));
    colorBtn.textContent = on ? 'Colour by part' : 'Colour by amplitude';
    partLegend.hidden = on;
    ampLegend.hidden = !on;
  } }, 'Colour by amplitude');
  const viewBtns = el('div', { class: 'overlay view-buttons' },
    el('div', { class: 'seg' }, [['iso', 'Iso'], ['front', 'x–z'], ['side', 'y–z'], ['top', 'Top']].map(([v, t]) =>
      el('button', { type: 'button', title: `View ${t}`, onclick: () => { state.lastView = v; state.scene?.fit(v); } }, t)),
      el('button', { type: 'button', title: 'Fit the whole structure, cable and ceiling anchor included', onclick: () => state.scene?.fit(state.lastView || 'iso', { withCable: true }) }, 'All')),
    cableBtn, colorBtn,
    el('button', { class: 'btn small', title: 'Save the 3D view as a PNG image', onclick: () => {
      if (!state.scene) return;
      const a = el('a', { href: state.scene.pngDataUrl(), download: `scole-model-${state.caseLabel || 'view'}.png` });
      document.body.append(a); a.click(); a.remove();
    } }, 'Export PNG'));
  const partLegend = el('div', { class: 'legend-parts' },
    ['mast', 'antenna', 'cable'].map((g) => [el('span', { class: 'swatch', style: { background: `#${GROUP_STYLE[g].color.toString(16).padStart(6, '0')}` } }), el('span', {}, GROUP_STYLE[g].label)]),
    el('span', { class: 'swatch', style: { background: '#7c3aed', height: '10px', width: '10px', borderRadius: '50%', marginTop: '3px' } }), el('span', {}, 'Lumped masses'),
    el('span', { style: { color: '#f59e0b', fontSize: '15px', lineHeight: '1' } }, '★'), el('span', {}, 'Universal joint'),
    el('span', { class: 'swatch', style: { background: 'repeating-linear-gradient(90deg,#64748b 0 5px,transparent 5px 8px)' } }), el('span', {}, 'Undeformed'),
    el('span', { style: { color: '#7c2d12', fontWeight: '700', lineHeight: '1' } }, 'g'), el('span', {}, 'Gravity (corner axes)'));
  const ampLegend = el('div', { class: 'legend-amplitude', id: 'model-amp-legend', hidden: true },
    el('span', {}, 'Amplitude |u|'), el('span', { class: 'amp-bar', style: { background: AMPLITUDE_GRADIENT }, role: 'img', 'aria-label': 'colour scale from 0 (dark blue) to the largest displacement (yellow)' }),
    el('span', { class: 'small' }, '0 … max'));
  const legend = el('div', { class: 'overlay legend3d' }, partLegend, ampLegend);
  // A clicked node: its number (index in the result's nodes), names, part, position, amplitude.
  const nodeBox = el('div', { class: 'overlay node-info', id: 'model-node-info', hidden: true, role: 'status' });
  viewport.addEventListener('nodepick', (e) => {
    const info = e.detail;
    nodeBox.hidden = !info;
    if (info) clear(nodeBox, el('span', {}, info.text), el('button', { type: 'button', class: 'btn small ghost', 'aria-label': 'Close the node readout', onclick: () => { nodeBox.hidden = true; } }, '×'));
  });
  const vpCard = el('section', { class: 'card viewport-card' }, viewport, titleBox, viewBtns, legend, nodeBox, factBar);
  root.append(el('div', { class: 'split' }, controls, vpCard));

  Object.assign(state, { structureSel, customText, customBox, cableBtn, caseSel, roll, count, computeBtn, job, status, modeTable, info, viewport, titleBox, factRange, factOut, factHint, animBtn });

  if (!webglAvailable()) {
    clear(viewport, el('div', { class: 'empty' }, 'This browser cannot draw 3D graphics (WebGL is off or unsupported). The mode list and frequencies still work.'));
  } else {
    try {
      state.sceneMod = await import('../scene3d.js');
      state.scene = new state.sceneMod.StructureScene(viewport);
    } catch (e) {
      clear(viewport, errorNotice(ctx, new Error(`the 3D library failed to load (${e.message}); run \`npm ci\` in web/`)));
    }
  }
  if (state !== s0) return;
  // deep link: #/model?case=cantilever&roll=180&mode=6 (mode: 1-based index or "static"); job=ID reopens a job
  const q = mountQuery('model');
  if (structures.some((c) => c.value === q.get('structure'))) structureSel.value = q.get('structure');
  if (cases.some((c) => c.value === q.get('case'))) caseSel.value = q.get('case');
  roll.disabled = caseSel.value !== 'cantilever';
  rollPresets.hidden = roll.disabled;
  if (q.has('roll') && Number.isFinite(Number(q.get('roll')))) roll.value = q.get('roll');
  if (q.has('count') && Number.isFinite(Number(q.get('count')))) count.value = q.get('count');
  state.wantMode = q.get('mode');
  showStructureControls();
  if (q.get('job') && (await openJob(q.get('job')))) return;
  if (state === s0 && ctx.hasKind('modes')) compute();
}

// Jobs view "Open" (and a shared #/model?job=ID): the job's spec fills the form, its result is shown.
async function openJob(id) {
  const s = state;
  try {
    const { job, result } = await s.ctx.fetchJob(id);
    if (state !== s) return true;
    if (job.kind !== 'modes') throw new Error(`job ${id.slice(0, 12)} is a ${job.kind} job, not a modes job`);
    const spec = job.spec || {};
    const p = spec.params || {};
    const preset = spec.model?.preset;
    if (!preset && spec.model && typeof spec.model === 'object') {
      s.structureSel.value = 'custom';
      s.customText.value = JSON.stringify(spec.model, null, 2);
      saveCustomText(s.customText.value);
    } else if (preset && [...s.structureSel.options].some((o) => o.value === preset)) s.structureSel.value = preset;
    if (p.case && [...s.caseSel.options].some((o) => o.value === p.case)) s.caseSel.value = p.case;
    if (p.roll_deg !== undefined) s.roll.value = String(p.roll_deg);
    if (p.count !== undefined) s.count.value = String(p.count);
    showStructureControls();
    s.jobId = id;
    s.lastSpec = spec;
    s.caseLabel = s.structureSel.value !== 'lab' ? s.structureSel.value : s.caseSel.value;
    showResult(result);
    return true;
  } catch (e) {
    if (state === s) clear(s.status, errorNotice(s.ctx, e));
    return false;
  }
}

// The lab's cases apply to the lab only; the text area to a custom structure only.
function showStructureControls() {
  const s = state;
  const structure = s.structureSel.value;
  s.customBox.hidden = structure !== 'custom';
  s.root.querySelector('#model-case-field').hidden = structure !== 'lab';
  const lab = structure === 'lab';
  s.roll.disabled = !lab || s.caseSel.value !== 'cantilever';
  s.fields.roll_deg.showError('');
}

function writeLink() {
  const s = state;
  const q = new URLSearchParams();
  if (s.structureSel.value !== 'lab') q.set('structure', s.structureSel.value);
  else q.set('case', s.caseSel.value);
  if (s.structureSel.value === 'lab' && s.caseSel.value === 'cantilever') q.set('roll', s.roll.value);
  if (s.count.value !== String(s.defaults.count)) q.set('count', s.count.value);
  if (s.selected !== null && s.selected !== undefined) q.set('mode', s.selected === 'static' ? 'static' : String(s.selected + 1));
  if (s.jobId && s.structureSel.value !== 'custom') q.set('job', s.jobId); // a custom text lives in localStorage
  writeHash('model', q);
}


async function compute() {
  const s = state;
  const { ctx } = s;
  if (!ctx.hasKind('modes')) {
    ctx.toast('The server does not offer the "modes" computation yet.', 'error');
    return;
  }
  const structure = s.structureSel.value;
  const caseName = s.caseSel.value;
  const count = s.fields.count.check();
  const roll = structure === 'lab' && caseName === 'cantilever' ? s.fields.roll_deg.check() : Number(s.roll.value);
  if (count === undefined) return s.count.focus();
  if (roll === undefined) return s.roll.focus();
  let custom = null;
  if (structure === 'custom') {
    const parsed = parseCustom(s.customText.value);
    if (parsed.error) {
      clear(s.status, el('div', { class: 'notice error', id: 'model-json-error' }, parsed.error));
      return;
    }
    custom = parsed.value;
  }
  const spec = modesSpec({ structure, caseName, roll, count, custom });
  s.lastSpec = spec;
  const run = ++s.run;
  s.computeBtn.disabled = true;
  clear(s.status);
  const label = structure === 'lab' ? s.caseSel.selectedOptions[0].textContent : s.structureSel.selectedOptions[0].textContent;
  s.job.start(`Computing modes: ${label}${structure === 'lab' && caseName === 'cantilever' ? `, θ = ${roll}°` : ''}`);
  try {
    const { job, result } = await ctx.runCached(spec, { onUpdate: (j) => run === s.run && s.job.update(j), onSubmitted: (id) => s.job.submitted(id) });
    if (run !== s.run || state !== s) return;
    s.jobId = job.id;
    s.caseLabel = structure !== 'lab' ? structure : caseName + (caseName === 'cantilever' ? `-roll${roll}` : '');
    showResult(result);
  } catch (e) {
    if (run !== s.run || state !== s) return;
    if (!showServerFieldError(e, s.fields)) clear(s.status, errorNotice(ctx, e, () => compute()));
  } finally {
    if (run === s.run && state === s) {
      s.job.done();
      s.computeBtn.disabled = false;
    }
  }
}

function hasStatic(result) {
  const d = result.static?.deflection;
  return Array.isArray(d) && d.some((r) => Array.isArray(r) && r.some((x) => Math.abs(x) > 0));
}

function showResult(result) {
  const s = state;
  s.result = result;
  s.descriptions = describeModes(result);
  s.scene?.setModel(result);
  const hasCable = (result.element_groups || []).includes('cable');
  s.cableBtn.disabled = !hasCable;
  s.cableBtn.title = hasCable ? 'Show or hide the suspension cable' : 'No cable in this case';
  s.viewport.dataset.nodes = String((result.nodes || []).length);
  s.viewport.dataset.elements = String((result.elements || []).length);
  // mode list
  const rows = [];
  const st = hasStatic(result);
  rows.push(el('tr', { class: `clickable${st ? '' : ' disabled'}`, tabindex: '-1', 'aria-selected': 'false', dataset: { mode: 'static' }, onclick: () => st && select('static'), onkeydown: (e) => keyNav(e, 'static') },
    el('td', {}, '—'), el('td', { class: 'num muted' }, '—'), el('td', { class: 'desc' }, st ? el('strong', {}, 'Static deflection (Fig. 4)') : el('span', { class: 'muted' }, 'No static deflection in this case'))));
  const modes = result.modes?.length ? result.modes : (result.frequencies_hz || []).map((f, i) => ({ index: i + 1, frequency_hz: f }));
  modes.forEach((m, k) => {
    const unstable = m.stable === false || m.frequency_hz < 0;
    rows.push(el('tr', { class: 'clickable', tabindex: '-1', 'aria-selected': 'false', dataset: { mode: String(k) }, onclick: () => select(k), onkeydown: (e) => keyNav(e, k) },
      el('td', {}, String(m.index ?? k + 1)),
      el('td', { class: `num${unstable ? ' fail' : ''}` }, fmt(m.frequency_hz, 7)),
      el('td', { class: 'desc' }, s.descriptions[k]?.text || '', unstable ? el('span', { class: 'badge failed', style: { marginLeft: '6px' } }, 'unstable') : null)));
  });
  clear(s.modeTable, rows);
  // info
  const t = result.timing_ms || {};
  const stc = result.static || {};
  const paperMc = state.ctx.reference?.locations_table3?.true_mass_center;
  clear(s.info,
    el('h3', { style: { marginBottom: '8px' } }, 'Solution'),
    el('dl', { class: 'kv' },
      el('dt', {}, 'Nodes / elements'), el('dd', {}, `${(result.nodes || []).length} / ${(result.elements || []).length}`),
      stc.converged !== undefined ? [el('dt', {}, 'Static solve'), el('dd', {}, `${stc.converged ? 'converged' : 'NOT converged'}${stc.iterations !== undefined ? `, ${stc.iterations} it.` : ''}`)] : null,
      stc.true_mass_center ? [el('dt', {}, 'True mass centre (ft)'), el('dd', {}, stc.true_mass_center.map((x) => fmt(x, 6)).join(', '))] : null,
      stc.true_mass_center && paperMc ? [el('dt', {}, 'Paper, Table 3 (ft)'), el('dd', {}, paperMc.map((x) => fmt(x, 6)).join(', '))] : null,
      ...(result.shuttle?.lumped_masses || []).map((lm) => [el('dt', {}, `${lm.name} (slug)`), el('dd', {}, `${fmt(lm.mass, 5)} at ${(lm.position || []).map((x) => fmt(x, 4)).join(', ')}`)]),
      t.total !== undefined ? [el('dt', {}, 'Time (ms)'), el('dd', {}, `${fmt(t.total, 4)} total${t.eigen !== undefined ? `, ${fmt(t.eigen, 3)} eigen` : ''}`)] : null),
    el('div', { class: 'row', style: { marginTop: '10px' } },
      el('button', { class: 'btn small ghost', onclick: () => download(`scole-modes-${s.caseLabel}.json`, JSON.stringify(result, null, 1)) }, 'Download JSON'),
      el('button', { class: 'btn small ghost', id: 'model-csv', onclick: () => download(`scole-modes-${s.caseLabel}.csv`, resultToCsv('modes', result, {
        title: `Natural frequencies: ${s.caseLabel}`, job_id: s.jobId || '', spec: s.lastSpec || '', scole_version: s.ctx.serverVersion || '', exported: new Date().toISOString() }), 'text/csv') }, 'Download CSV')));
  // default selection: first elastic mode (first with f > 0.5 Hz), as in the paper's Fig. 5
  let def = modes.findIndex((m) => m.frequency_hz > 0.5);
  if (def < 0) def = 0;
  const want = s.wantMode;
  s.wantMode = null;
  if (want === 'static' && st) def = 'static';
  else if (want && Number(want) >= 1 && Number(want) <= modes.length) def = Number(want) - 1;
  select(modes.length || def === 'static' ? def : (st ? 'static' : null));
}

// Enter/Space selects a row; arrow keys move through the list.
function keyNav(e, which) {
  const tr = e.currentTarget;
  if (e.key === 'Enter' || e.key === ' ') {
    e.preventDefault();
    tr.click();
  } else if (['ArrowDown', 'ArrowUp', 'Home', 'End'].includes(e.key)) {
    e.preventDefault();
    const next = e.key === 'ArrowDown' ? tr.nextElementSibling : e.key === 'ArrowUp' ? tr.previousElementSibling
      : e.key === 'Home' ? tr.parentElement.firstElementChild : tr.parentElement.lastElementChild;
    if (next) {
      next.focus();
      next.click();
    }
  }
}

function select(which) {
  const s = state;
  s.selected = which;
  if (which !== null) writeLink();
  const rows = [...s.modeTable.querySelectorAll('tr')];
  for (const tr of rows) {
    const on = tr.dataset.mode === String(which);
    tr.classList.toggle('selected', on);
    tr.setAttribute('aria-selected', String(on));
    tr.tabIndex = on ? 0 : -1;
  }
  if (!rows.some((tr) => tr.tabIndex === 0) && rows[0]) rows[0].tabIndex = 0;
  const r = s.result;
  const big = s.titleBox.querySelector('.big');
  const sub = s.titleBox.querySelector('.freq');
  if (which === 'static') {
    const d = r.static.deflection;
    const peak = peakTranslation(d);
    s.field = d;
    s.scale = 1; // true scale: FACT multiplies the real deflection
    setFactRange(0, 50, 0.5, 2.5);
    s.factHint.textContent = `× true deflection (peak ${fmt(peak, 3)} ft)`;
    big.textContent = 'Static deflection';
    sub.textContent = `Equilibrium under gravity, peak ${fmt(peak, 4)} ft · FACT ${fmt(s.fact, 3)}`;
    s.titleBox.dataset.mode = 'static';
    s.scene?.setField(d, s.fact * s.scale, { animate: false });
    s.animBtn.disabled = true;
    return;
  }
  const modes = r.modes?.length ? r.modes : null;
  const m = modes?.[which];
  s.animBtn.disabled = false;
  if (!m) {
    big.textContent = `Mode ${which + 1}`;
    sub.textContent = `${fmt(r.frequencies_hz?.[which], 7)} Hz · no shape in the result`;
    s.scene?.setField(null, 0);
    return;
  }
  const peak = peakTranslation(m.shape);
  s.field = m.shape;
  s.scale = peak > 0 ? 1 / peak : 0; // FACT = peak displayed displacement in ft
  if (s.factRange.max !== '3') setFactRange(0, 3, 0.05, 0.75);
  s.factHint.textContent = 'peak displacement, ft';
  const unstable = m.stable === false || m.frequency_hz < 0;
  const d = s.descriptions[which];
  big.textContent = `Mode ${m.index ?? which + 1}${d?.text ? ` · ${d.text}` : ''}`;
  sub.textContent = `${fmt(m.frequency_hz, 7)} Hz${m.eigenvalue !== undefined ? ` · λ = ${fmt(m.eigenvalue, 5)} rad²/s²` : ''}${unstable ? ' · UNSTABLE' : ''} · FACT ${fmt(s.fact, 3)}`;
  s.titleBox.dataset.mode = String(m.index ?? which + 1);
  s.scene?.setField(m.shape, s.fact * s.scale, { animate: !unstable && s.animBtn.textContent === 'Pause', shuttleMotion: m.shuttle_motion || null });
}

function setFactRange(min, max, step, value) {
  const s = state;
  Object.assign(s.factRange, { min: String(min), max: String(max), step: String(step) });
  s.factRange.value = String(value);
  s.fact = value;
  s.factOut.textContent = fmt(value, 3);
}

function applyAmplitude() {
  const s = state;
  s.scene?.setAmplitude(s.fact * (s.scale || 0));
  const sub = s.titleBox.querySelector('.freq');
  sub.textContent = sub.textContent.replace(/FACT [\d.e+-]+$/, `FACT ${fmt(s.fact, 3)}`);
}

function unmount() {
  if (!state) return;
  state.run++;
  state.scene?.dispose();
  state = null;
}

export default { id: 'model', title: 'Model', mount, unmount };
