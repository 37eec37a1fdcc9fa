// Pieces shared by the views: the "server/kind not available" notices and a job panel.
import { el, clear, progressBar } from '../dom.js';
import { fieldProblem } from '../params.js';

// Ensures presets and reference are loaded; otherwise shows a plain-words notice with a
// Retry button into `root` and returns false.
// Re-mounts a view in place (e.g. retrying after the server came back).
export function remountView(root, ctx, view) {
  if (!root) return;
  view.unmount();
  root.replaceChildren();
  view.mount(root, ctx);
}

export async function ensureMeta(ctx, root, retry) {
  if (ctx.presets && ctx.reference) return true;
  const wait = el('div', { class: 'notice', id: 'meta-loading' }, el('span', {}, el('span', { class: 'spinner' }), ' Asking the server for its job kinds and the paper\'s values…'));
  root.append(wait);
  try {
    await ctx.loadMeta();
    wait.remove();
    return true;
  } catch (e) {
    wait.remove();
    root.append(el('div', { class: 'notice error' },
      el('span', {}, `${ctx.errorText(e)} The view needs the server's job kinds and the paper's reference values.`),
      el('button', { class: 'btn small', onclick: retry }, 'Retry')));
    return false;
  }
}

export function kindMissing(ctx, kind) {
  const have = ctx.kinds.map((k) => k.name).join(', ') || 'none';
  return el('div', { class: 'notice warn' },
    `This server does not offer the "${kind}" computation yet (it offers: ${have}). Update and restart \`scole serve\`, then reload.`);
}

// A compact "job in flight" line: progress bar + cancel button.
export function jobPanel(ctx, { label = '' } = {}) {
  const bar = progressBar(label || 'Job progress');
  let jobIds = [];
  const cancel = el('button', { class: 'btn small danger', disabled: true, onclick: async () => {
    if (!jobIds.length) return;
    cancel.disabled = true;
    try {
      await Promise.all(jobIds.map((id) => ctx.api.cancelJob(id)));
    } catch (e) {
      ctx.toast(ctx.errorText(e), 'error');
    }
  } }, 'Cancel');
  const title = el('div', { class: 'small muted' }, label);
  const node = el('div', { class: 'job-panel', hidden: true }, title, el('div', { class: 'job-line' }, bar.node, cancel));
  return {
    node,
    start(text) {
      node.hidden = false;
      jobIds = [];
      title.textContent = text || label;
      bar.node.setAttribute('aria-label', text || label || 'Job progress');
      bar.set(0, 'submitting…');
    },
    submitted(id) {
      jobIds.push(id);
      cancel.disabled = false;
    },
    update(job) {
      const pct = Math.round((job.progress || 0) * 100);
      bar.set(job.progress || 0, `${job.status}${job.stage ? ` · ${job.stage}` : ''} · ${pct}%`);
    },
    done() {
      node.hidden = true;
      cancel.disabled = true;
    },
  };
}

// An error in plain words. Retry only where it can help (no answer, a timeout, a server fault):
// a refused request (400) or a job that failed on its input would fail again.
export function errorNotice(ctx, e, retry) {
  const canRetry = retry && (e?.retryable === true || (e?.retryable === undefined && !(e?.status >= 400 && e?.status < 500)));
  return el('div', { class: 'notice error', role: 'alert' }, el('span', {}, ctx.errorText(e)),
    canRetry ? el('button', { class: 'btn small', onclick: retry }, 'Retry') : null);
}

// A labelled number input built from the parameter's schema (range, unit, integer), with its
// message next to it: check() returns the value, or undefined after showing what is wrong
// (never rounding silently). showError(msg) puts a server's message on the field.
export function numberField({ id, label, prop = {}, value, step, hint, unitInLabel = true }) {
  const unit = typeof prop['x-unit'] === 'string' ? prop['x-unit'] : '';
  const text = unit && unitInLabel ? `${label} (${unit})` : label;
  const attrs = { type: 'number', id, step: step ?? (prop.type === 'integer' ? '1' : 'any'), inputmode: prop.type === 'integer' ? 'numeric' : 'decimal' };
  if (typeof prop.minimum === 'number') attrs.min = String(prop.minimum);
  if (typeof prop.maximum === 'number') attrs.max = String(prop.maximum);
  const input = el('input', attrs);
  if (value !== undefined && value !== null) input.value = String(value);
  const error = el('span', { class: 'field-error', id: `${id}-error`, hidden: true });
  const hintNode = hint ? el('span', { class: 'hint', id: `${id}-hint` }, hint) : null;
  input.setAttribute('aria-describedby', [hintNode ? `${id}-hint` : '', `${id}-error`].filter(Boolean).join(' '));
  const node = el('div', { class: 'field' }, el('label', { for: id }, text), input, hintNode, error);
  const f = {
    node, input, error, prop, label,
    showError(msg) {
      error.textContent = msg || '';
      error.hidden = !msg;
      if (msg) input.setAttribute('aria-invalid', 'true');
      else input.removeAttribute('aria-invalid');
    },
    problem() {
      return fieldProblem(prop, input.value, label);
    },
    check() {
      const msg = f.problem();
      f.showError(msg);
      return msg ? undefined : Number(input.value);
    },
  };
  input.addEventListener('input', () => { if (!error.hidden) f.check(); });
  input.addEventListener('change', () => f.check());
  return f;
}

// Checks several fields; focuses the first bad one. Returns {values} or null.
export function checkFields(fields) {
  let firstBad = null;
  const values = {};
  for (const [key, f] of Object.entries(fields)) {
    if (!f || f.input.disabled) continue;
    const v = f.check();
    if (v === undefined) firstBad ||= f;
    else values[key] = v;
  }
  if (firstBad) {
    firstBad.input.focus();
    return null;
  }
  return { values };
}

// A server's 400 naming "params.<key>": the message goes next to that field when the form has it.
export function showServerFieldError(e, fields) {
  const m = /^params\.([A-Za-z0-9_]+)/.exec(e?.field || '');
  const f = m && fields[m[1]];
  if (!f) return false;
  f.showError(e.message);
  f.input.focus();
  return true;
}

export { el, clear };
