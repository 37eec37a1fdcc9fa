// Plot helpers on top of Plotly (vendor/plotly.min.js, a global). Every axis carries
// its unit: axis titles are built from {label, unit} and a missing unit is an error.
import { el } from './dom.js';

export const PALETTE = ['#2563eb', '#dc2626', '#059669', '#d97706', '#7c3aed', '#0891b2', '#db2777', '#4b5563'];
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
  return {
    title: { text: axisTitle(spec), font: { size: 13 } },
    zeroline: false,
    gridcolor: '#e5e7eb',
    linecolor: '#9ca3af',
    mirror: true,
    ticks: 'outside',
    tickcolor: '#9ca3af',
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

export function hline(y, { color = '#6b7280', dash = 'dot', xref = 'paper', yref = 'y' } = {}) {
  return { type: 'line', xref, yref, x0: 0, x1: 1, y0: y, y1: y, line: { color, width: 1, dash } };
}

export function vline(x, { color = '#6b7280', dash = 'dash', xref = 'x', yref = 'paper' } = {}) {
  return { type: 'line', xref, yref, x0: x, x1: x, y0: 0, y1: 1, line: { color, width: 1.2, dash } };
}

// Draws (or redraws) a line plot. x/y: {label, unit, extra}; y2 (optional): a second
// y-axis on the right, for traces with yaxis: 'y2'.
export async function linePlot(node, { traces, x, y, y2, title, shapes = [], annotations = [], filename = 'scole-plot', legend = true, height }) {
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
  const layout = {
    title: title ? { text: title, font: { size: 14 }, x: 0.02, xanchor: 'left' } : undefined,
    font: { family: FONT, size: 12, color: '#1f2937' },
    paper_bgcolor: '#ffffff',
    plot_bgcolor: '#ffffff',
    margin: { l: 64, r: 16, t: title ? 40 : 16, b: 52 },
    xaxis: axis(x, x.extra),
    yaxis: axis(y, y.extra),
    shapes,
    annotations,
    showlegend: legend,
    legend: { orientation: 'h', x: 0, y: -0.2, yanchor: 'top', font: { size: 11 } },
    hovermode: 'closest',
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
    return { type: 'scatter', mode: 'lines', ...t, line, marker: { color: line.color, size: 5, ...(t.marker || {}) } };
  });
  await window.Plotly.react(node, styled, layout, config);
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
  node.dataset.points = String(styled.reduce((n, t) => n + (t.x ? t.x.length : 0), 0));
  return node;
}

export function exportPng(node, filename) {
  if (!plotlyAvailable() || !node || !node.data) return Promise.resolve();
  return window.Plotly.downloadImage(node, { format: 'png', filename, scale: 2, width: node.clientWidth || 900, height: node.clientHeight || 500 });
}

export function purge(node) {
  if (!node) return;
  node._scoleResize?.disconnect();
  node._scoleResize = null;
  if (plotlyAvailable()) window.Plotly.purge(node);
}

// A titled card holding a plot with its own "PNG" button.
export function plotCard(title, filename, { subtitle } = {}) {
  const plot = el('div', { class: 'plot' });
  const btn = el('button', { class: 'btn small ghost', title: 'Save this plot as a PNG image', onclick: () => exportPng(plot, filename) }, 'Export PNG');
  const card = el('section', { class: 'card plot-card' },
    el('header', { class: 'card-head' }, el('div', {}, el('h3', {}, title), subtitle ? el('p', { class: 'muted small' }, subtitle) : null), btn),
    plot);
  return { card, plot, button: btn };
}
