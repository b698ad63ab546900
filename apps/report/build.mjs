// Bundles the report's front-end into one self-contained HTML template:
//   node build.mjs [--modules DIR] --out FILE
// plotly's own minified build is inlined as it is, in a script of its own, and src/main.js
// with everything else it imports (three) becomes one IIFE (esbuild, minified, ASCII only):
// run through esbuild's CommonJS wrapper, plotly takes twice as long to start (its top
// level becomes a lazily compiled function, parsed twice). src/style.css is inlined; the data is inserted later by the C++ writer at the
// marker <!--FLATFLIGHT_REPORT_DATA-->. --modules names the node_modules folder (the build
// tree's own; default ./node_modules).
import { readFileSync, writeFileSync, renameSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const modules = resolve(option('--modules', join(here, 'node_modules')));
const out = option('--out');
if (!out) {
  console.error('usage: node build.mjs [--modules DIR] --out FILE');
  process.exit(2);
}
const esbuild = await import(pathToFileURL(join(modules, 'esbuild', 'lib', 'main.js')).href);
const plotlyFile = join(modules, 'plotly.js-basic-dist-min', 'plotly-basic.min.js');

const result = await esbuild.build({
  entryPoints: [join(here, 'src', 'main.js')],
  bundle: true,
  write: false,
  format: 'iife',
  minify: true,
  charset: 'ascii',
  target: ['chrome100', 'firefox100', 'safari15'],
  nodePaths: [modules],
  legalComments: 'none',
  logLevel: 'warning',
  plugins: [{
    // `import Plotly from 'plotly.js-basic-dist-min'` reads the global that its own script set.
    name: 'plotly-global',
    setup(build) {
      build.onResolve({ filter: /^plotly\.js-basic-dist-min$/ }, () => ({ path: 'plotly', namespace: 'plotly-global' }));
      build.onLoad({ filter: /.*/, namespace: 'plotly-global' }, () => ({ contents: 'export default window.Plotly;', loader: 'js' }));
    },
  }],
});
// Inside <script>, only "</script" ends the element early; in minified JavaScript it can only
// occur in a string, a regular expression or a template, where "<\/" reads the same.
const inlineable = (text, what) => {
  const out = text.replace(/<\/(script)/gi, '<\\/$1');
  if (/<!--/.test(out) && /<script/i.test(out)) {
    console.error(`build.mjs: ${what} holds both "<!--" and "<script": cannot inline it safely`);
    process.exit(1);
  }
  return out;
};
const js = inlineable(result.outputFiles[0].text, 'the bundle');
// Reprinted (not wrapped) by esbuild only to make it ASCII, as the bundle is.
const plotlySource = readFileSync(plotlyFile, 'utf8');
const plotly = inlineable((await esbuild.transform(plotlySource, { charset: 'ascii', minify: true, legalComments: 'none', logLevel: 'warning' })).code, plotlyFile);
const css = readFileSync(join(here, 'src', 'style.css'), 'utf8').replace(/<\/(style)/gi, '<\\/$1');
const page = readFileSync(join(here, 'src', 'template.html'), 'utf8')
  .replace('/*FLATFLIGHT_REPORT_CSS*/', () => css)
  .replace('/*FLATFLIGHT_REPORT_PLOTLY*/', () => plotly)
  .replace('/*FLATFLIGHT_REPORT_JS*/', () => js);
if (!page.includes('<!--FLATFLIGHT_REPORT_DATA-->')) {
  console.error('build.mjs: src/template.html has no data marker');
  process.exit(1);
}
writeFileSync(out + '.tmp', page);
renameSync(out + '.tmp', out);
console.log(`report template: ${out} (${(page.length / 1024).toFixed(0)} KiB)`);
