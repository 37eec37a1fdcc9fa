// Pieces shared by the views: the "server/kind not available" notices and a job panel.
import { el, clear, progressBar } from '../dom.js';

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
  try {
    await ctx.loadMeta();
    return true;
  } catch (e) {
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
  const bar = progressBar();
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

export function errorNotice(ctx, e, retry) {
  return el('div', { class: 'notice error' }, el('span', {}, ctx.errorText(e)),
    retry ? el('button', { class: 'btn small', onclick: retry }, 'Retry') : null);
}

export { el, clear };
