// Dashboard shell: navigation, server status, shared context. Views live in views/.
import { api, kindsFromPresets, runJob, ApiError } from './api.js';
import { el, clear } from './dom.js';
import views from './views/index.js';

const nav = document.getElementById('nav');
const main = document.getElementById('view');
const banner = document.getElementById('banner');
const statusBox = document.getElementById('server-status');
const toasts = document.getElementById('toasts');

// ---- shared context handed to every view -------------------------------------------
const resultCache = new Map(); // JSON(spec) -> Promise<{job,result}>
const listeners = new Set();

export const ctx = {
  api,
  presets: null,
  kinds: [],
  reference: null,
  online: null,
  hasKind(name) {
    return this.kinds.some((k) => k.name === name);
  },
  kindInfo(name) {
    return this.kinds.find((k) => k.name === name) || null;
  },
  // Runs a job once per spec for this page session; later callers share the result.
  runCached(spec, opts = {}) {
    const key = JSON.stringify(spec);
    if (opts.force) resultCache.delete(key);
    if (!resultCache.has(key)) {
      const p = runJob(spec, opts).catch((e) => {
        resultCache.delete(key);
        throw e;
      });
      resultCache.set(key, p);
      return p;
    }
    return resultCache.get(key);
  },
  cachedResult(spec) {
    return resultCache.get(JSON.stringify(spec)) || null;
  },
  toast(message, kind = 'info', ms = 6000) {
    const t = el('div', { class: `toast ${kind}`, role: kind === 'error' ? 'alert' : 'status' }, message,
      el('button', { class: 'toast-close', 'aria-label': 'Dismiss', onclick: () => t.remove() }, '×'));
    toasts.append(t);
    if (ms) setTimeout(() => t.remove(), ms);
  },
  // Turns anything thrown into a sentence for the user.
  errorText(e) {
    if (e instanceof ApiError) return e.message;
    return `Something went wrong in the dashboard: ${e?.message || e}`;
  },
  onServerChange(fn) {
    listeners.add(fn);
    return () => listeners.delete(fn);
  },
  async loadMeta() {
    const [presets, reference] = await Promise.all([api.presets(), api.reference()]);
    this.presets = presets;
    this.kinds = kindsFromPresets(presets);
    this.reference = reference;
    return this;
  },
};
window.scole = ctx; // handy from the browser console and for the browser tests

// ---- server status ---------------------------------------------------------------------
function setStatus(online, text) {
  const changed = ctx.online !== online;
  ctx.online = online;
  statusBox.classList.toggle('online', online === true);
  statusBox.classList.toggle('offline', online === false);
  statusBox.querySelector('.text').textContent = text;
  if (online === false) {
    clear(banner,
      el('span', {}, 'The SCOLE server cannot be reached. Results already on screen stay visible; new computations will wait until it is back.'),
      el('button', { class: 'btn small', onclick: () => checkHealth(true) }, 'Retry now'));
    banner.hidden = false;
  } else banner.hidden = true;
  if (changed) listeners.forEach((fn) => fn(online));
}

let healthTimer = null;
async function checkHealth(manual = false) {
  clearTimeout(healthTimer);
  try {
    const h = await api.health();
    const v = h && (h.version || h.scole_version);
    setStatus(true, v ? `Server ${v}` : 'Server online');
    if (!ctx.presets) await ctx.loadMeta().catch(() => {});
  } catch (e) {
    setStatus(false, 'Server unreachable');
    if (manual) ctx.toast(ctx.errorText(e), 'error');
  }
  healthTimer = setTimeout(checkHealth, ctx.online ? 10000 : 4000);
}

// ---- routing -------------------------------------------------------------------------
let current = null;
function route() {
  const id = (location.hash.replace(/^#\/?/, '').split('?')[0] || views[0].id);
  const view = views.find((v) => v.id === id) || views[0];
  if (current?.view === view) return;
  try {
    current?.view.unmount?.();
  } catch (e) {
    console.warn('unmount failed', e);
  }
  for (const a of nav.querySelectorAll('a')) a.classList.toggle('active', a.dataset.view === view.id);
  const root = el('div', { class: `view view-${view.id}` });
  main.replaceChildren(root);
  document.title = `${view.title} · SCOLE Lab`;
  current = { view, root };
  Promise.resolve(view.mount(root, ctx)).catch((e) => {
    root.append(el('div', { class: 'notice error' }, ctx.errorText(e)));
  });
}

function buildNav() {
  for (const v of views) nav.append(el('a', { href: `#/${v.id}`, dataset: { view: v.id } }, v.title));
}

async function start() {
  buildNav();
  await checkHealth();
  if (ctx.online && !ctx.presets) {
    try {
      await ctx.loadMeta();
    } catch (e) {
      ctx.toast(ctx.errorText(e), 'error');
    }
  }
  window.addEventListener('hashchange', route);
  route();
  document.body.dataset.ready = 'true';
}

start();
