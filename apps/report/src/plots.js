// Plots (plotly): the plot specs of the report's data drawn as they are, with the limits as
// lines, controller phases shaded, contacts and waypoints marked, and a time cursor that
// follows the replay. Clicking a time plot moves the replay there.
import Plotly from 'plotly.js-basic-dist-min';
import { PHASE, color, el, num } from './format.js';

const HEAT = [[0, '#b91c1c'], [0.5, '#fde68a'], [1, '#15803d']];

// The colour of v in [0, 1] on HEAT.
function heat(v) {
  const hex = (c) => [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16));
  const k = v <= 0.5 ? 0 : 1;
  const a = hex(HEAT[k][1]), b = hex(HEAT[k + 1][1]);
  const f = Math.max(0, Math.min(1, (v - HEAT[k][0]) / (HEAT[k + 1][0] - HEAT[k][0])));
  return `rgb(${a.map((c, i) => Math.round(c + f * (b[i] - c))).join(',')})`;
}

const FONT = 'system-ui, -apple-system, "Segoe UI", "DejaVu Sans", Arial, sans-serif';
const CONFIG = {
  displaylogo: false,
  responsive: true,
  modeBarButtonsToRemove: ['select2d', 'lasso2d', 'autoScale2d', 'toggleSpikelines'],
  toImageButtonOptions: { format: 'svg', scale: 1 },
};

function range(values) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) {
    if (v === null || v === undefined) continue;
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  return [lo, hi];
}

function traceOf(data, t, plot) {
  const c = color(data, t.color);
  if (t.mode === 'bar') {
    return { type: 'bar', name: t.name, x: t.x, y: t.y, width: t.width, text: t.text, textposition: 'none', marker: { color: c, opacity: 0.85, line: { color: '#ffffff', width: 1 } }, hovertemplate: '%{x:.3g}: %{y:.3f}<br>%{text}<extra></extra>' };
  }
  if (t.mode === 'heatmap') {
    // Cells are drawn as shapes (layoutOf); this trace carries the hover text and the colour bar.
    const x = [], y = [], z = [], text = [];
    t.z.forEach((row, j) => row.forEach((v, i) => {
      if (v === null) return;
      x.push(t.x[i]); y.push(t.y[j]); z.push(v); text.push(t.text[j][i]);
    }));
    return {
      type: 'scatter', mode: 'markers', name: t.name, x, y, text, showlegend: false,
      marker: { color: z, cmin: 0, cmax: 1, colorscale: HEAT, size: 14, symbol: 'square', opacity: 0, showscale: true,
        colorbar: { title: { text: 'converged', side: 'right' }, thickness: 12, len: 0.9, tickformat: '.0%' } },
      hovertemplate: `${plot.x_label}: %{x:.3g}<br>${plot.y_label}: %{y:.3g}<br>%{marker.color:.0%} (%{text})<extra></extra>`,
    };
  }
  if (t.mode === 'markers') {
    const open = /open/.test(t.symbol || '');
    return {
      type: 'scatter', mode: 'markers', name: t.name, x: t.x, y: t.y,
      marker: { color: c, symbol: t.symbol || 'circle', size: t.size || 5, opacity: open ? 0.9 : 0.7, line: { color: c, width: open ? 1.4 : 0 } },
      hovertemplate: '%{x:.3g}, %{y:.3g}<extra>' + t.name + '</extra>',
    };
  }
  return {
    type: 'scatter', mode: 'lines', name: t.name, x: t.x, y: t.y,
    line: { color: c, width: t.width || (t.dash === 'dot' ? 1.3 : 1.7), dash: t.dash || 'solid' },
    hovertemplate: '%{y:.4g}<extra>' + t.name + '</extra>',
  };
}

function layoutOf(data, plot, group) {
  const shapes = [], annotations = [];
  const isTime = plot.type === 'time';
  // Data range, so that a limit far off the data is named instead of squashing the plot.
  let lo = Infinity, hi = -Infinity;
  for (const t of plot.traces) {
    if (t.mode === 'heatmap') {
      const dx = t.x.length > 1 ? t.x[1] - t.x[0] : 1, dy = t.y.length > 1 ? t.y[1] - t.y[0] : 1;
      t.z.forEach((row, j) => row.forEach((v, i) => {
        if (v === null) return;
        shapes.push({ type: 'rect', xref: 'x', yref: 'y', x0: t.x[i] - dx / 2, x1: t.x[i] + dx / 2, y0: t.y[j] - dy / 2, y1: t.y[j] + dy / 2, fillcolor: heat(v), line: { width: 0.5, color: '#ffffff' }, layer: 'below' });
      }));
      continue;
    }
    const [a, b] = range(t.y);
    lo = Math.min(lo, a); hi = Math.max(hi, b);
  }
  const span = hi > lo ? hi - lo : Math.max(Math.abs(hi), 1e-9);
  const off = [];
  for (const h of plot.hlines || []) {
    if (isFinite(lo) && (h.y > hi + 2 * span || h.y < lo - 2 * span)) {
      off.push(`${h.label} ${num(h.y)}`);
      continue;
    }
    const c = color(data, h.color);
    shapes.push({ type: 'line', xref: 'paper', x0: 0, x1: 1, yref: 'y', y0: h.y, y1: h.y, line: { color: c, width: 1.3, dash: h.dash || 'dash' }, layer: 'above' });
    annotations.push({ xref: 'paper', x: 1, xanchor: 'right', yref: 'y', y: h.y, yanchor: 'bottom', text: `${h.label} ${num(h.y)}`, showarrow: false, font: { size: 10, color: c }, bgcolor: 'rgba(255,255,255,0.75)' });
  }
  if (off.length) {
    annotations.push({ xref: 'paper', x: 0, xanchor: 'left', yref: 'paper', y: 1, yanchor: 'bottom', text: 'off scale: ' + off.join(', '), showarrow: false, font: { size: 10, color: '#b91c1c' } });
  }
  if (isTime) {
    const v = group.vehicle;
    const seen = new Set();
    const phases = (data.phases || []).filter((p) => {
      if (!(v === null || v === undefined || p.vehicle === v || p.vehicle === -1)) return false;
      const key = `${p.name}|${p.start}|${p.end}`;  // the same phase of several vehicles once
      if (seen.has(key)) return false;
      seen.add(key);
      return true;
    });
    const names = [...new Set((data.phases || []).map((p) => p.name))];
    for (const p of phases) {
      const fill = PHASE[names.indexOf(p.name) % PHASE.length];
      shapes.push({ type: 'rect', xref: 'x', x0: p.start, x1: p.end, yref: 'paper', y0: 0, y1: 1, fillcolor: fill, opacity: 0.7, line: { width: 0 }, layer: 'below' });
      annotations.push({ xref: 'x', x: (p.start + p.end) / 2, yref: 'paper', y: 1, yanchor: 'top', text: p.name, showarrow: false, font: { size: 10, color: '#475569' } });
    }
    for (const w of data.waypoints || []) {
      shapes.push({ type: 'line', xref: 'x', x0: w.t, x1: w.t, yref: 'paper', y0: 0, y1: 1, line: { color: '#cbd5e1', width: 1, dash: 'dot' }, layer: 'below' });
    }
    const contacts = (data.contacts || []).filter((c) => v === null || v === undefined || c.vehicles.includes(v));
    for (const c of contacts) {
      shapes.push({ type: 'line', xref: 'x', x0: c.time, x1: c.time, yref: 'paper', y0: 0, y1: 1, line: { color: '#dc2626', width: 1.6, dash: 'dashdot' }, layer: 'above' });
      annotations.push({ xref: 'x', x: c.time, yref: 'paper', y: 0, yanchor: 'bottom', xanchor: 'left', text: 'contact ' + (c.label || ''), showarrow: false, font: { size: 10, color: '#dc2626' } });
    }
  }
  const axis = { gridcolor: '#eef0f3', zerolinecolor: '#d1d5db', linecolor: '#d1d5db', ticks: 'outside', tickcolor: '#d1d5db', ticklen: 4 };
  const layout = {
    font: { family: FONT, size: 11.5, color: '#374151' },
    margin: { l: 58, r: 18, t: 30, b: 42 },
    paper_bgcolor: '#ffffff',
    plot_bgcolor: '#ffffff',
    showlegend: plot.traces.length > 1,
    legend: { orientation: 'h', x: 0, xanchor: 'left', y: 1.02, yanchor: 'bottom', font: { size: 10.5 }, bgcolor: 'rgba(0,0,0,0)' },
    xaxis: { ...axis, title: { text: plot.x_label, standoff: 6 } },
    yaxis: { ...axis, title: { text: plot.y_label, standoff: 6 } },
    shapes,
    annotations,
    hovermode: isTime ? 'x unified' : 'closest',
    bargap: 0.04,
  };
  if (!isTime) {
    layout.legend = { orientation: 'h', x: 0, xanchor: 'left', y: -0.16, yanchor: 'top', font: { size: 10.5 } };
    layout.margin.b = 54;
  }
  if (plot.x_range) layout.xaxis.range = plot.x_range;
  if (plot.y_range) layout.yaxis.range = plot.y_range;
  if (isTime && data.time_range && data.time_range[1] > data.time_range[0]) layout.xaxis.range = data.time_range;
  return layout;
}

export class PlotPanel {
  constructor(container, data, timeline) {
    this.data = data;
    this.timeline = timeline;
    this.rendered = new Set();
    this.times = [];
    this.visible = [];
    this.groups = data.groups || [];
    const section = el('section', { class: 'ff-section', id: 'ff-plots' });
    container.append(section);
    const kind = data.kind;
    section.append(el('h2', { text: kind === 'basin' ? 'Basin of attraction' : kind === 'plan' ? 'Along the planned trajectory' : 'Time plots' }));
    if (kind !== 'basin') section.append(el('div', { class: 'ff-help', text: 'Limits are red dashed lines; a limit far outside the data is named above the plot instead. Click a plot to move the replay there; drag to zoom, double-click to reset.' }));
    this.tabs = el('div', { class: 'ff-tabs' });
    if (this.groups.length > 1) section.append(this.tabs);
    this.body = el('div');
    section.append(this.body);
    this.groupEls = new Map();
    for (const g of this.groups) {
      const tab = el('button', { class: 'ff-tab', 'data-group': g.id, text: g.title, onclick: () => this.show(g.id) });
      this.tabs.append(tab);
    }
    timeline.on((t) => this.cursor(t));
    window.addEventListener('resize', () => this.cursor(this.timeline.t));
  }

  // Draws a group's plots (once) one after another, yielding between them.
  async show(id) {
    for (const b of this.tabs.children) b.classList.toggle('on', b.dataset.group === id);
    for (const [gid, e] of this.groupEls) e.style.display = gid === id ? '' : 'none';
    const group = this.groups.find((g) => g.id === id);
    if (!group) return;
    let grid = this.groupEls.get(id);
    if (!grid) {
      grid = el('div', { class: 'ff-plots' + (group.plots.length === 1 ? ' ff-wide' : ''), 'data-group': id });
      this.groupEls.set(id, grid);
      this.body.append(grid);
      for (const plot of group.plots) {
        const div = el('div', { class: 'ff-plot' + (plot.type === 'xy' && /trials|map/.test(plot.id) ? ' ff-tall' : ''), id: 'plot-' + plot.id, 'data-plot': plot.id });
        const cursor = el('div', { class: 'ff-cursor' });
        div.append(cursor);
        grid.append(el('div', { class: 'ff-card ff-plot-card' }, el('h4', { text: plot.title }), div));
        div.ffPlot = plot;
        div.ffCursor = cursor;
      }
      for (const div of grid.querySelectorAll('.ff-plot')) {
        await new Promise((r) => setTimeout(r, 0));
        const plot = div.ffPlot;
        const started = performance.now();
        await Plotly.newPlot(div, plot.traces.map((t) => traceOf(this.data, t, plot)), layoutOf(this.data, plot, group), CONFIG);
        div.append(div.ffCursor);
        if (plot.type === 'time') {
          div.on('plotly_click', (ev) => { if (ev.points && ev.points.length) this.timeline.set(Number(ev.points[0].x)); });
        }
        this.rendered.add(plot.id);
        this.times.push([plot.id, Math.round(performance.now() - started)]);
      }
    }
    this.visible = [...grid.querySelectorAll('.ff-plot')].filter((d) => d.ffPlot.type === 'time');
    this.cursor(this.timeline.t);
  }

  cursor(t) {
    for (const div of this.visible) {
      const fl = div._fullLayout;
      if (!fl || !fl.xaxis) continue;
      const ax = fl.xaxis;
      const x = ax._offset + ax.l2p(t);
      const c = div.ffCursor;
      const inside = x >= ax._offset && x <= ax._offset + ax._length;
      c.style.display = inside ? 'block' : 'none';
      c.style.left = `${x}px`;
      c.style.top = `${fl._size.t}px`;
      c.style.height = `${fl._size.h}px`;
    }
  }
}
