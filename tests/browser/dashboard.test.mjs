// Browser test of the dashboard: starts the real `scole serve` on a free loopback port
// with a temporary SQLite file, drives Debian's Chromium through playwright-core, loads
// every view, runs a modes job, a stability sweep, a maneuver plan and maneuver simulations
// through the UI, checks the plots hold data and the console stays clean, and keeps
// screenshots as artifacts.
//
//   node dashboard.test.mjs SCOLE_BINARY [--artifacts DIR] [--web DIR]
//   node dashboard.test.mjs --mock            (against tests/browser/mock-server.mjs)
//   node dashboard.test.mjs --url http://127.0.0.1:8080   (an already running server)
//
// Exit 0 all passed, 1 a check failed, 77 skipped (no node_modules or no Chromium).
import { spawn } from 'node:child_process';
import { createServer } from 'node:net';
import { existsSync, mkdirSync, mkdtempSync, rmSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const SKIP = 77;
const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '../..');
const argv = process.argv.slice(2);
const flag = (n) => argv.includes(n);
const opt = (n, d) => { const i = argv.indexOf(n); return i >= 0 && argv[i + 1] ? argv[i + 1] : d; };
const positional = argv.filter((a, i) => !a.startsWith('--') && !(i > 0 && ['--artifacts', '--web', '--url', '--chromium'].includes(argv[i - 1])));
const webDir = resolve(opt('--web', join(repo, 'web')));
const artifacts = resolve(opt('--artifacts', join(repo, 'build', 'test-artifacts')));
const chromiumPath = opt('--chromium', process.env.CHROMIUM || '/usr/bin/chromium');
const binary = positional[0];
const T0 = Date.now();
const log = (...a) => console.log(`[${((Date.now() - T0) / 1000).toFixed(1).padStart(5)}s]`, ...a);

// ---- skip cleanly when the tools are not there
let chromium;
try {
  const require = createRequire(join(webDir, 'package.json'));
  ({ chromium } = require('playwright-core'));
} catch {
  console.log(`SKIP: playwright-core is not installed in ${webDir}/node_modules (run npm ci in web/)`);
  process.exit(SKIP);
}
if (!existsSync(chromiumPath)) {
  console.log(`SKIP: no Chromium at ${chromiumPath} (apt-get install chromium)`);
  process.exit(SKIP);
}
if (!existsSync(join(webDir, 'vendor', 'plotly.min.js'))) {
  console.log(`SKIP: ${webDir}/vendor is missing (npm ci in web/ creates it)`);
  process.exit(SKIP);
}

// ---- checks bookkeeping
const results = [];
async function check(name, fn, { skipIf } = {}) {
  if (skipIf) {
    results.push({ name, status: 'skipped', note: skipIf });
    log(`SKIP  ${name}: ${skipIf}`);
    return;
  }
  const t = Date.now();
  try {
    await fn();
    results.push({ name, status: 'passed' });
    log(`PASS  ${name} (${Date.now() - t} ms)`);
  } catch (e) {
    results.push({ name, status: 'failed', note: e.message });
    log(`FAIL  ${name}: ${e.message.split('\n')[0]}`);
  }
}
const assert = (c, msg) => { if (!c) throw new Error(msg); };

function freePort() {
  return new Promise((res, rej) => {
    const s = createServer();
    s.once('error', rej);
    s.listen(0, '127.0.0.1', () => { const { port } = s.address(); s.close(() => res(port)); });
  });
}

async function waitHealthy(base, proc, ms = 20000) {
  const until = Date.now() + ms;
  while (Date.now() < until) {
    if (proc && proc.exitCode !== null) throw new Error(`server exited early with code ${proc.exitCode}`);
    try {
      const r = await fetch(`${base}/api/health`, { signal: AbortSignal.timeout(1000) });
      if (r.ok) return await r.json();
    } catch {}
    await new Promise((r) => setTimeout(r, 150)); // pacing of the poll; the deadline is `until`
  }
  throw new Error(`server at ${base} not healthy within ${ms} ms`);
}

// ---- start the server
mkdirSync(artifacts, { recursive: true });
// screenshots of an earlier run would pass for this run's: remove ours first
for (const n of ['model-mode', 'model-static', 'model-cantilever', 'model-no-physics', 'tables', 'stability', 'stability-deformed-reading', 'maneuver', 'maneuver-overlay', 'maneuver-plan', 'jobs', 'offline', 'offline-maneuver'])
  rmSync(join(artifacts, `${n}.png`), { force: true });
const tmp = mkdtempSync(join(tmpdir(), 'scole-browser-'));
let server = null;
let base = opt('--url', '');
let serverLog = '';
if (!base) {
  const port = await freePort();
  base = `http://127.0.0.1:${port}`;
  let cmd, args;
  if (flag('--mock')) [cmd, args] = [process.execPath, [join(here, 'mock-server.mjs'), '--port', String(port), '--web', webDir]];
  else {
    if (!binary || !existsSync(binary)) {
      console.error(`usage: node dashboard.test.mjs SCOLE_BINARY (got ${binary || 'nothing'})`);
      console.log('0 passed, 1 failed');
      process.exit(1);
    }
    [cmd, args] = [binary, ['serve', '--port', String(port), '--db', join(tmp, 'scole.db'), '--web', webDir]];
  }
  log(`starting ${cmd} ${args.join(' ')}`);
  server = spawn(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  server.stdout.on('data', (d) => (serverLog += d));
  server.stderr.on('data', (d) => (serverLog += d));
}
const cleanup = () => {
  if (server && server.exitCode === null) server.kill('SIGTERM');
  rmSync(tmp, { recursive: true, force: true });
};
process.on('exit', cleanup);

let health;
try {
  health = await waitHealthy(base, server);
} catch (e) {
  console.error(e.message, '\n--- server output ---\n', serverLog);
  console.log('0 passed, 1 failed');
  process.exit(1);
}
log(`server healthy: ${JSON.stringify(health)}`);
const presets = await (await fetch(`${base}/api/presets`)).json();
const kindList = (Array.isArray(presets) ? presets : presets.kinds || presets.presets || presets.job_kinds || Object.keys(presets)).map((k) => (typeof k === 'string' ? k : k.name || k.kind));
const hasModes = kindList.includes('modes');
const hasStability = kindList.includes('stability');
const hasManeuver = kindList.includes('maneuver');
const hasPlan = kindList.includes('maneuver-plan');
log(`job kinds on the server: ${kindList.join(', ') || 'none'}`);

// ---- browser
const userData = mkdtempSync(join(tmpdir(), 'scole-chromium-'));
// A fresh, empty profile: launchPersistentContext passes it as --user-data-dir.
const context = await chromium.launchPersistentContext(userData, {
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
  viewport: { width: 1600, height: 1000 },
  acceptDownloads: true,
  deviceScaleFactor: 1,
});
const page = context.pages()[0] || (await context.newPage());
page.setDefaultTimeout(15000);
const consoleErrors = [];
let expectNetworkErrors = false;
page.on('console', (m) => { if (m.type() === 'error' && !expectNetworkErrors) consoleErrors.push(m.text()); });
page.on('pageerror', (e) => consoleErrors.push(`page error: ${e.message}`));
page.on('requestfailed', (r) => { if (!expectNetworkErrors) consoleErrors.push(`request failed: ${r.url()} ${r.failure()?.errorText}`); });
// Distinct (4-bit) colours on a canvas: a blank 3D view has a handful, a drawn structure many.
const canvasColours = (selector) => page.$eval(selector, (c) => {
    const t = document.createElement('canvas'); t.width = 200; t.height = 150;
    const g = t.getContext('2d'); g.drawImage(c, 0, 0, 200, 150);
    const d = g.getImageData(0, 0, 200, 150).data; const set = new Set();
    for (let i = 0; i < d.length; i += 4) set.add((d[i] >> 4) << 8 | (d[i + 1] >> 4) << 4 | d[i + 2] >> 4);
    return set.size;
  });

// Two animation frames: whatever was changed before has been drawn (the 3D views render on
// requestAnimationFrame), without guessing how long that takes.
const framesDrawn = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
// Polls `probe` until it returns a truthy value or `ms` have passed; returns its last value.
async function eventually(probe, ms = 10000) {
  const until = Date.now() + ms;
  let v = await probe();
  while (!v && Date.now() < until) {
    await framesDrawn();
    v = await probe();
  }
  return v;
}

// The colours of a canvas once it shows more than a blank view (or after 10 s, what it shows then).
const drawnColours = async (selector) => {
  let colours = 0;
  await eventually(async () => (colours = await canvasColours(selector)) > 30);
  return colours;
};

const shot = async (name, opts = {}) => {
  const p = join(artifacts, `${name}.png`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.waitForFunction(() => window.scrollY === 0);
  await framesDrawn();
  await page.screenshot({ path: p, fullPage: false, ...opts });
  log(`screenshot ${p}`);
};
const plotPoints = (sel) => page.$$eval(sel, (els) => els.map((e) => Number(e.dataset.points || 0)));

await check('shell loads with five views and the server online', async () => {
  await page.goto(`${base}/`, { waitUntil: 'load' });
  await page.waitForSelector('body[data-ready="true"]');
  const links = await page.$$eval('#nav a', (a) => a.map((x) => x.textContent));
  assert(links.join(',') === 'Model,Tables,Stability,Maneuver,Jobs', `nav is ${links}`);
  await page.waitForSelector('#server-status.online');
});

await check('model view: modes job, 3D structure drawn, mode animated with FACT', async () => {
  await page.goto(`${base}/#/model`);
  await page.waitForSelector('#mode-table tbody tr[data-mode="0"]', { timeout: 60000 });
  const n = await page.$$eval('#mode-table tbody tr', (r) => r.length);
  assert(n >= 10, `only ${n} rows in the mode list`);
  const nodes = Number(await page.getAttribute('#model-viewport', 'data-nodes'));
  assert(nodes > 10, `viewport has ${nodes} nodes`);
  const title = await page.textContent('#mode-title');
  assert(/Hz/.test(title), `mode title "${title}" has no frequency`);
  // the canvas shows more than a blank background
  const colours = await drawnColours('#model-viewport canvas');
  assert(colours > 30, `3D canvas looks blank (${colours} colours)`);
  await page.$eval('#fact', (r) => { r.value = '1.5'; r.dispatchEvent(new Event('input')); });
  assert((await page.textContent('#mode-title')).includes('FACT 1.5'), 'FACT change not shown');
  await page.click('#mode-table tbody tr[data-mode="6"]');
  await page.click('#anim-toggle'); // pause: the shape is shown at its peak (drawn by the next frames)
  await page.waitForFunction(() => document.querySelector('#anim-toggle').textContent === 'Animate');
  await shot('model-mode');
  await page.click('#anim-toggle');
  await page.click('#mode-table tbody tr[data-mode="static"]');
  await page.waitForFunction(() => /Static deflection/.test(document.querySelector('#mode-title')?.textContent), null, { timeout: 10000 })
    .catch(async () => assert(false, `static deflection not selected: "${await page.textContent('#mode-title')}"`));
  await shot('model-static');
}, { skipIf: hasModes ? '' : 'the server has no "modes" kind yet' });

await check('model view: cantilever case at 180 deg roll', async () => {
  await page.selectOption('#model-case', 'cantilever');
  await page.fill('#model-roll', '180');
  await page.click('#model-compute');
  await page.waitForFunction(() => document.querySelector('#model-compute') && !document.querySelector('#model-compute').disabled, null, { timeout: 60000 });
  const err = await page.$('.model-status .notice.error');
  assert(!err, `error shown: ${err && (await err.textContent())}`);
  await page.waitForSelector('#mode-table tbody tr[data-mode="0"]');
  await shot('model-cantilever');
}, { skipIf: hasModes ? '' : 'the server has no "modes" kind yet' });

await check('model view: a custom structure posted as JSON is drawn and animated; a bad field is named', async () => {
  await page.goto(`${base}/#/model?structure=custom`);
  await page.waitForSelector('#model-json:not([hidden])');
  await page.evaluate(() => localStorage.removeItem('scole.model.custom'));
  await page.click('#model-json-example');
  await page.click('#model-compute');
  await page.waitForSelector('#mode-table tbody tr[data-mode="0"]', { timeout: 60000 });
  const nodes = Number(await page.getAttribute('#model-viewport', 'data-nodes'));
  assert(nodes >= 3, `viewport has ${nodes} nodes for the example cantilever`);
  const f1 = Number(await page.textContent('#mode-table tbody tr[data-mode="0"] td.num'));
  assert(f1 > 0.5 && f1 < 5, `first mode of the 9-ft cantilever with a tip mass is ${f1} Hz`);
  await page.click('#mode-table tbody tr[data-mode="0"]');
  assert(/Mode 1/.test(await page.textContent('#mode-title')), 'mode 1 not selected');
  assert((await drawnColours('#model-viewport canvas')) > 30, '3D canvas blank for the custom structure');
  await shot('model-custom');
  // the text survives a reload (localStorage) and a bad value is named by the server
  const text = JSON.parse(await page.inputValue('#model-json'));
  text.members[0].EI = -5;
  await page.fill('#model-json', JSON.stringify(text));
  await page.reload();
  await page.waitForSelector('#model-json:not([hidden])');
  assert(JSON.parse(await page.inputValue('#model-json')).members[0].EI === -5, 'custom structure lost on reload');
  await page.click('#model-compute');
  await page.waitForSelector('.model-status .notice.error', { timeout: 30000 });
  const msg = await page.textContent('.model-status .notice.error');
  assert(msg.includes('members[0].EI'), `the error does not name the field: "${msg}"`);
  await page.fill('#model-json', '{"nodes": [[0,0,0]');
  await page.click('#model-compute');
  await page.waitForSelector('#model-json-error');
  assert(/line 1, column/.test(await page.textContent('#model-json-error')), 'a JSON syntax error names no position');
  await page.click('#model-json-example');
}, { skipIf: hasModes ? '' : 'the server has no "modes" kind yet' });

await check('model view without physics: plain-words notice', async () => {
  await page.goto(`${base}/#/model`);
  await page.waitForSelector('.notice.warn');
  await shot('model-no-physics');
}, { skipIf: hasModes ? 'physics present' : '' });

await check('tables view: Tables 4 and 5 with paper and engine values', async () => {
  await page.goto(`${base}/#/tables`);
  await page.waitForSelector('table[data-table="4"] tbody tr');
  const rows4 = await page.$$eval('table[data-table="4"] tbody tr', (r) => r.length);
  assert(rows4 === 21, `Table 4 has ${rows4} rows (20 modes + summary expected)`);
  if (hasModes) {
    await page.waitForFunction(() => document.querySelectorAll('#table4 .badge, #table5 .badge').length >= 6 && !document.querySelector('#table4 td.num')?.textContent.includes('…'), null, { timeout: 90000 });
    const compared = await page.$$eval('td[data-status="pass"], td[data-status="fail"]', (t) => t.length);
    assert(compared > 50, `only ${compared} compared cells`);
  }
  await shot('tables', { fullPage: true });
});

await check('stability view: sweep through the UI, Fig. 10 and Fig. 9 plotted', async () => {
  await page.goto(`${base}/#/stability`);
  await page.waitForSelector('#stability-run');
  await page.fill('#roll-step', '5');
  await page.click('#stability-run');
  await page.waitForSelector('#stability-jobs .progress');
  await page.waitForFunction(() => {
    const plots = [...document.querySelectorAll('.fig10-plot, #fig9-plot')];
    return plots.length >= 3 && plots.every((p) => Number(p.dataset.points) > 0) && !document.querySelector('#stability-run').disabled;
  }, null, { timeout: 90000 });
  const pts = await plotPoints('.fig10-plot');
  assert(pts.every((p) => p > 10), `Fig. 10 points: ${pts}`);
  await page.waitForSelector('#fig9-plot .main-svg');
  const f9 = await plotPoints('#fig9-plot');
  assert(f9[0] > 10, `Fig. 9 points: ${f9}`);
  const titles = await page.$$eval('.fig10-plot .g-xtitle, .fig10-plot .g-ytitle, #fig9-plot .g-xtitle, #fig9-plot .g-ytitle', (e) => e.map((x) => x.textContent));
  assert(titles.length >= 6 && titles.every((t) => /\(.+\)/.test(t)), `axis titles without units: ${titles}`);
  await shot('stability', { fullPage: true });
}, { skipIf: hasStability ? '' : 'the server has no "stability" kind yet' });

await check('stability view: the deformed reading of the gravity moment', async () => {
  assert(await page.isVisible('#stability-reading'), 'no reading selector');
  await page.selectOption('#stability-reading', 'deformed');
  await page.click('#stability-run');
  await page.waitForFunction(() => {
    const plots = [...document.querySelectorAll('.fig10-plot, #fig9-plot')];
    return document.querySelector('.fig10-plot') && /deformed S_B/.test(document.querySelector('#fig10').textContent) &&
      plots.every((p) => Number(p.dataset.points) > 0) && !document.querySelector('#stability-run').disabled;
  }, null, { timeout: 90000 });
  const err = await page.$('#stability-view-errors .notice.error, .view-stability .notice.error');
  assert(!err, `error shown: ${err && (await err.textContent())}`);
  await shot('stability-deformed-reading', { fullPage: true });
}, { skipIf: hasStability ? '' : 'the server has no "stability" kind yet' });

// ---- Maneuver view: the plan (Fig. 11) and the simulation (Figs. 12-16)
const axisTitles = (sel) => page.$$eval(`${sel} .g-xtitle, ${sel} .g-ytitle, ${sel} .g-y2title`, (e) => e.map((x) => x.textContent));
const traceCount = (sel) => page.$eval(sel, (p) => Number(p.dataset.traces || 0));
const maneuverErrors = async () => {
  const err = await page.$('.view-maneuver .notice.error');
  return err ? err.textContent() : '';
};

await check('maneuver view: minimum-time plan, Fig. 11 with discrete and continuous switching', async () => {
  await page.goto(`${base}/#/maneuver`);
  await page.waitForSelector('#plan-run');
  await page.fill('#plan-dt', '0.05');
  await page.fill('#plan-angle', '20');
  await page.click('#plan-run');
  await page.waitForFunction(() => {
    const plots = [...document.querySelectorAll('.fig11-plot')];
    return plots.length === 4 && plots.every((p) => Number(p.dataset.points) > 0) && !document.querySelector('#plan-run').disabled &&
      document.querySelector('#plan-facts dd[data-fact="final"]');
  }, null, { timeout: 30000 });
  assert(!(await maneuverErrors()), `error shown: ${await maneuverErrors()}`);
  for (const id of ['a', 'b', 'c']) {
    const n = await traceCount(`#fig11${id}-plot`);
    assert(n === 2, `Fig. 11${id} has ${n} traces (discrete and continuous switching expected)`);
  }
  const pts = await plotPoints('.fig11-plot');
  assert(pts.every((p) => p >= 200), `Fig. 11 points: ${pts}`);
  const paper = await page.textContent('#plan-facts dd[data-fact="paper"]');
  assert(/4\.77 s/.test(paper), `paper final time shown as "${paper}"`);
  const final = Number.parseFloat(await page.textContent('#plan-facts dd[data-fact="final"]'));
  const rigid = Number.parseFloat(await page.textContent('#plan-facts dd[data-fact="rigid"]'));
  assert(final > 0 && rigid > 0 && final > rigid, `final time ${final} s, rigid bang-bang ${rigid} s`);
  const titles = await axisTitles('.fig11-plot');
  assert(titles.length >= 9 && titles.every((t) => /\(.+\)/.test(t)), `axis titles without units: ${titles}`);
  const section = await page.$('#plan-run');
  const planSplit = await section.evaluateHandle((b) => b.closest('.split'));
  await planSplit.asElement().screenshot({ path: join(artifacts, 'maneuver-plan.png') });
  log(`screenshot ${join(artifacts, 'maneuver-plan.png')}`);
}, { skipIf: hasPlan ? '' : 'the server has no "maneuver-plan" kind yet' });

await check('maneuver view: Fig. 15 scenario as a job, energy, hub rotation, moments, effort and summary', async () => {
  await page.goto(`${base}/#/maneuver`);
  await page.waitForSelector('#maneuver-scenario option[value="maneuver/fig15-shape-and-natural"]', { state: 'attached' });
  await page.selectOption('#maneuver-scenario', 'maneuver/fig15-shape-and-natural');
  assert(await page.inputValue('#maneuver-control') === 'natural', 'the scenario did not set natural control');
  assert(await page.isChecked('#maneuver-shape'), 'the scenario did not set shape control');
  const t = Date.now();
  await page.click('#maneuver-run');
  await page.waitForFunction(() => {
    if (document.querySelector('#maneuver-msg .notice.error')) return true; // fail now, not at the timeout
    const ids = ['maneuver-energy-plot', 'maneuver-hub-plot', 'maneuver-moment-plot', 'maneuver-effort-plot'];
    return ids.every((id) => Number(document.getElementById(id)?.dataset.points) > 0) && !document.querySelector('#maneuver-run').disabled &&
      document.querySelectorAll('#maneuver-runs .run-row').length === 1;
  }, null, { timeout: 60000 });
  assert(!(await maneuverErrors()), `error shown: ${await maneuverErrors()}`);
  log(`maneuver job ran and plotted in ${Date.now() - t} ms`);
  const pts = await plotPoints('#maneuver-energy-plot, #maneuver-hub-plot, #maneuver-effort-plot');
  assert(pts.every((p) => p > 100), `plot points: ${pts}`);
  assert(await traceCount('#maneuver-moment-plot') >= 3, 'shuttle moments x, y, z not all plotted');
  const titles = await axisTitles('.view-maneuver .plot');
  assert(titles.length >= 16 && titles.every((x) => /\(.+\)/.test(x)), `axis titles without units: ${titles}`);
  // summary against the paper
  const end = await page.$$eval('#maneuver-summary tr[data-key="end"] td', (td) => td.map((x) => x.textContent));
  assert(end.length === 3 && /4\.77/.test(end[1]) && Number.parseFloat(end[2]) > 0, `maneuver end row: ${end}`);
  const steady = await page.$$eval('#maneuver-summary tr[data-key="steady"] td', (td) => td.map((x) => x.textContent));
  assert(/-26/.test(steady[1]) && Number.isFinite(Number.parseFloat(steady[2])), `steady moment row: ${steady}`);
  assert(/mode \d+/.test(await page.textContent('#maneuver-summary tr[data-key="dominant"] td:last-child')), 'no dominant mode');
  // log axis and per-mode energies
  await page.check('#energy-log');
  await page.waitForFunction(() => document.querySelector('#maneuver-energy-plot')._fullLayout?.yaxis?.type === 'log');
  await page.check('#energy-modes');
  await page.waitForFunction(() => Number(document.querySelector('#maneuver-energy-plot').dataset.traces) > 2);
  const modes = await traceCount('#maneuver-energy-plot');
  assert(modes >= 10, `only ${modes} energy traces with the modes on`);
  // time-lapse on the 3D structure (Fig. 12)
  if (await page.$('#maneuver-viewport canvas')) {
    await page.$eval('#snap-index', (r) => { r.value = '3'; r.dispatchEvent(new Event('input')); });
    await page.$eval('#maneuver-fact', (r) => { r.value = '40'; r.dispatchEvent(new Event('input')); });
    const title = await page.textContent('#snap-title');
    assert(/t = .* s · θ = /.test(title) && /FACT 40/.test(title), `time-lapse title "${title}"`);
    const colours = await drawnColours('#maneuver-viewport canvas');
    assert(colours > 30, `3D time-lapse looks blank (${colours} colours)`);
  }
  await page.uncheck('#energy-log');
  await shot('maneuver', { fullPage: true });
}, { skipIf: hasManeuver ? '' : 'the server has no "maneuver" kind yet' });

await check('maneuver view: a second run overlaid (no control at all, Figs. 12b/13a)', async () => {
  await page.uncheck('#energy-modes');
  await page.selectOption('#maneuver-scenario', 'maneuver/fig12b-no-correction');
  assert(await page.inputValue('#maneuver-control') === 'none' && !(await page.isChecked('#maneuver-shape')), 'Fig. 12b has neither vibration nor shape control');
  await page.click('#maneuver-run');
  await page.waitForFunction(() => document.querySelectorAll('#maneuver-runs .run-row').length === 2 || document.querySelector('#maneuver-msg .notice.error'), null, { timeout: 60000 });
  assert(!(await maneuverErrors()), `error shown: ${await maneuverErrors()}`);
  await page.waitForFunction(() => ['maneuver-energy-plot', 'maneuver-hub-plot', 'maneuver-effort-plot'].every((id) => document.getElementById(id).dataset.traces === '2'));
  const cols = await page.$$eval('#maneuver-summary thead th', (th) => th.length);
  assert(cols === 4, `summary has ${cols} columns (quantity, paper and two runs expected)`);
  await page.check('#energy-log'); // the two energies differ by orders of magnitude
  await page.waitForFunction(() => document.querySelector('#maneuver-energy-plot')._fullLayout?.yaxis?.type === 'log');
  await shot('maneuver-overlay', { fullPage: true });
  await page.uncheck('#energy-log');
  // untick the first run: the overlays keep the second only
  await page.uncheck('#maneuver-runs .run-row[data-run="1"] input');
  await page.waitForFunction(() => document.getElementById('maneuver-energy-plot').dataset.traces === '1');
  await page.check('#maneuver-runs .run-row[data-run="1"] input');
}, { skipIf: hasManeuver ? '' : 'the server has no "maneuver" kind yet' });

await check('maneuver view without the maneuver kinds: plain-words notice', async () => {
  await page.goto(`${base}/#/maneuver`);
  await page.waitForSelector('.view-maneuver .notice.warn');
  const text = await page.textContent('.view-maneuver .notice.warn');
  assert(/does not offer the "maneuver/.test(text), `notice: ${text}`);
  await page.click('#maneuver-run');
  await page.waitForSelector('.toast.error');
  await page.click('.toast.error .toast-close');
}, { skipIf: hasManeuver ? 'maneuver kinds present' : '' });

await check('maneuver view: bad input refused in plain words before a job is sent', async () => {
  await page.selectOption('#maneuver-scenario', 'maneuver/fig15-shape-and-natural');
  await page.fill('#maneuver-R', '0');
  await page.click('#maneuver-run');
  await page.waitForSelector('.toast.error');
  const text = await page.textContent('.toast.error');
  assert(/R must be a number between 0.000001 and/.test(text), `toast: ${text}`);
  await page.click('.toast.error .toast-close');
  await page.fill('#maneuver-R', '0.01');
}, { skipIf: hasManeuver ? '' : 'the server has no "maneuver" kind yet' });

await check('jobs view: list, CSV and JSON download, cancel', async () => {
  await page.goto(`${base}/#/jobs`);
  await page.waitForSelector('#jobs-table tbody tr');
  if (kindList.includes('selftest')) {
    await page.click('#jobs-selftest');
    await page.waitForSelector('#jobs-table tbody tr[data-status="running"] button.danger, #jobs-table tbody tr[data-status="queued"] button.danger', { timeout: 10000 });
    await page.click('#jobs-table tbody tr button.danger');
    await page.waitForSelector('#jobs-table tbody tr[data-status="cancelled"]', { timeout: 15000 });
    await page.evaluate(() => window.scole.api.submitJob({ kind: 'selftest', params: { steps: 3, step_ms: 10 } }));
  }
  await page.waitForSelector('#jobs-table tbody tr[data-status="succeeded"]', { timeout: 20000 });
  const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#jobs-table tbody tr[data-status="succeeded"] button:text("CSV")')]);
  const csvText = readFileSync(await csv.path(), 'utf8');
  assert(csvText.split('\n').length > 1 && csvText.includes(','), 'CSV download is empty');
  const [js] = await Promise.all([page.waitForEvent('download'), page.click('#jobs-table tbody tr[data-status="succeeded"] button:text("JSON")')]);
  JSON.parse(readFileSync(await js.path(), 'utf8'));
  await shot('jobs');
});

await check('no console errors while the server is up', async () => {
  assert(consoleErrors.length === 0, `console errors:\n  ${consoleErrors.join('\n  ')}`);
});

await check('server down: plain-words error, no hang, retry offered', async () => {
  assert(server, 'needs a server this test started');
  expectNetworkErrors = true;
  server.kill('SIGTERM');
  await new Promise((r) => server.once('exit', r));
  const t = Date.now();
  await page.click('#jobs-refresh');
  await page.waitForSelector('.notice.error', { timeout: 12000 });
  const text = await page.textContent('.notice.error');
  assert(/Cannot reach the SCOLE server|did not answer/.test(text), `error text: ${text}`);
  assert(await page.$('.notice.error button'), 'no Retry button');
  await page.waitForSelector('#banner:not([hidden])', { timeout: 15000 });
  log(`offline error shown after ${Date.now() - t} ms`);
  await shot('offline');
}, { skipIf: server ? '' : 'server not started by this test' });

await check('server down: the maneuver view says so in plain words, no hang', async () => {
  assert(server && server.exitCode !== null, 'needs the server stopped by the previous check');
  await page.evaluate(() => { location.hash = '#/maneuver'; });
  await page.waitForSelector('#maneuver-run');
  await page.fill('#maneuver-duration', '7'); // a spec not in the page's cache
  const t = Date.now();
  await page.click('#maneuver-run');
  await page.waitForSelector('#maneuver-msg .notice.error', { timeout: 12000 });
  const text = await page.textContent('#maneuver-msg .notice.error');
  assert(/Cannot reach the SCOLE server|did not answer/.test(text), `error text: ${text}`);
  assert(await page.$('#maneuver-msg .notice.error button'), 'no Retry button');
  assert(!(await page.isDisabled('#maneuver-run')), 'the Run button stayed disabled');
  log(`maneuver offline error shown after ${Date.now() - t} ms`);
  await shot('offline-maneuver');
}, { skipIf: server && hasManeuver ? '' : 'server not started by this test, or no "maneuver" kind' });

await context.close();
rmSync(userData, { recursive: true, force: true });
const count = (s) => results.filter((r) => r.status === s).length;
for (const r of results.filter((x) => x.status === 'failed')) console.log(`\nFAILED: ${r.name}\n  ${r.note}`);
if (count('failed')) console.log(`\n--- server output (tail) ---\n${serverLog.slice(-3000)}`);
console.log(`\nscreenshots in ${artifacts}`);
console.log(`${count('passed')} passed, ${count('failed')} failed${count('skipped') ? `, ${count('skipped')} skipped` : ''}`);
process.exit(count('failed') ? 1 : 0);
