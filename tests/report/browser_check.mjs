// The report in a real browser: opens report.html files in headless Chromium (Debian's, driven
// by playwright-core) and checks that each one
//   - loads with no console error, no page error and no request other than the file itself;
//   - draws every plot of every group (plotly traces in the DOM, non-blank pixels) and the 3D
//     canvas (non-blank pixels);
//   - moves the vehicle when play is pressed (two screenshots of the canvas differ);
// and measures how long a page takes to be ready (navigation start to the page's own
// "ready": summary, 3D view and first plot group drawn).
//
//   node browser_check.mjs --modules DIR [--limit-ms MS [--tries N]] [--shots DIR] NAME=REPORT.html ...
//
// Exit 0: all passed; 1: a check failed; 77: Chromium or playwright-core is missing (ctest
// SKIP_RETURN_CODE). Prints one line per check and "N passed, M failed" at the end.
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';

const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  if (i < 0) return fallback;
  const v = args[i + 1];
  args.splice(i, 2);
  return v;
};
const modules = opt('--modules', null);
const limitMs = Number(opt('--limit-ms', '0'));
const tries = Math.max(1, Number(opt('--tries', '2')));
const shots = opt('--shots', null);
const chromiumPath = process.env.FLATFLIGHT_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.log(`skipped: no Chromium at ${chromiumPath} (scripts/setup installs Debian's chromium)`);
  process.exit(77);
}
let chromium, PNG;
try {
  const require = createRequire(resolve(modules || '.') + '/');
  ({ chromium } = require('playwright-core'));
  ({ PNG } = require('pngjs'));
} catch (e) {
  console.log(`skipped: playwright-core or pngjs not installed under ${modules} (${e.message})`);
  process.exit(77);
}
const reports = args.map((a) => {
  const eq = a.indexOf('=');
  return eq > 0 ? { name: a.slice(0, eq), file: resolve(a.slice(eq + 1)) } : { name: a, file: resolve(a) };
});
if (!reports.length) {
  console.error('usage: node browser_check.mjs --modules DIR [--limit-ms MS [--tries N]] [--shots DIR] NAME=REPORT.html ...');
  process.exit(2);
}
if (shots) mkdirSync(shots, { recursive: true });

let passed = 0, failed = 0;
const check = (ok, what) => {
  if (ok) passed++; else failed++;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  return ok;
};

// Fraction of pixels that differ from the image's most common colour (the background).
function inkFraction(buffer) {
  const png = PNG.sync.read(buffer);
  const counts = new Map();
  const d = png.data;
  for (let i = 0; i < d.length; i += 4) {
    const k = (d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3);
    counts.set(k, (counts.get(k) || 0) + 1);
  }
  const top = Math.max(...counts.values());
  return 1 - top / (png.width * png.height);
}

function differingFraction(a, b) {
  const pa = PNG.sync.read(a), pb = PNG.sync.read(b);
  if (pa.width !== pb.width || pa.height !== pb.height) return 1;
  let n = 0;
  for (let i = 0; i < pa.data.length; i += 4) {
    if (Math.abs(pa.data[i] - pb.data[i]) + Math.abs(pa.data[i + 1] - pb.data[i + 1]) + Math.abs(pa.data[i + 2] - pb.data[i + 2]) > 24) n++;
  }
  return n / (pa.width * pa.height);
}

const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});

async function open(report, viewport = { width: 1400, height: 1000 }) {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`failed request: ${r.url()}`));
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url === 'file://' + report.file) return route.continue();
    problems.push(`request outside the file: ${url}`);
    return route.abort();
  });
  const started = Date.now();
  await page.goto('file://' + report.file);
  await page.waitForFunction(() => window.__ffReport && (window.__ffReport.ready || window.__ffReport.errors.length), null, { timeout: 120000 });
  const wall = Date.now() - started;
  const state = await page.evaluate(() => ({ ready: window.__ffReport.ready, errors: window.__ffReport.errors, timings: window.__ffReport.timings, groups: window.__ffReport.groups, kind: window.__ffReport.kind }));
  return { context, page, problems, wall, state };
}

for (const report of reports) {
  console.log(`== ${report.name}: ${report.file}`);
  if (!check(existsSync(report.file), `${report.name}: the report exists`)) continue;
  const { context, page, problems, wall, state } = await open(report);
  check(state.ready && !state.errors.length, `${report.name}: the page is ready (${state.errors.join('; ') || `${Math.round(state.timings.ready_ms)} ms from navigation, ${wall} ms wall`})`);

  // Every plot of every group.
  let plots = 0;
  for (const group of state.groups) {
    await page.evaluate((g) => window.__ffReport.showGroup(g), group);
    const divs = await page.$$(`.ff-plots[data-group="${group}"] .ff-plot`);
    for (const div of divs) {
      const id = await div.getAttribute('data-plot');
      const dom = await div.evaluate((d) => {
        const traces = d.querySelectorAll('.scatterlayer .trace, .barlayer .trace').length;
        const drawn = [...d.querySelectorAll('.scatterlayer path.js-line, .scatterlayer path.point, .barlayer path')].filter((p) => (p.getAttribute('d') || '').length > 8).length;
        return { traces, drawn, expected: (d.ffPlot && d.ffPlot.traces.length) || 0 };
      });
      await div.scrollIntoViewIfNeeded();
      const ink = inkFraction(await div.screenshot());
      check(dom.traces >= dom.expected && dom.drawn > 0 && ink > 0.01,
        `${report.name}: plot ${group}/${id} drawn (${dom.traces} of ${dom.expected} traces, ${dom.drawn} paths, ${(100 * ink).toFixed(1)}% ink)`);
      plots++;
    }
  }
  check(plots > 0, `${report.name}: ${plots} plots in ${state.groups.length} groups`);

  // The 3D view: drawn, and play moves the vehicle.
  const canvas = await page.$('#ff-scene-canvas');
  if (state.kind !== 'basin') {
    if (check(!!canvas, `${report.name}: the 3D canvas exists`)) {
      await canvas.scrollIntoViewIfNeeded();
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      const before = await canvas.screenshot();
      check(inkFraction(before) > 0.02, `${report.name}: the 3D canvas is drawn (${(100 * inkFraction(before)).toFixed(1)}% ink)`);
      await page.evaluate(() => { window.__ffReport.timeline.speed = 1; });
      await page.click('#ff-play');
      await page.waitForTimeout(900);
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      const t = await page.evaluate(() => window.__ffReport.timeline.t);
      const after = await canvas.screenshot();
      const moved = differingFraction(before, after);
      check(t > 0 && moved > 0.0005, `${report.name}: play moves the vehicle (t = ${t.toFixed(2)} s, ${(100 * moved).toFixed(2)}% of the canvas changed)`);
      if (shots) writeFileSync(join(shots, `${report.name}-3d.png`), after);
    }
  } else {
    check(!canvas, `${report.name}: a basin study has no 3D view`);
  }
  if (shots) await page.screenshot({ path: join(shots, `${report.name}.png`), fullPage: true });
  check(problems.length === 0, `${report.name}: no console error, page error or outside request${problems.length ? ': ' + problems.slice(0, 5).join(' | ') : ''}`);
  await context.close();

  if (limitMs > 0) {
    // Opening time: a fresh page in the running browser, `tries` times; the fastest counts.
    const times = [];
    let parts = '';
    for (let i = 0; i < tries; i++) {
      const o = await open(report);
      times.push(Math.round(o.state.timings.ready_ms));
      const tm = o.state.timings;
      if (Math.round(tm.ready_ms) <= Math.min(...times)) {
        parts = ['parse_ms', 'summary_ms', 'plots_ms', 'scene_ms', 'main_ms'].map((k) => `${k.replace('_ms', '')} ${Math.round(tm[k])}`).join(', ');
      }
      await o.context.close();
    }
    const best = Math.min(...times);
    check(best < limitMs, `${report.name}: opens in ${best} ms (navigation start to ready; tries ${times.join(', ')} ms; limit ${limitMs} ms)`);
    console.log(`REPORT_OPEN_MS ${report.name} ${best}`);
    console.log(`REPORT_OPEN_PARTS ${report.name} ${parts} (ms since the script started)`);
  }
}
await browser.close();
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
