// Jobs view: every job on the server with status and progress; cancel, and download
// of each result as JSON or CSV.
import { el, clear, fmt, fmtTime, toDate, download, progressBar } from '../dom.js';
import { ensureMeta, errorNotice } from './common.js';
import { TERMINAL } from '../api.js';
import { resultToCsv } from '../csv.js';
import { paramSchema, unitOf } from '../params.js';
import { writeHash, mountQuery } from '../store.js';

// Where "Open" shows a finished job: the view that draws its kind (the result is re-fetched there).
export function openHref(job) {
  const id = encodeURIComponent(job.id);
  switch (job.kind) {
    case 'modes': return `#/model?job=${id}`;
    case 'stability': return `#/stability?jobs=${id}`;
    case 'maneuver': return `#/maneuver?open=${id}`;
    case 'maneuver-plan': return `#/maneuver?plan=${id}`;
    case 'study': return `#/studies?job=${id}`;
    default: return '';
  }
}

let state = null;
const PAGE = 25;

async function mount(root, ctx) {
  state = { ctx, root, offset: 0, timer: null, alive: true, busy: false };
  const status = el('select', { id: 'jobs-status', 'aria-label': 'Status' }, ['', 'queued', 'running', 'succeeded', 'failed', 'cancelled'].map((v) => el('option', { value: v }, v || 'any status')));
  const kind = el('select', { id: 'jobs-kind', 'aria-label': 'Kind' }, el('option', { value: '' }, 'any kind'));
  const auto = el('input', { type: 'checkbox', id: 'jobs-auto', checked: true });
  const refreshBtn = el('button', { class: 'btn', id: 'jobs-refresh', onclick: () => refresh() }, 'Refresh');
  const selftest = el('button', { class: 'btn', id: 'jobs-selftest', onclick: () => runSelftest() }, 'Run self-test job');
  root.append(el('div', { class: 'view-head' },
    el('div', {}, el('h1', {}, 'Jobs'), el('p', {}, 'Every computation is a job on the server: queued, running, then succeeded, failed or cancelled. Results stay in the server\'s database and can be downloaded here.')),
    el('div', { class: 'row' }, status, kind, el('label', { class: 'row small', for: 'jobs-auto' }, auto, 'auto-refresh'), refreshBtn, selftest)));
  const msg = el('div', {});
  const body = el('tbody');
  const pager = el('div', { class: 'row', style: { justifyContent: 'space-between', padding: '10px 16px' } });
  root.append(msg, el('section', { class: 'card' }, el('div', { class: 'table-wrap' }, el('table', { class: 'data', id: 'jobs-table' },
    el('thead', {}, el('tr', {}, ...['Job', 'Kind', 'Parameters', 'Status', 'Progress', 'Stage', 'Created', 'Duration', ''].map((h, i) => el('th', { class: i < 6 ? 'l' : '' }, h || el('span', { class: 'sr-only' }, 'Actions'))))), body)), pager));
  Object.assign(state, { status, kind, auto, body, pager, msg, selftest });
  status.addEventListener('change', () => { state.offset = 0; writeLink(); refresh(); });
  kind.addEventListener('change', () => { state.offset = 0; writeLink(); refresh(); });
  const q = mountQuery('jobs');
  const s0 = state;
  auto.addEventListener('change', () => schedule());
  if (await ensureMeta(ctx, el('div'), () => {})) {
    for (const k of ctx.kinds) kind.append(el('option', { value: k.name }, k.name));
  }
  if (state !== s0) return;
  if ([...status.options].some((o) => o.value === q.get('status'))) status.value = q.get('status');
  if ([...kind.options].some((o) => o.value === q.get('kind'))) kind.value = q.get('kind');
  selftest.hidden = !ctx.hasKind('selftest');
  writeLink();
  await refresh();
}

function writeLink() {
  const s = state;
  writeHash('jobs', { status: s.status.value, kind: s.kind.value });
}

function schedule() {
  const s = state;
  if (!s) return;
  clearTimeout(s.timer);
  if (s.auto.checked) s.timer = setTimeout(refresh, s.anyActive ? 1000 : 3000);
}

async function refresh() {
  const s = state;
  if (!s) return;
  if (s.busy) { s.again = true; return; }
  s.busy = true;
  s.again = false;
  try {
    const data = await s.ctx.api.listJobs({ status: s.status.value, kind: s.kind.value, limit: PAGE, offset: s.offset });
    if (!s.alive) return;
    clear(s.msg);
    render(data);
  } catch (e) {
    if (!s.alive) return;
    clear(s.msg, errorNotice(s.ctx, e, () => refresh()));
  } finally {
    s.busy = false;
    if (s.alive) { if (s.again) refresh(); else schedule(); }
  }
}

function duration(j) {
  const a = toDate(j.started_at);
  const b = toDate(j.finished_at) || (j.status === 'running' ? new Date() : null);
  if (!a || !b) return '—';
  const ms = b - a;
  return ms < 1000 ? `${ms} ms` : `${fmt(ms / 1000, 3)} s`;
}

function render(data) {
  const s = state;
  const jobs = Array.isArray(data) ? data : data?.jobs || [];
  const total = Number.isFinite(data?.total) ? data.total : jobs.length;
  s.anyActive = jobs.some((j) => !TERMINAL.has(j.status));
  if (!jobs.length) {
    const filtered = s.status.value || s.kind.value;
    const what = [s.status.value, s.kind.value].filter(Boolean).join(' ');
    clear(s.body, el('tr', {}, el('td', { colspan: '9', class: 'empty', id: 'jobs-empty' },
      filtered ? `No ${what} jobs${s.offset ? ' on this page' : ''}.` : 'No jobs yet. Computations started in the other views appear here.')));
  } else {
    clear(s.body, jobs.map((j) => row(j)));
  }
  const first = total ? s.offset + 1 : 0;
  const last = s.offset + jobs.length;
  clear(s.pager,
    el('span', { class: 'small muted' }, `${first}–${last} of ${total} job${total === 1 ? '' : 's'}`),
    el('div', { class: 'row' },
      el('button', { class: 'btn small', disabled: s.offset === 0, onclick: () => { s.offset = Math.max(0, s.offset - PAGE); refresh(); } }, '‹ Newer'),
      el('button', { class: 'btn small', disabled: last >= total, onclick: () => { s.offset += PAGE; refresh(); } }, 'Older ›')));
}

function row(j) {
  const s = state;
  const bar = progressBar(`Progress of job ${String(j.id).slice(0, 12)}`);
  bar.set(j.status === 'succeeded' ? 1 : j.progress || 0, `${Math.round((j.status === 'succeeded' ? 1 : j.progress || 0) * 100)}%`);
  const active = !TERMINAL.has(j.status);
  const err = j.error ? (typeof j.error === 'string' ? j.error : j.error.message || JSON.stringify(j.error)) : '';
  return el('tr', { dataset: { id: String(j.id), status: j.status, kind: j.kind || '' } },
    el('td', { class: 'l mono', title: String(j.id) }, String(j.id).slice(0, 12)),
    el('td', { class: 'l' }, j.kind || '—', j.cached ? el('span', { class: 'badge queued', title: 'Answered from an earlier identical job', style: { marginLeft: '6px' } }, 'cached') : null),
    el('td', { class: 'l small params', title: j.spec ? JSON.stringify(j.spec) : '' }, paramsText(j.spec)),
    el('td', { class: 'l' }, el('span', { class: `badge ${j.status}` }, j.status), err ? el('div', { class: 'small', style: { color: 'var(--bad)', whiteSpace: 'normal', maxWidth: '320px', marginTop: '3px' } }, err) : null),
    el('td', { class: 'l', style: { width: '170px' } }, bar.node),
    el('td', { class: 'l small muted' }, j.stage || ''),
    el('td', { class: 'small' }, fmtTime(j.created_at)),
    el('td', { class: 'small' }, duration(j)),
    el('td', {}, el('div', { class: 'row', style: { justifyContent: 'flex-end', flexWrap: 'nowrap' } },
      active ? el('button', { class: 'btn small danger', onclick: (e) => cancel(j, e.currentTarget) }, 'Cancel') : null,
      j.status === 'succeeded' ? [
        openHref(j) ? el('a', { class: 'btn small primary', href: openHref(j), title: 'Show this result in its view', 'aria-label': `Open job ${String(j.id).slice(0, 12)} in its view` }, 'Open') : null,
        el('button', { class: 'btn small', title: 'Download the result as JSON', onclick: () => fetchResult(j, 'json') }, 'JSON'),
        el('button', { class: 'btn small', title: 'Download the result as CSV', onclick: () => fetchResult(j, 'csv') }, 'CSV'),
      ] : null)));
}

const PARAM_ORDER = ['case', 'joint_z', 'roll_deg', 'roll_from_deg', 'roll_to_deg', 'step_deg', 'count', 'control', 'angle_deg', 'sample_dt_s', 'duration_s', 'R', 'axis', 'steps', 'step_ms'];
const PARAM_FLAGS = ['shape_control', 'gravity_correction']; // booleans worth a word when on (the maneuver's)

// A value's unit as the kind's params_schema declares it (x-unit): "20°", "0.05 s".
function unitSuffix(kind, key) {
  const u = unitOf(paramSchema(state?.ctx?.kindInfo(kind)?.params_schema, key));
  return u === 'deg' ? '°' : u ? ` ${u}` : '';
}

// The parameters that tell jobs apart, most telling first (most booleans left to the tooltip).
function paramsText(spec) {
  if (!spec || typeof spec !== 'object') return '—';
  const p = spec.params || {};
  const keys = Object.keys(p).filter((k) => p[k] !== null && (typeof p[k] === 'number' || typeof p[k] === 'string'));
  keys.sort((a, b) => (PARAM_ORDER.indexOf(a) + 1 || 99) - (PARAM_ORDER.indexOf(b) + 1 || 99));
  const parts = keys.map((k) => `${k} ${typeof p[k] === 'number' ? fmt(p[k], 7) : p[k]}${unitSuffix(spec.kind, k)}`);
  const flags = PARAM_FLAGS.filter((k) => p[k] === true);
  if (p.gain_schedule && typeof p.gain_schedule === 'object') flags.push('gain_schedule');
  if (flags.length) parts.splice(Math.min(parts.length, 1), 0, `+ ${flags.join(' + ')}`);
  if (spec.model?.preset && spec.model.preset !== 'lab') parts.unshift(`model ${spec.model.preset}`);
  const text = parts.join(' · ');
  return text.length > 120 ? `${text.slice(0, 118)}…` : text || "—";
}

async function cancel(j, btn) {
  const s = state;
  btn.disabled = true;
  try {
    await s.ctx.api.cancelJob(j.id);
    s.ctx.toast(`Cancellation of job ${String(j.id).slice(0, 12)} requested.`, 'ok', 3000);
  } catch (e) {
    s.ctx.toast(s.ctx.errorText(e), 'error');
  }
  refresh();
}

async function fetchResult(j, format) {
  const s = state;
  try {
    const r = await s.ctx.api.result(j.id);
    const base = `scole-${j.kind || 'job'}-${j.id}`;
    if (format === 'json') download(`${base}.json`, JSON.stringify(r, null, 1), 'application/json');
    else download(`${base}.csv`, resultToCsv(j.kind, r, { job_id: j.id, spec: j.spec, scole_version: s.ctx.serverVersion || '', created: j.created_at, exported: new Date().toISOString() }), 'text/csv');
  } catch (e) {
    s.ctx.toast(s.ctx.errorText(e), 'error');
  }
}

async function runSelftest() {
  const s = state;
  try {
    await s.ctx.api.submitJob({ kind: 'selftest', params: { steps: 20, step_ms: 150 } });
    refresh();
  } catch (e) {
    s.ctx.toast(s.ctx.errorText(e), 'error');
  }
}

function unmount() {
  if (!state) return;
  state.alive = false;
  clearTimeout(state.timer);
  state = null;
}

export default { id: 'jobs', title: 'Jobs', mount, unmount };
