// REST client for the SCOLE server: every call has a timeout, and every failure
// becomes an ApiError whose message is plain words a user can act on.

export const DEFAULT_TIMEOUT_MS = 8000;

export class ApiError extends Error {
  constructor(message, { status = 0, code = '', field = '', kind = 'http' } = {}) {
    super(message);
    this.name = 'ApiError';
    this.status = status; // HTTP status, 0 when there was no answer
    this.code = code; // server error code, e.g. "invalid_field"
    this.field = field; // offending field of the request, if the server named one
    this.kind = kind; // 'network' | 'timeout' | 'http' | 'parse' | 'aborted'
  }
  get retryable() {
    return this.kind === 'network' || this.kind === 'timeout' || this.status >= 500;
  }
}

function describeStatus(status) {
  if (status === 404) return 'the server does not know this address';
  if (status === 409) return 'the request conflicts with the current state';
  if (status === 413) return 'the request is too large';
  if (status === 429) return 'the server is busy';
  if (status >= 500) return 'the server failed while handling the request';
  return 'the server refused the request';
}

// A server started with --token wants it on every /api route but /api/health. The dashboard asks
// once, keeps it for this browser tab (sessionStorage) and sends it as a Bearer token.
const TOKEN_KEY = 'scole.apiToken';
function storedToken() {
  try {
    return globalThis.sessionStorage?.getItem(TOKEN_KEY) || '';
  } catch {
    return '';
  }
}
function askForToken() {
  if (typeof globalThis.prompt !== 'function') return '';
  const t = globalThis.prompt('This SCOLE server needs its API token (scole serve --token). Token:') || '';
  try {
    if (t) globalThis.sessionStorage?.setItem(TOKEN_KEY, t);
  } catch {
    /* storage unavailable: the token is used for this request only */
  }
  return t;
}

export async function request(path, opts = {}) {
  try {
    return await requestOnce(path, opts, storedToken());
  } catch (e) {
    if (!(e instanceof ApiError) || e.status !== 401 || opts.noTokenPrompt) throw e;
    const token = askForToken();
    if (!token) throw e;
    return requestOnce(path, opts, token);
  }
}

async function requestOnce(path, { method = 'GET', body, timeoutMs = DEFAULT_TIMEOUT_MS, signal, raw = false } = {}, token = '') {
  const ctl = new AbortController();
  const timer = setTimeout(() => ctl.abort('timeout'), timeoutMs);
  const onOuterAbort = () => ctl.abort('aborted');
  if (signal) {
    if (signal.aborted) ctl.abort('aborted');
    else signal.addEventListener('abort', onOuterAbort, { once: true });
  }
  let res;
  try {
    res = await fetch(path, {
      method,
      headers: {
        Accept: 'application/json',
        ...(body !== undefined ? { 'Content-Type': 'application/json' } : {}),
        ...(token ? { Authorization: `Bearer ${token}` } : {}),
      },
      body: body !== undefined ? JSON.stringify(body) : undefined,
      signal: ctl.signal,
      cache: 'no-store',
    });
  } catch (e) {
    clearTimeout(timer);
    if (signal) signal.removeEventListener('abort', onOuterAbort);
    if (ctl.signal.reason === 'aborted') throw new ApiError('The request was cancelled.', { kind: 'aborted' });
    if (ctl.signal.reason === 'timeout')
      throw new ApiError(`The SCOLE server did not answer within ${Math.round(timeoutMs / 1000)} s. It may be overloaded or stopped.`, { kind: 'timeout' });
    throw new ApiError('Cannot reach the SCOLE server. Check that `scole serve` is running, then retry.', { kind: 'network' });
  }
  let text;
  try {
    text = await res.text();
  } catch (e) {
    throw new ApiError('The connection to the SCOLE server broke while reading its answer.', { kind: 'network', status: res.status });
  } finally {
    clearTimeout(timer);
    if (signal) signal.removeEventListener('abort', onOuterAbort);
  }
  let data = null;
  if (text.length) {
    try {
      data = JSON.parse(text);
    } catch (e) {
      if (res.ok && raw) return text;
      if (res.ok) throw new ApiError(`The server sent an answer that is not JSON (${path}).`, { kind: 'parse', status: res.status });
    }
  }
  if (!res.ok) {
    const err = data && typeof data === 'object' ? data.error || {} : {};
    const msg = typeof err === 'string' ? err : err.message;
    const field = (typeof err === 'object' && err.field) || '';
    let message = msg ? String(msg) : `Request failed: ${describeStatus(res.status)} (HTTP ${res.status}).`;
    if (field && !message.includes(field)) message += ` (field: ${field})`;
    throw new ApiError(message, { status: res.status, code: (typeof err === 'object' && err.code) || '', field, kind: 'http' });
  }
  return data;
}

export const api = {
  health: (opts) => request('/api/health', { timeoutMs: 4000, ...opts }),
  presets: (opts) => request('/api/presets', opts),
  reference: (opts) => request('/api/reference', opts),
  submitJob: (spec, opts) => request('/api/jobs', { method: 'POST', body: spec, ...opts }),
  job: (id, opts) => request(`/api/jobs/${encodeURIComponent(id)}`, opts),
  result: (id, opts) => request(`/api/jobs/${encodeURIComponent(id)}/result`, { timeoutMs: 30000, ...opts }),
  listJobs: (query = {}, opts) => {
    const q = new URLSearchParams();
    for (const [k, v] of Object.entries(query)) if (v !== undefined && v !== null && v !== '') q.set(k, String(v));
    const qs = q.toString();
    return request(`/api/jobs${qs ? `?${qs}` : ''}`, opts);
  },
  cancelJob: (id, opts) => request(`/api/jobs/${encodeURIComponent(id)}`, { method: 'DELETE', ...opts }),
};

export const TERMINAL = new Set(['succeeded', 'failed', 'cancelled']);

const sleep = (ms, signal) =>
  new Promise((resolve, reject) => {
    const t = setTimeout(resolve, ms);
    signal?.addEventListener('abort', () => {
      clearTimeout(t);
      reject(new ApiError('The request was cancelled.', { kind: 'aborted' }));
    }, { once: true });
  });

// Submits a job spec and follows it to the end. onUpdate(job) is called on each poll.
// Resolves with {job, result}; rejects with ApiError when the job fails, is cancelled,
// or the server stays unreachable for longer than `giveUpMs`.
export async function runJob(spec, { onUpdate, onSubmitted, signal, giveUpMs = 20000 } = {}) {
  const created = await api.submitJob(spec, { signal });
  const id = created.id;
  onSubmitted?.(id);
  let job = { id, status: created.status || 'queued', progress: 0, kind: spec.kind };
  onUpdate?.(job);
  let delay = 150;
  let failingSince = 0;
  while (!TERMINAL.has(job.status)) {
    await sleep(delay, signal);
    delay = Math.min(delay * 1.5, 1000);
    try {
      job = await api.job(id, { signal });
      failingSince = 0;
      onUpdate?.(job);
    } catch (e) {
      if (!(e instanceof ApiError) || !e.retryable) throw e;
      failingSince ||= Date.now();
      if (Date.now() - failingSince > giveUpMs) throw e;
    }
  }
  if (job.status === 'failed') {
    const err = job.error;
    const msg = typeof err === 'string' ? err : err?.message;
    throw new ApiError(`The ${job.kind || spec.kind} job failed: ${msg || 'no reason given by the server'}.`, { kind: 'http', code: err?.code || 'job_failed' });
  }
  if (job.status === 'cancelled') throw new ApiError(`The ${job.kind || spec.kind} job was cancelled.`, { kind: 'aborted', code: 'cancelled' });
  const result = await api.result(id, { signal });
  return { job, result };
}

// Job kinds from /api/presets, whatever its exact envelope: returns [{name, summary, params_schema}].
export function kindsFromPresets(presets) {
  if (!presets) return [];
  let list = presets;
  if (!Array.isArray(list)) list = presets.kinds || presets.presets || presets.job_kinds || presets;
  if (Array.isArray(list)) return list.map((k) => (typeof k === 'string' ? { name: k } : { ...k, name: k.name || k.kind || k.id }));
  if (typeof list === 'object') return Object.entries(list).map(([name, v]) => ({ name, ...(typeof v === 'object' ? v : {}) }));
  return [];
}
