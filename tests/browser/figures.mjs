// The figure gallery's pictures (docs/figures.md, docs/img/figures/): starts the real `scole serve`
// on a free loopback port with a temporary database, runs each figure's named scenario
// (GET /api/presets) as a job, opens the dashboard view on those jobs in headless Chromium and
// screenshots the figure's element. Each picture is checked before it is kept: the plot holds the
// expected traces and points, a 3D view is drawn (not blank). Every picture docs/figures.md links
// must come out.
//
//   node figures.mjs SCOLE_BINARY [--web DIR] [--out DIR] [--figures docs/figures.md]
//
// scripts/update-figures.sh runs it and copies the pictures into docs/img/figures/.
// Exit 0 all rendered, 1 a check failed, 77 skipped (no node_modules or no Chromium).
import { spawn } from 'node:child_process';
import { createServer } from 'node:net';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const SKIP = 77;
const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '../..');
const argv = process.argv.slice(2);
const opt = (n, d) => { const i = argv.indexOf(n); return i >= 0 && argv[i + 1] ? argv[i + 1] : d; };
const binary = argv.find((a, i) => !a.startsWith('--') && !(i > 0 && argv[i - 1].startsWith('--')));
const webDir = resolve(opt('--web', join(repo, 'web')));
const outDir = resolve(opt('--out', join(repo, 'build', 'test-artifacts', 'figures')));
const figuresMd = resolve(opt('--figures', join(repo, 'docs', 'figures.md')));
const chromiumPath = opt('--chromium', process.env.CHROMIUM || '/usr/bin/chromium');
const T0 = Date.now();
const log = (...a) => console.log(`[${((Date.now() - T0) / 1000).toFixed(1).padStart(5)}s]`, ...a);

let chromium;
try {
  ({ chromium } = createRequire(join(webDir, 'package.json'))('playwright-core'));
} catch {
  console.log(`SKIP: playwright-core is not installed in ${webDir}/node_modules (run npm ci in web/)`);
  process.exit(SKIP);
}
if (!existsSync(chromiumPath)) { console.log(`SKIP: no Chromium at ${chromiumPath}`); process.exit(SKIP); }
if (!existsSync(join(webDir, 'vendor', 'plotly.min.js'))) { console.log(`SKIP: ${webDir}/vendor is missing (npm ci in web/)`); process.exit(SKIP); }
if (!binary || !existsSync(binary)) { console.error(`usage: node figures.mjs SCOLE_BINARY (got ${binary || 'nothing'})`); process.exit(1); }

// ---- what docs/figures.md asks for: per section its pictures and the dashboard line
const sections = readFileSync(figuresMd, 'utf8').split('\n## ').slice(1).map((s) => ({
  id: s.split('\n')[0].trim(),
  images: [...s.matchAll(/\]\(img\/figures\/([\w-]+)\.png\)/g)].map((m) => m[1]),
  scenarios: (s.match(/- Scenario: (.*?); dashboard:/)?.[1] || '').match(/`[^`]+`/g)?.map((x) => x.slice(1, -1)) || [],
  view: s.match(/; dashboard: (.*)\.\n/)?.[1] || '',
}));
const only = opt('--only', ''); // e.g. --only fig10a,fig10b: just these (for working on a recipe)
const wanted = sections.flatMap((s) => s.images).filter((n) => !only || only.split(',').includes(n));
log(`${figuresMd}: ${sections.length} figures, ${wanted.length} pictures`);

// ---- the server
const freePort = () => new Promise((res, rej) => {
  const s = createServer();
  s.once('error', rej);
  s.listen(0, '127.0.0.1', () => { const { port } = s.address(); s.close(() => res(port)); });
});
const port = await freePort();
const base = `http://127.0.0.1:${port}`;
const tmp = mkdtempSync(join(tmpdir(), 'scole-figures-'));
const server = spawn(binary, ['serve', '--port', String(port), '--db', join(tmp, 'scole.db'), '--web', webDir], { stdio: ['ignore', 'pipe', 'pipe'] });
let serverLog = '';
server.stdout.on('data', (d) => (serverLog += d));
server.stderr.on('data', (d) => (serverLog += d));
process.on('exit', () => { if (server.exitCode === null) server.kill('SIGTERM'); rmSync(tmp, { recursive: true, force: true }); });
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function healthy(ms = 20000) {
  const until = Date.now() + ms;
  while (Date.now() < until) {
    if (server.exitCode !== null) throw new Error(`server exited with ${server.exitCode}:\n${serverLog}`);
    try { if ((await fetch(`${base}/api/health`, { signal: AbortSignal.timeout(1000) })).ok) return; } catch {}
    await sleep(150); // poll pacing; the deadline is `until`
  }
  throw new Error(`server not healthy within ${ms} ms:\n${serverLog}`);
}
await healthy();
const presets = await (await fetch(`${base}/api/presets`)).json();
const specOf = (name) => {
  const s = presets.scenarios.find((x) => x.name === name);
  if (!s) throw new Error(`no scenario ${name} in GET /api/presets`);
  return s.spec;
};
// Submits a scenario and waits for it (deadline 10 min: the maneuvers take seconds each).
async function runScenario(name) {
  const r = await fetch(`${base}/api/jobs`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(specOf(name)) });
  if (!r.ok) throw new Error(`${name}: POST /api/jobs ${r.status} ${await r.text()}`);
  const { id } = await r.json();
  const until = Date.now() + 600000;
  for (let delay = 150; Date.now() < until; delay = Math.min(delay * 1.5, 1000)) {
    const job = await (await fetch(`${base}/api/jobs/${id}`)).json();
    if (job.status === 'succeeded') return id;
    if (job.status === 'failed' || job.status === 'cancelled') throw new Error(`${name}: job ${job.status}: ${JSON.stringify(job.error)}`);
    await sleep(delay);
  }
  throw new Error(`${name}: job ${id} not done within 10 min`);
}
const scenarioNames = [...new Set(sections.flatMap((s) => s.scenarios))];
log(`running ${scenarioNames.length} scenarios: ${scenarioNames.join(', ')}`);
const ids = Object.fromEntries(await Promise.all(scenarioNames.map(async (n) => [n, await runScenario(n)])));
log('all scenarios ran');

// ---- the browser
const userData = mkdtempSync(join(tmpdir(), 'scole-figures-chromium-'));
const context = await chromium.launchPersistentContext(userData, {
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
  viewport: { width: 1280, height: 900 },
  deviceScaleFactor: 1,
  colorScheme: 'light',
});
process.on('exit', () => rmSync(userData, { recursive: true, force: true }));
const page = context.pages()[0] || (await context.newPage());
page.setDefaultTimeout(60000);
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(e.message));
page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });

const framesDrawn = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
// Distinct 4-bit colours of a canvas: a blank 3D view has a handful, a drawn structure many.
const canvasColours = (sel) => page.$eval(sel, (c) => {
  const t = document.createElement('canvas'); t.width = 200; t.height = 150;
  const g = t.getContext('2d'); g.drawImage(c, 0, 0, 200, 150);
  const d = g.getImageData(0, 0, 200, 150).data; const set = new Set();
  for (let i = 0; i < d.length; i += 4) set.add((d[i] >> 4) << 8 | (d[i + 1] >> 4) << 4 | d[i + 2] >> 4);
  return set.size;
});
let loads = 0;
// A full page load per picture (a fresh mount of the view on the address's jobs).
const open = async (hash) => { await page.goto(`${base}/?figure=${++loads}#/${hash}`, { waitUntil: 'load' }); };
const assert = (c, msg) => { if (!c) throw new Error(msg); };
// Waits until the plot has at least `traces` traces and `points` points, then returns them.
async function plotReady(sel, { traces = 1, points = 50 } = {}) {
  await page.waitForFunction(([s, t, p]) => {
    const e = document.querySelector(s);
    return e && e.querySelector('.main-svg') && Number(e.dataset.traces) >= t && Number(e.dataset.points) >= p;
  }, [sel, traces, points], { timeout: 60000 }).catch(async () => {
    const got = await page.$eval(sel, (e) => `${e.dataset.traces} traces, ${e.dataset.points} points`).catch(() => 'no element');
    throw new Error(`${sel}: ${got} (want >= ${traces} traces, >= ${points} points)`);
  });
  return page.$eval(sel, (e) => ({ traces: Number(e.dataset.traces), points: Number(e.dataset.points) }));
}
const done = [];
async function shoot(name, sel, what) {
  await framesDrawn();
  const handle = typeof sel === 'string' ? await page.$(sel)
    : (await page.evaluateHandle((q) => document.querySelector(q)?.closest('.card') || null, sel.cardOf)).asElement();
  assert(handle, `${name}: no ${JSON.stringify(sel)}`);
  await handle.scrollIntoViewIfNeeded();
  await page.mouse.move(0, 0); // no hover state (Plotly's mode bar, a 3D node readout) in the picture
  await framesDrawn();
  const p = join(outDir, `${name}.png`);
  await handle.screenshot({ path: p });
  const box = await handle.boundingBox();
  done.push(name);
  log(`${name}.png ${Math.round(box.width)}x${Math.round(box.height)} (${what})`);
}
const card = (plotSel) => ({ cardOf: plotSel }); // the plot's card: its title, the plot, its legend

// ---- the recipes: which view, which jobs, which element, what must be in it
const section = (image) => sections.find((s) => s.images.includes(image));
const recipes = {
  async model(image) {
    const mode = Number(section(image).view.match(/mode (\d+)/)?.[1]);
    assert(mode > 0, `${image}: docs/figures.md names no mode ("${section(image).view}")`);
    await open(`model?case=actual&mode=${mode}&job=${ids['modes/actual']}`);
    await page.waitForFunction((m) => document.querySelector('#mode-title')?.dataset.mode === String(m), mode, { timeout: 60000 });
    if ((await page.textContent('#anim-toggle')) === 'Pause') await page.click('#anim-toggle'); // the shape at its peak
    await page.waitForFunction(() => document.querySelector('#anim-toggle').textContent === 'Animate');
    await page.$eval('#fact', (r) => { r.value = '0.75'; r.dispatchEvent(new Event('input')); }); // the paper's FACT
    const title = await page.textContent('#mode-title');
    assert(new RegExp(`Mode ${mode}\\b`).test(title) && /Hz/.test(title), `${image}: title "${title}"`);
    let colours = 0;
    for (let k = 0; k < 300 && (colours = await canvasColours('#model-viewport canvas')) <= 30; k++) await framesDrawn();
    assert(colours > 30, `${image}: the 3D view looks blank (${colours} colours)`);
    await shoot(image, '#model-viewport', `mode ${mode}, ${colours} colours`);
  },
  async fig9(image) {
    await open(`stability?jobs=${ids['stability/fig9-bending-frequencies']}`);
    const got = await plotReady('#fig9-plot', { traces: 2, points: 300 });
    await shoot(image, card('#fig9-plot'), `${got.traces} traces, ${got.points} points`);
  },
  async fig10(image) {
    const panels = ['fig10a', 'fig10b', 'fig10c'];
    await open(`stability?jobs=${panels.map((p) => ids[`stability/${p}-zB${panels.indexOf(p) + 1}`]).join(',')}`);
    await page.waitForFunction(() => [...document.querySelectorAll('.fig10-plot')].filter((p) => p.querySelector('.main-svg')).length === 3, null, { timeout: 60000 })
      .catch(async () => {
        await page.screenshot({ path: join(outDir, `${image}-failed.png`), fullPage: true });
        throw new Error(`${image}: ${await page.$$eval('.fig10-plot', (e) => e.length)} Fig. 10 panels (3 expected): ${(await page.textContent('.view-stability')).slice(0, 300)}`);
      });
    const k = panels.indexOf(image);
    const sel = `#fig10 > .card:nth-child(${k + 1}) .fig10-plot`;
    const got = await plotReady(sel, { traces: 3, points: 300 });
    const head = await page.textContent(`#fig10 > .card:nth-child(${k + 1})`);
    assert(head.includes(`${'abc'[k]}) z_B`), `${image}: panel ${k + 1} is "${head.slice(0, 40)}"`);
    await shoot(image, `#fig10 > .card:nth-child(${k + 1})`, `${got.traces} traces, ${got.points} points`);
  },
  async fig11(image) {
    await open(`maneuver?plan=${ids['maneuver-plan/fig11-20deg-roll']}`);
    for (const p of ['a', 'b', 'c']) {
      const got = await plotReady(`#fig11${p}-plot`, { traces: 2, points: 200 }); // discrete and continuous switching
      assert(got.traces === 2, `${image}: Fig. 11${p} has ${got.traces} traces`);
    }
    await plotReady('#fig11d-plot', { traces: 2, points: 200 });
    await page.setViewportSize({ width: 1280, height: 1200 }); // the four panels below the sticky top bar, whole
    await shoot(image, '.grid-plots:has(#fig11a-plot)', 'Fig. 11a-d, discrete and continuous');
    await page.setViewportSize({ width: 1280, height: 900 });
  },
  async timelapse(image, scenario) {
    const id = ids[scenario];
    await open(`maneuver?runs=${id}&sel=${id}&plan=${ids['maneuver-plan/fig11-20deg-roll']}`);
    await plotReady('#maneuver-energy-plot', { traces: 1, points: 100 });
    await page.waitForSelector('#maneuver-viewport canvas');
    if ((await page.getAttribute('#snap-overlay', 'aria-pressed')) !== 'true') await page.click('#snap-overlay');
    await page.waitForFunction(() => Number(document.querySelector('#maneuver-viewport').dataset.ghosts) >= 3, null, { timeout: 30000 });
    await page.$eval('#maneuver-fact', (r) => { r.value = '1'; r.dispatchEvent(new Event('input')); }); // the paper's FACT = 1.0
    const ghosts = await page.getAttribute('#maneuver-viewport', 'data-ghosts');
    let colours = 0;
    for (let k = 0; k < 300 && (colours = await canvasColours('#maneuver-viewport canvas')) <= 30; k++) await framesDrawn();
    assert(colours > 30, `${image}: the time-lapse looks blank (${colours} colours)`);
    await shoot(image, '#maneuver-viewport', `${Number(ghosts) + 1} snapshots overlaid, ${colours} colours`);
  },
  // A maneuver history plot with the runs of `scenarios` (the first one selected).
  async history(image, scenarios, plot, { traces = scenarios.length } = {}) {
    const runs = scenarios.map((n) => ids[n]);
    await open(`maneuver?runs=${runs.join(',')}&sel=${runs[0]}&plan=${ids['maneuver-plan/fig11-20deg-roll']}`);
    await page.waitForFunction((n) => document.querySelectorAll('#maneuver-runs .run-row').length === n, runs.length, { timeout: 60000 });
    const got = await plotReady(`#${plot}`, { traces, points: 100 * traces });
    // the four histories share a row: this one's card across the row (the layout's own "wide"), ~880 px
    await page.$eval(`#${plot}`, (p) => p.closest('.card').classList.add('wide'));
    await page.waitForFunction((q) => document.querySelector(q)?._fullLayout?.width > 700, `#${plot}`, { timeout: 10000 })
      .catch(() => assert(false, `${image}: the plot did not widen with its card`));
    await shoot(image, card(`#${plot}`), `${got.traces} traces, ${got.points} points`);
  },
};
const M = 'maneuver/';
const plans = {
  fig5: () => recipes.model('fig5'), fig6: () => recipes.model('fig6'), fig7: () => recipes.model('fig7'), fig8: () => recipes.model('fig8'),
  fig9: () => recipes.fig9('fig9'),
  fig10a: () => recipes.fig10('fig10a'), fig10b: () => recipes.fig10('fig10b'), fig10c: () => recipes.fig10('fig10c'),
  fig11: () => recipes.fig11('fig11'),
  fig12a: () => recipes.timelapse('fig12a', `${M}fig12a-rigid-gravity-correction`),
  fig12b: () => recipes.timelapse('fig12b', `${M}fig12b-no-correction`),
  fig12c: () => recipes.timelapse('fig12c', `${M}fig12c-natural-control`),
  fig12d: () => recipes.timelapse('fig12d', `${M}fig15-shape-and-natural`),
  fig13: () => recipes.history('fig13', [`${M}fig12b-no-correction`, `${M}fig12c-natural-control`], 'maneuver-energy-plot'),
  fig14a: () => recipes.history('fig14a', [`${M}fig14-shape-control`], 'maneuver-energy-plot'),
  fig14b: () => recipes.history('fig14b', [`${M}fig14-shape-control`], 'maneuver-moment-plot', { traces: 3 }),
  fig15a: () => recipes.history('fig15a', [`${M}fig15-shape-and-natural`], 'maneuver-energy-plot'),
  fig15b: () => recipes.history('fig15b', [`${M}fig15-shape-and-natural`], 'maneuver-hub-plot'),
  fig16a: () => recipes.history('fig16a', [`${M}fig16-gain-schedule`, `${M}fig15-shape-and-natural`, `${M}fig16-discrete-actuators`], 'maneuver-energy-plot'),
  fig16b: () => recipes.history('fig16b', [`${M}fig16-gain-schedule`, `${M}fig15-shape-and-natural`, `${M}fig16-discrete-actuators`], 'maneuver-effort-plot'),
  fig16c: () => recipes.history('fig16c', [`${M}fig16-gain-schedule`, `${M}fig15-shape-and-natural`, `${M}fig16-discrete-actuators`], 'maneuver-hub-plot'),
};

mkdirSync(outDir, { recursive: true });
for (const n of wanted) rmSync(join(outDir, `${n}.png`), { force: true }); // an earlier run's picture would pass for this one's
const failures = [];
for (const n of wanted) {
  if (!plans[n]) { failures.push(`${n}: no recipe in figures.mjs`); continue; }
  try { await plans[n](); } catch (e) { failures.push(`${n}: ${e.message.split('\n')[0]}`); log(`FAIL ${n}: ${e.message.split('\n')[0]}`); }
}
await context.close();
if (pageErrors.length) failures.push(`console errors: ${pageErrors.slice(0, 5).join(' | ')}`);
const missing = wanted.filter((n) => !done.includes(n));
log(`${done.length} of ${wanted.length} pictures in ${outDir}`);
if (failures.length || missing.length) {
  console.log(`FAILED:\n  ${failures.join('\n  ')}${missing.length ? `\n  not rendered: ${missing.join(', ')}` : ''}`);
  process.exit(1);
}
console.log(`${done.length} passed, 0 failed`);
process.exit(0);
