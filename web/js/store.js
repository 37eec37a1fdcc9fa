// What a view keeps between visits (pure apart from localStorage/location): its state lives in
// the URL (shareable: job ids and selections) and in localStorage (the last picture of each view),
// keyed by job ids; the results themselves are re-fetched from /api/jobs/{id}/result.

export function load(key, fallback = null) {
  try {
    const t = globalThis.localStorage?.getItem(key);
    return t ? JSON.parse(t) : fallback;
  } catch {
    return fallback;
  }
}

export function save(key, value) {
  try {
    if (value === null || value === undefined) globalThis.localStorage?.removeItem(key);
    else globalThis.localStorage?.setItem(key, JSON.stringify(value));
  } catch {
    /* storage off or full: the URL still carries the state */
  }
}

// The query of a "#/view?a=1" hash.
export function hashQuery(hash = globalThis.location?.hash || '') {
  return new URLSearchParams(hash.split('?')[1] || '');
}

// Rewrites the address bar for the view without a navigation (no hashchange) and remembers the
// query, so that the navigation link "#/view" brings the same picture back.
export function writeHash(view, query) {
  const q = query instanceof URLSearchParams ? query : new URLSearchParams(query || {});
  for (const [k, v] of [...q.entries()]) if (v === '' || v === 'undefined' || v === 'null') q.delete(k);
  const s = q.toString().replace(/%2C/gi, ','); // job id lists stay readable
  globalThis.history?.replaceState(null, '', `#/${view}${s ? `?${s}` : ''}`);
  save(`scole.${view}.query`, s);
}

// The query a view mounts with: the address bar's, else the one it last wrote.
export function mountQuery(view) {
  const q = hashQuery();
  if ([...q.keys()].length) return q;
  return new URLSearchParams(load(`scole.${view}.query`, '') || '');
}

export const idList = (s) => String(s || '').split(',').map((x) => x.trim()).filter(Boolean);
