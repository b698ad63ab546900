// The flatflight run report: reads the data block that the C++ writer inlined and draws the
// summary, the 3D replay and the plots. Nothing is fetched: everything is in this file.
import { el, num, PHASE } from './format.js';
import { renderSummary } from './summary.js';
import { SceneView } from './scene.js';
import { PlotPanel } from './plots.js';
import { Timeline } from './timeline.js';

const state = { ready: false, timings: {}, errors: [] };
window.__ffReport = state;

function header(data) {
  const verdict = data.passed === true ? ['pass', 'PASS'] : data.passed === false ? ['fail', 'FAIL'] : ['info', data.kind === 'basin' ? 'STUDY' : 'NO CRITERIA'];
  return el('header', { class: 'ff-header' },
    el('div', { class: 'ff-wrap' },
      el('div', { class: 'ff-grow' },
        el('div', { class: 'ff-brand', text: 'flatflight report' }),
        el('h1', { class: 'ff-title', text: data.title }),
        data.subtitle ? el('div', { class: 'ff-subtitle', text: data.subtitle }) : null),
      el('span', { class: 'ff-kind', text: data.kind }),
      el('span', { class: 'ff-verdict ' + verdict[0], 'data-testid': 'verdict', text: verdict[1] })));
}

function replaySection(section, data, timeline) {
  section.innerHTML = '';
  section.style.minHeight = '';
  section.append(el('h2', { text: data.kind === 'plan' ? '3D: the planned trajectory, flown by its flatness attitude' : '3D replay' }));
  const view = new SceneView(section, data, timeline);
  const card = section.querySelector('.ff-scene');
  const play = el('button', { class: 'ff-btn ff-primary', id: 'ff-play', text: 'Play', onclick: () => timeline.toggle() });
  const speed = el('select', { class: 'ff-select', id: 'ff-speed', title: 'replay speed', onchange: (e) => { timeline.speed = Number(e.target.value); } },
    [0.05, 0.1, 0.25, 0.5, 1, 2, 5, 10, 30].map((s) => el('option', { value: s, selected: s === 1, text: `${s}x` })));
  const span = timeline.t1 - timeline.t0;
  const scrub = el('input', { type: 'range', id: 'ff-scrub', min: 0, max: 1000, step: 1, value: 0, 'aria-label': 'replay time' });
  scrub.addEventListener('input', () => { timeline.pause(); timeline.set(timeline.t0 + (span * Number(scrub.value)) / 1000); });
  const bar = el('div', { class: 'ff-scrub' }, scrub);
  const names = [...new Set((data.phases || []).map((p) => p.name))];
  for (const p of data.phases || []) {
    bar.append(el('div', { class: 'ff-band', title: p.name, style: `left:${(100 * (p.start - timeline.t0)) / span}%;width:${(100 * (p.end - p.start)) / span}%;background:${PHASE[names.indexOf(p.name) % PHASE.length]}` }));
  }
  for (const c of data.contacts || []) bar.append(el('div', { class: 'ff-tick', title: `contact ${c.label} at ${num(c.time)} s`, style: `left:${(100 * (c.time - timeline.t0)) / span}%` }));
  const time = el('span', { class: 'ff-time', id: 'ff-time' });
  const snaps = el('button', { class: 'ff-btn', text: 'snapshots', title: 'the vehicle at equal spacing along its path', onclick: () => { snaps.classList.toggle('on'); view.setSnapshots(snaps.classList.contains('on')); } });
  const scale = el('select', { class: 'ff-select', title: 'vehicle drawing scale (auto: true size when near, enlarged to stay visible when far)', onchange: (e) => view.setScale(Number(e.target.value)) },
    [0, 1, 2, 5, 10, 20].map((s) => el('option', { value: s, selected: s === view.scaleFactor, text: s === 0 ? 'auto' : s === 1 ? 'to scale' : `x${s}` })));
  card.append(el('div', { class: 'ff-controls' }, play, el('label', { class: 'ff-label' }, 'speed', speed), bar, time, snaps, el('label', { class: 'ff-label' }, 'vehicle', scale)));
  timeline.on((t) => {
    play.textContent = timeline.playing ? 'Pause' : 'Play';
    if (!timeline.playing || document.activeElement !== scrub) scrub.value = String(Math.round((1000 * (t - timeline.t0)) / span));
    time.textContent = `${t.toFixed(2)} / ${timeline.t1.toFixed(2)} s`;
  });
  const keys = (e) => {
    if (e.target && /INPUT|SELECT|TEXTAREA/.test(e.target.tagName) && e.target !== scrub) return;
    if (e.code === 'Space') { e.preventDefault(); timeline.toggle(); }
    if (e.code === 'ArrowRight') timeline.set(timeline.t + span / 200);
    if (e.code === 'ArrowLeft') timeline.set(timeline.t - span / 200);
  };
  document.addEventListener('keydown', keys);
  return view;
}

// A trace written as {ref: {plot, trace}} shares another plot's samples (the overview plots).
function resolveRefs(data) {
  const byId = new Map();
  for (const g of data.groups || []) for (const p of g.plots) byId.set(p.id, p);
  for (const g of data.groups || []) {
    for (const p of g.plots) {
      p.traces = p.traces.map((t) => {
        if (!t.ref) return t;
        const src = byId.get(t.ref.plot);
        const base = src && src.traces[t.ref.trace];
        if (!base) throw new Error(`plot ${p.id}: no trace ${t.ref.trace} in plot ${t.ref.plot}`);
        const { ref, ...rest } = t;
        return { ...base, ...rest };
      });
    }
  }
}

async function main() {
  const t0 = performance.now();
  const block = document.getElementById('ff-data');
  const data = JSON.parse(block.textContent);
  resolveRefs(data);
  state.timings.parse_ms = performance.now() - t0;
  state.kind = data.kind;
  state.groups = (data.groups || []).map((g) => g.id);
  document.title = `${data.title} - flatflight report`;
  const root = document.getElementById('ff-app');
  root.className = '';
  root.innerHTML = '';
  root.append(header(data));
  const app = el('main', { class: 'ff-wrap' });
  root.append(app);
  app.append(renderSummary(data));
  state.timings.summary_ms = performance.now() - t0;

  const range = data.time_range || [0, 0];
  const timeline = new Timeline(range[0], range[1]);
  state.timeline = timeline;
  // The 3D view is built after the first plots: a software WebGL (a headless browser) would
  // otherwise slow every plot's paint. Its place is held so that nothing moves.
  const replay = (data.vehicles || []).length && !/no3d/.test(location.hash)
    ? el('section', { class: 'ff-section', id: 'ff-replay', style: 'min-height:660px' }) : null;
  if (replay) app.append(replay);
  const plots = new PlotPanel(app, data, timeline);
  state.plots = plots;
  state.showGroup = (id) => plots.show(id);
  if (plots.groups.length) await plots.show(plots.groups[0].id);
  state.timings.plots_ms = performance.now() - t0;
  if (replay) state.scene = replaySection(replay, data, timeline);
  state.timings.scene_ms = performance.now() - t0;
  timeline.emit();
  app.append(el('div', { class: 'ff-footer', text: `flatflight report (${data.kind}). Series are decimated for display (minimum and maximum of each bucket, so no extreme is lost) and rounded to 7 significant digits; the tables show the run's own numbers.` }));
  await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  state.timings.ready_ms = performance.now();
  if (state.scene) state.timings.first_frame_ms = state.scene.firstFrameMs;
  state.timings.main_ms = performance.now() - t0;
  state.ready = true;
}

main().catch((e) => {
  state.errors.push(String(e && e.stack ? e.stack : e));
  console.error('flatflight report:', e);
  const root = document.getElementById('ff-app');
  root.append(el('pre', { style: 'color:#b91c1c;padding:24px', text: 'The report could not be drawn: ' + e }));
});
