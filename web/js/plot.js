// Plot helpers on top of Plotly (vendor/plotly.min.js, a global). Every axis carries
// its unit: axis titles are built from {label, unit} and a missing unit is an error.
import { el } from './dom.js';
import { zip, dataUrlBytes } from './zip.js';

export const PALETTE = ['#2563eb', '#dc2626', '#059669', '#d97706', '#7c3aed', '#0891b2', '#db2777', '#4b5563'];
// Overlaid runs: as many distinct colours as runs can be kept (no colour is ever shared).
export const RUN_COLORS = [...PALETTE, '#65a30d', '#9f1239', '#0f766e', '#a16207'];

// The page's theme colours (light or dark, prefers-color-scheme) for the plots.
function theme() {
  const cs = typeof getComputedStyle === 'function' ? getComputedStyle(document.documentElement) : null;
  const v = (name, d) => (cs?.getPropertyValue(name) || '').trim() || d;
  return { panel: v('--panel', '#ffffff'), ink: v('--ink', '#1f2937'), grid: v('--plot-grid', '#e5e7eb'), line: v('--line-2', '#9ca3af') };
}
const FONT = 'Inter, "Segoe UI", system-ui, -apple-system, sans-serif';

export function plotlyAvailable() {
  return typeof window !== 'undefined' && typeof window.Plotly === 'object';
}

// Plotly (4.8 MB) is loaded on first use, so the shell and the 3D view never wait for it.
let plotlyPromise = null;
export function loadPlotly() {
  if (plotlyAvailable()) return Promise.resolve(window.Plotly);
  if (!plotlyPromise) {
    plotlyPromise = new Promise((resolve, reject) => {
      const s = document.createElement('script');
      s.src = 'vendor/plotly.min.js';
      s.async = true;
      s.onload = () => (plotlyAvailable() ? resolve(window.Plotly) : reject(new Error('plotly did not initialise')));
      s.onerror = () => reject(new Error('vendor/plotly.min.js could not be loaded'));
      document.head.append(s);
    }).catch((e) => {
      plotlyPromise = null;
      throw e;
    });
  }
  return plotlyPromise;
}

export function axisTitle({ label, unit }) {
  if (!unit) throw new Error(`axis "${label}" has no unit`);
  return `${label} (${unit})`;
}

function axis(spec, extra = {}) {
  const th = theme();
  return {
    title: { text: axisTitle(spec), font: { size: 13 } },
    zeroline: false,
    gridcolor: th.grid,
    linecolor: th.line,
    mirror: true,
    ticks: 'outside',
    tickcolor: th.line,
    automargin: true,
    ...extra,
  };
}

// Shaded vertical bands, e.g. stable roll ranges: [[a,b],...]
export function bands(ranges, { color = 'rgba(16,185,129,0.13)', xref = 'x', yref = 'paper' } = {}) {
  return (ranges || []).map(([a, b]) => ({
    type: 'rect', xref, yref, x0: a, x1: b, y0: 0, y1: 1,
    fillcolor: color, line: { width: 0 }, layer: 'below',
  }));
}

// The paper's published values drawn in a figure (a line, a label or a trace) carry the name
// 'paper', so that the figure's "Paper" toggle shows or hides them together.
export const PAPER_ITEM = 'paper';
export const paperItem = (item) => ({ ...item, name: PAPER_ITEM });
const isPaper = (item) => item?.name === PAPER_ITEM || item?.meta === PAPER_ITEM;
const paperShown = (node) => node._showPaper !== false;

// Applies the node's Paper setting to a drawn figure (no redraw of the data).
function applyPaperVisibility(node) {
  if (!plotlyAvailable() || !node._fullLayout) return;
  const show = paperShown(node);
  const upd = {};
  (node.layout.shapes || []).forEach((sh, i) => { if (isPaper(sh)) upd[`shapes[${i}].visible`] = show; });
  (node.layout.annotations || []).forEach((a, i) => { if (isPaper(a)) upd[`annotations[${i}].visible`] = show; });
  const traces = (node.data || []).map((t, i) => (isPaper(t) ? i : -1)).filter((i) => i >= 0);
  if (Object.keys(upd).length) window.Plotly.relayout(node, upd);
  if (traces.length) window.Plotly.restyle(node, { visible: show }, traces);
}

export function hline(y, { color = '#6b7280', dash = 'dot', xref = 'paper', yref = 'y' } = {}) {
  return { type: 'line', xref, yref, x0: 0, x1: 1, y0: y, y1: y, line: { color, width: 1, dash } };
}

export function vline(x, { color = '#6b7280', dash = 'dash', xref = 'x', yref = 'paper' } = {}) {
  return { type: 'line', xref, yref, x0: x, x1: x, y0: 0, y1: 1, line: { color, width: 1.2, dash } };
}

// Draws (or redraws) a line plot. x/y: {label, unit, extra}; y2 (optional): a second
// y-axis on the right, for traces with yaxis: 'y2'.
// hovermode: 'x unified' (one readout of every curve at the cursor's x: time histories, sweeps) or
// 'closest' (phase portraits).
export async function linePlot(node, { traces, x, y, y2, title, shapes = [], annotations = [], filename = 'scole-plot', legend = true, legendRight = false, height, hovermode = 'x unified' }) {
  const gen = (node._plotGen = (node._plotGen || 0) + 1);
  node.dataset.points = '0';
  if (!plotlyAvailable()) {
    node.replaceChildren(el('div', { class: 'empty' }, el('span', { class: 'spinner' }), ' Loading the plotting library…'));
    try {
      await loadPlotly();
    } catch (e) {
      if (gen === node._plotGen) node.replaceChildren(el('div', { class: 'notice error' }, `The plotting library could not be loaded (${e.message}). If web/vendor is missing, run \`npm ci\` in web/ on the server machine; then reload.`));
      return null;
    }
    if (gen !== node._plotGen) return null; // a newer drawing of this node superseded this one
    window.Plotly.purge(node);
    node.replaceChildren();
  }
  const th = theme();
  const layout = {
    title: title ? { text: title, font: { size: 14 }, x: 0.02, xanchor: 'left' } : undefined,
    font: { family: FONT, size: 12, color: th.ink },
    paper_bgcolor: th.panel,
    plot_bgcolor: th.panel,
    margin: { l: 64, r: 16, t: title ? 40 : 24, b: 52 },
    xaxis: axis(x, x.extra),
    yaxis: axis(y, y.extra),
    shapes: shapes.map((sh) => (isPaper(sh) ? { ...sh, visible: paperShown(node) } : sh)),
    annotations: annotations.map((a) => (isPaper(a) ? { ...a, visible: paperShown(node) } : a)),
    showlegend: legend,
    // below the x-axis title (automargin makes room), or at the right for long lists
    legend: legendRight ? { orientation: 'v', x: 1.02, xanchor: 'left', y: 1, yanchor: 'top', font: { size: 11 } }
      : { orientation: 'h', x: 0, y: -0.28, yanchor: 'top', yref: 'paper', font: { size: 11 } },
    hovermode,
    height,
    autosize: true,
  };
  if (y2) layout.yaxis2 = axis(y2, { overlaying: 'y', side: 'right', mirror: false, showgrid: false, ...y2.extra });
  const config = {
    responsive: true,
    displaylogo: false,
    modeBarButtonsToRemove: ['lasso2d', 'select2d'],
    toImageButtonOptions: { format: 'png', filename, scale: 2 },
  };
  const styled = traces.map((t, i) => {
    const line = { width: 2, color: PALETTE[i % PALETTE.length], ...(t.line || {}) };
    const styledTrace = { type: 'scatter', mode: 'lines', ...t, line, marker: { color: line.color, size: 5, ...(t.marker || {}) } };
    if (isPaper(t)) styledTrace.visible = paperShown(node);
    return styledTrace;
  });
  await window.Plotly.react(node, styled, layout, config);
  // the toolbar's buttons are links with a tooltip only: give them their names
  for (const b of node.querySelectorAll('.modebar-btn')) {
    if (b.dataset.title) b.setAttribute('aria-label', b.dataset.title);
    b.setAttribute('role', 'button');
  }
  if (!node._scoleResize && typeof ResizeObserver !== 'undefined') {
    // Plotly's "responsive" follows the window only; follow the card as well.
    let pending = 0;
    node._scoleResize = new ResizeObserver(() => {
      cancelAnimationFrame(pending);
      pending = requestAnimationFrame(() => node.isConnected && node._fullLayout && window.Plotly.Plots.resize(node));
    });
    node._scoleResize.observe(node);
  }
  node.dataset.traces = String(styled.length);
  const paperItems = shapes.filter(isPaper).length + annotations.filter(isPaper).length + styled.filter(isPaper).length;
  node.dataset.paperItems = String(paperItems);
  node._paperToggle?.(paperItems > 0);
  node.dataset.points = String(styled.reduce((n, t) => n + (t.x ? t.x.length : 0), 0));
  return node;
}

// A report-ready copy of a drawn plot: title on top, legend at the right, and under the plot a
// caption (job id, kind, key params...), as {data, layout} for Plotly.toImage.
export function figureForExport(node, { title = '', caption = [] } = {}, { width = 1100, height = 640 } = {}) {
  const lines = (Array.isArray(caption) ? caption : [caption]).filter(Boolean);
  const lay = node.layout || {};
  const top = title ? 56 : 24;
  const bottom = 70 + 17 * lines.length;
  const plotH = height - top - bottom;
  const layout = {
    ...lay,
    width, height, autosize: false,
    paper_bgcolor: '#ffffff', plot_bgcolor: '#ffffff',
    font: { ...(lay.font || {}), color: '#1f2937' },
    title: title ? { text: title, font: { size: 17 }, x: 0.01, xanchor: 'left', y: 0.985, yanchor: 'top' } : undefined,
    margin: { l: 74, r: lay.showlegend === false ? 30 : 250, t: top, b: bottom },
    legend: { orientation: 'v', x: 1.02, xanchor: 'left', y: 1, yanchor: 'top', font: { size: 11 } },
    annotations: [...(lay.annotations || []), ...lines.map((text, i) => ({
      xref: 'paper', yref: 'paper', x: 0, xanchor: 'left', y: -(bottom - 8 - 17 * (lines.length - 1 - i)) / plotH, yanchor: 'bottom',
      text, showarrow: false, align: 'left', font: { size: 11, color: '#374151' },
    }))],
  };
  for (const k of ['xaxis', 'yaxis', 'yaxis2']) if (lay[k]) layout[k] = { ...lay[k], gridcolor: '#e5e7eb', linecolor: '#9ca3af', tickcolor: '#9ca3af', automargin: false };
  return { data: node.data, layout };
}

export function downloadUrl(href, filename) {
  const a = el('a', { href, download: filename, style: { display: 'none' } });
  document.body.append(a);
  a.click();
  a.remove();
}

// Saves the plot as PNG or SVG with its title and caption.
export async function exportFigure(node, format, filename, meta = {}) {
  if (!plotlyAvailable() || !node || !node.data) return false;
  const fig = figureForExport(node, meta);
  const url = await window.Plotly.toImage(fig, { format, width: fig.layout.width, height: fig.layout.height, scale: format === 'png' ? 2 : 1 });
  downloadUrl(url, `${filename}.${format}`);
  return true;
}

export function exportPng(node, filename, meta) {
  return exportFigure(node, 'png', filename, meta);
}

export function purge(node) {
  if (!node) return;
  node._scoleResize?.disconnect();
  node._scoleResize = null;
  if (plotlyAvailable()) window.Plotly.purge(node);
}

// A titled card holding a plot with its own PNG and SVG buttons. meta() (optional) gives the
// caption lines of the exported figure: [job id and kind, key params, ...].
export function plotCard(title, filename, { subtitle, meta } = {}) {
  const plot = el('div', { class: 'plot' });
  const card = el('section', { class: 'card plot-card' });
  const save = (format) => {
    const head = card.querySelector('h3')?.textContent || title;
    const m = typeof meta === 'function' ? meta() : meta || {};
    if (!plot.data) return;
    exportFigure(plot, format, filename, { title: m.title || head, caption: m.caption || [] });
  };
  const png = el('button', { class: 'btn small ghost', title: 'Save this plot as a PNG image (title and caption included)', dataset: { export: 'png' }, onclick: () => save('png') }, 'PNG');
  const svg = el('button', { class: 'btn small ghost', title: 'Save this plot as an SVG image (title and caption included)', dataset: { export: 'svg' }, onclick: () => save('svg') }, 'SVG');
  // "Paper": the paper's values in this figure on or off (kept per figure in localStorage);
  // shown once the drawn figure has any.
  const key = `scole.paper.${filename}`;
  let stored = null;
  try { stored = globalThis.localStorage?.getItem(key); } catch { /* storage off */ }
  plot._showPaper = stored !== 'off';
  const paperBtn = el('button', { class: 'btn small ghost paper-toggle', hidden: true, 'aria-pressed': String(plot._showPaper), title: 'Show or hide the paper\'s published values in this figure', dataset: { paper: '' }, onclick: () => {
    plot._showPaper = !plot._showPaper;
    paperBtn.setAttribute('aria-pressed', String(plot._showPaper));
    try { globalThis.localStorage?.setItem(key, plot._showPaper ? 'on' : 'off'); } catch { /* storage off */ }
    applyPaperVisibility(plot);
  } }, 'Paper');
  plot._paperToggle = (has) => { paperBtn.hidden = !has; };
  card._export = { plot, filename, meta: () => {
    const m = typeof meta === 'function' ? meta() : meta || {};
    return { title: m.title || card.querySelector('h3')?.textContent || title, caption: m.caption || [] };
  } };
  card.append(el('header', { class: 'card-head' }, el('div', {}, el('h3', {}, title), subtitle ? el('p', { class: 'muted small' }, subtitle) : null),
    el('div', { class: 'export-buttons', role: 'group', 'aria-label': `Export ${title}` }, paperBtn, png, svg)), plot);
  return { card, plot, button: png, svgButton: svg, paperButton: paperBtn };
}

// Every drawn figure of a view (its plot cards) as SVG and PNG, plus `extra` files (CSV...), in
// one zip: "the figure pack". Returns the number of figures.
export async function figurePack(root, name, extra = []) {
  const files = [];
  const cards = [...root.querySelectorAll('.plot-card')].filter((c) => c._export?.plot?.data);
  const seen = new Set();
  for (const c of cards) {
    const { plot, meta } = c._export;
    let base = c._export.filename;
    while (seen.has(base)) base += '-2';
    seen.add(base);
    const fig = figureForExport(plot, meta());
    for (const format of ['svg', 'png']) {
      const url = await window.Plotly.toImage(fig, { format, width: fig.layout.width, height: fig.layout.height, scale: format === 'png' ? 2 : 1 });
      files.push({ name: `${base}.${format}`, data: dataUrlBytes(url) });
    }
  }
  files.push(...extra);
  if (!files.length) return 0;
  const blob = new Blob([zip(files)], { type: 'application/zip' });
  const url = URL.createObjectURL(blob);
  downloadUrl(url, `${name}.zip`);
  setTimeout(() => URL.revokeObjectURL(url), 2000);
  return cards.length;
}

// The caption line for a job: "job 1a2b… · maneuver · SCOLE 0.4.0"
export function jobCaption(job, kind, version) {
  return [job ? `job ${job}` : '', kind, version ? `SCOLE ${version}` : '', new Date().toISOString().slice(0, 10)].filter(Boolean).join(' · ');
}

// Linked cursors: hovering one plot of a group moves the readout of every other drawn plot of
// the group to the same x (e.g. the time of the maneuver's histories, the roll of Fig. 9's
// curves); onX(x) (optional) follows as well, e.g. a 3D time cursor. Plots drawn later join by
// calling linkCursors again; returns a function that moves the readouts to an x.
export function linkCursors(nodes, { onX } = {}) {
  const group = nodes.filter(Boolean);
  let moving = false;
  const moveTo = (x, source = null, follow = true) => {
    if (!plotlyAvailable() || !Number.isFinite(x)) return;
    moving = true;
    try {
      for (const n of group) {
        if (n === source || !n.isConnected || !n._fullLayout) continue;
        try { window.Plotly.Fx.hover(n, { xval: x }); } catch { /* a plot without that x: no readout */ }
      }
    } finally {
      moving = false;
    }
    if (follow) onX?.(x);
  };
  for (const n of group) {
    if (!n.on || n._scoleLinked === group) continue;
    n._scoleLinked = group;
    n.on('plotly_hover', (ev) => {
      if (moving || n._scoleLinked !== group) return;
      const x = Number(ev?.points?.[0]?.x);
      moveTo(x, n);
    });
    n.on('plotly_unhover', () => {
      if (moving || n._scoleLinked !== group) return;
      for (const m of group) if (m !== n && m._fullLayout) try { window.Plotly.Fx.unhover(m); } catch { /* gone */ }
    });
  }
  return (x) => moveTo(x, null, false); // from outside (e.g. the time-lapse slider): onX not called back
}
