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
const jobCache = new Map(); // job id -> Promise<{job,result}>
const listeners = new Set();
let metaPromise = null;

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
  // A finished job and its result by id (a link, a reload, "Open" in Jobs): {job, result}.
  fetchJob(id) {
    if (!jobCache.has(id)) {
      const p = (async () => {
        const job = await api.job(id);
        if (job.status !== 'succeeded') throw new ApiError(`Job ${String(id).slice(0, 12)} is ${job.status}; only a finished job's result can be shown.`, { status: 409, kind: 'http' });
        return { job, result: await api.result(id) };
      })().catch((e) => {
        jobCache.delete(id);
        throw e;
      });
      jobCache.set(id, p);
    }
    return jobCache.get(id);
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
  // Presets and reference, loaded once (views and the health check share one request).
  loadMeta() {
    if (this.presets && this.reference) return Promise.resolve(this);
    if (!metaPromise) {
      metaPromise = Promise.all([api.presets(), api.reference()]).then(([presets, reference]) => {
        this.presets = presets;
        this.kinds = kindsFromPresets(presets);
        this.reference = reference;
        return this;
      }).finally(() => {
        metaPromise = null;
      });
    }
    return metaPromise;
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
    ctx.serverVersion = v || '';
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
// An address that names no view: say so (and offer the views) instead of showing another one.
const notFound = {
  id: 'not-found',
  title: 'Not found',
  mount(root) {
    const id = location.hash.replace(/^#\/?/, '').split('?')[0];
    root.append(el('div', { class: 'view-head' }, el('div', {}, el('h1', {}, 'Page not found'))),
      el('div', { class: 'notice warn', id: 'not-found' },
        el('span', {}, `There is no view called "${id}". The views are: `,
          views.map((v, i) => [i ? ', ' : '', el('a', { href: `#/${v.id}` }, v.title)]), '.')));
  },
  unmount() {},
};

function route(event) {
  // The address the user navigated to wins: a view's late replaceState (a result arriving as a
  // link is followed) can rewrite location.hash before this hashchange is dispatched.
  const target = event?.newURL ? new URL(event.newURL).hash : location.hash;
  if (target !== location.hash) history.replaceState(null, '', target || location.pathname + location.search);
  const raw = target.replace(/^#\/?/, '').split('?')[0];
  const id = raw || views[0].id;
  const view = views.find((v) => v.id === id) || notFound;
  try {
    current?.view.unmount?.();
  } catch (e) {
    console.warn('unmount failed', e);
  }
  setMenu(false);
  for (const a of nav.querySelectorAll('a')) {
    a.classList.toggle('active', a.dataset.view === view.id);
    if (a.dataset.view === view.id) a.setAttribute('aria-current', 'page');
    else a.removeAttribute('aria-current');
  }
  const root = el('div', { class: `view view-${view.id}` });
  main.replaceChildren(root);
  document.title = `${view.title} · SCOLE Lab`;
  current = { view, root };
  Promise.resolve(view.mount(root, ctx)).catch((e) => {
    root.append(el('div', { class: 'notice error' }, ctx.errorText(e)));
  });
}

// Phone layout: the navigation collapses behind a menu button.
const menuBtn = document.getElementById('nav-toggle');
function setMenu(open) {
  if (!menuBtn) return;
  menuBtn.setAttribute('aria-expanded', String(open));
  document.body.classList.toggle('menu-open', open);
}

function buildNav() {
  for (const v of views) nav.append(el('a', { href: `#/${v.id}`, dataset: { view: v.id } }, v.title));
  menuBtn?.addEventListener('click', () => setMenu(menuBtn.getAttribute('aria-expanded') !== 'true'));
  document.addEventListener('keydown', (e) => e.key === 'Escape' && setMenu(false));
}

// The shell and the view render at once; the views wait for the server's metadata themselves.
function start() {
  buildNav();
  window.addEventListener('hashchange', route);
  route();
  document.body.dataset.ready = 'true';
  checkHealth();
}

start();
