// Screenshots of a report in headless Chromium, for the docs:
//   node screenshot.mjs --modules DIR REPORT.html OUT_PREFIX [--view NAME] [--time S]
//        [--snapshots] [--follow] [--group ID] [--width PX]
// writes OUT_PREFIX.png (the page from the top: summary, 3D view, first plots) and
// OUT_PREFIX-3d.png (the 3D view alone), with the 3D view set as asked.
import { createRequire } from 'node:module';
import { resolve } from 'node:path';

const args = process.argv.slice(2);
const flag = (name) => { const i = args.indexOf(name); if (i < 0) return false; args.splice(i, 1); return true; };
const opt = (name, fallback) => { const i = args.indexOf(name); if (i < 0) return fallback; const v = args[i + 1]; args.splice(i, 2); return v; };
const modules = opt('--modules', '.');
const view = opt('--view', null), time = opt('--time', null), group = opt('--group', null);
const width = Number(opt('--width', '1400')), height = Number(opt('--height', '2000'));
const snapshots = flag('--snapshots'), follow = flag('--follow');
const [report, prefix] = args;
if (!report || !prefix) {
  console.error('usage: node screenshot.mjs --modules DIR REPORT.html OUT_PREFIX [--view NAME] [--time S] [--snapshots] [--follow] [--group ID]');
  process.exit(2);
}
const { chromium } = createRequire(resolve(modules) + '/')('playwright-core');
const browser = await chromium.launch({
  executablePath: process.env.FLATFLIGHT_CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const page = await browser.newPage({ viewport: { width, height: 1000 }, deviceScaleFactor: 1 });
page.on('pageerror', (e) => { console.error(`page error: ${e.message}`); process.exitCode = 1; });
await page.goto('file://' + resolve(report) + '#hq');  // full 3D quality on the software rasteriser
await page.waitForFunction(() => window.__ffReport && (window.__ffReport.ready || window.__ffReport.errors.length), null, { timeout: 120000 });
await page.evaluate(async ([v, t, s, f, g]) => {
  const r = window.__ffReport;
  if (g) await r.showGroup(g);
  if (r.scene) {
    if (v) r.scene.setView(v);
    if (s) r.scene.setSnapshots(true);
    if (f) r.scene.followBtn.click();
  }
  if (t !== null) r.timeline.set(Number(t));
}, [view, time, snapshots, follow, group]);
await page.evaluate(() => new Promise((r) => setTimeout(() => requestAnimationFrame(() => requestAnimationFrame(r)), 300)));
const total = await page.evaluate(() => document.body.scrollHeight);
await page.setViewportSize({ width, height: Math.min(height, total) });
await page.evaluate(() => new Promise((r) => setTimeout(() => requestAnimationFrame(() => requestAnimationFrame(r)), 300)));
await page.screenshot({ path: `${prefix}.png` });
const replay = await page.$('#ff-replay');
if (replay) await replay.screenshot({ path: `${prefix}-3d.png` });
console.log(`screenshot: ${prefix}.png${replay ? `, ${prefix}-3d.png` : ''}`);
await browser.close();
