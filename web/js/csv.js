// Job results as CSV (pure: no DOM). Known kinds get a tidy table; anything else a
// two-column path,value listing of every scalar in the result.

function cell(v) {
  if (v === null || v === undefined) return '';
  if (typeof v === 'number') return Number.isFinite(v) ? String(v) : '';
  if (typeof v === 'boolean') return v ? 'true' : 'false';
  const s = typeof v === 'string' ? v : JSON.stringify(v);
  return /[",\n\r]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

export function toCsvRows(rows) {
  return rows.map((r) => r.map(cell).join(',')).join('\n') + '\n';
}

function modesCsv(r) {
  const modes = Array.isArray(r.modes) && r.modes.length
    ? r.modes
    : (r.frequencies_hz || []).map((f, i) => ({ index: i + 1, frequency_hz: f, eigenvalue: r.eigenvalues?.[i] }));
  const rows = [['mode', 'frequency_hz', 'eigenvalue_rad2_per_s2', 'stable', 'description']];
  modes.forEach((m, i) => rows.push([m.index ?? i + 1, m.frequency_hz, m.eigenvalue, m.stable, m.description]));
  return toCsvRows(rows);
}

function stabilityCsv(r) {
  const n = r.roll_deg.length;
  const ne = Math.max(0, ...(r.eigenvalues || []).map((e) => (Array.isArray(e) ? e.length : 0)));
  const nb = Math.max(0, ...(r.bending_hz || []).map((e) => (Array.isArray(e) ? e.length : 0)));
  const head = ['roll_deg'];
  for (let k = 0; k < ne; k++) head.push(`eigenvalue_${k + 1}_rad2_per_s2`);
  for (let k = 0; k < nb; k++) head.push(`bending_${k + 1}_hz`);
  head.push('stable');
  const rows = [head];
  for (let i = 0; i < n; i++) {
    const row = [r.roll_deg[i]];
    for (let k = 0; k < ne; k++) row.push(r.eigenvalues?.[i]?.[k]);
    for (let k = 0; k < nb; k++) row.push(r.bending_hz?.[i]?.[k]);
    row.push(r.stable?.[i]);
    rows.push(row);
  }
  return toCsvRows(rows);
}

function flatten(value, path, out) {
  if (Array.isArray(value)) value.forEach((v, i) => flatten(v, `${path}[${i}]`, out));
  else if (value && typeof value === 'object') for (const [k, v] of Object.entries(value)) flatten(v, path ? `${path}.${k}` : k, out);
  else out.push([path, value]);
  return out;
}

export function resultToCsv(kind, result) {
  if (result && typeof result === 'object') {
    if ((kind === 'modes' || (!kind && result.frequencies_hz)) && (result.modes || result.frequencies_hz)) return modesCsv(result);
    if ((kind === 'stability' || (!kind && result.roll_deg)) && Array.isArray(result.roll_deg)) return stabilityCsv(result);
  }
  return toCsvRows([['path', 'value'], ...flatten(result, '', [])]);
}
