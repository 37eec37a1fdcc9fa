// Tiny DOM helpers: el('div', {class, onclick, ...}, ...children)
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith('on') && typeof v === 'function') node.addEventListener(k.slice(2), v);
    else if (k === 'class') node.className = v;
    else if (k === 'dataset') Object.assign(node.dataset, v);
    else if (k === 'style' && typeof v === 'object') Object.assign(node.style, v);
    else if (k in node && typeof v !== 'string') node[k] = v;
    else node.setAttribute(k, v === true ? '' : String(v));
  }
  append(node, children);
  return node;
}

function append(node, children) {
  for (const c of children.flat(Infinity)) {
    if (c === null || c === undefined || c === false) continue;
    node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

export function clear(node, ...children) {
  node.replaceChildren();
  append(node, children);
  return node;
}

export function fmt(x, digits = 6) {
  if (x === null || x === undefined || Number.isNaN(x)) return '—';
  if (typeof x !== 'number') return String(x);
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e5 || a < 1e-4) return x.toExponential(Math.max(1, digits - 2));
  return x.toPrecision(digits).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '');
}

export function fmtTime(iso) {
  if (!iso) return '—';
  const d = new Date(typeof iso === 'number' ? iso * (iso < 1e12 ? 1000 : 1) : iso);
  if (Number.isNaN(d.getTime())) return String(iso);
  return d.toLocaleString(undefined, { month: 'short', day: 'numeric', hour: '2-digit', minute: '2-digit', second: '2-digit' });
}

export function toDate(v) {
  if (v === null || v === undefined || v === '') return null;
  const d = new Date(typeof v === 'number' ? v * (v < 1e12 ? 1000 : 1) : v);
  return Number.isNaN(d.getTime()) ? null : d;
}

export function download(filename, text, type = 'application/json') {
  const blob = new Blob([text], { type });
  const url = URL.createObjectURL(blob);
  const a = el('a', { href: url, download: filename, style: { display: 'none' } });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

// Progress bar: returns {node, set(fraction, text)}
export function progressBar(name = 'Progress') {
  const fill = el('div', { class: 'progress-fill' });
  const label = el('span', { class: 'progress-label', 'aria-hidden': 'true' });
  const node = el('div', { class: 'progress', role: 'progressbar', 'aria-label': name, 'aria-valuemin': '0', 'aria-valuemax': '100' }, fill, label);
  return {
    node,
    set(frac, text = '') {
      const p = Math.max(0, Math.min(1, Number(frac) || 0));
      fill.style.width = `${(p * 100).toFixed(1)}%`;
      node.setAttribute('aria-valuenow', (p * 100).toFixed(0));
      if (text) node.setAttribute('aria-valuetext', text);
      label.textContent = text;
    },
  };
}
