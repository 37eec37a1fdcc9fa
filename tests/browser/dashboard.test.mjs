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
for (const n of ['model-mode', 'model-static', 'model-cantilever', 'model-no-physics', 'model-amplitude', 'model-custom', 'tables', 'stability', 'stability-deformed-reading', 'stability-elastic-only', 'maneuver', 'maneuver-overlay', 'maneuver-plan', 'maneuver-timelapse', 'studies', 'jobs', 'offline', 'offline-maneuver'])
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

// ---- accessibility: axe-core from web/node_modules, injected into the page
const requireWeb = createRequire(join(webDir, 'package.json'));
let axePath = '';
try { axePath = requireWeb.resolve('axe-core/axe.min.js'); } catch { /* reported by the check */ }
async function axeFindings() {
  if (!(await page.evaluate(() => !!window.axe))) await page.addScriptTag({ path: axePath });
  const r = await page.evaluate(() => window.axe.run(document, { resultTypes: ['violations'] }));
  return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical')
    .map((v) => `${v.impact} ${v.id}: ${v.help} (${v.nodes.length}×, e.g. ${v.nodes[0]?.target?.join(' ')})`);
}

// A view is ready when its data is on screen (the views re-fetch their last results themselves).
const READY = {
  model: hasModes ? '#mode-table tbody tr[data-mode="0"]' : '.view-model .notice.warn',
  tables: hasModes ? '#table5 .badge' : '#table4',
  stability: hasStability ? '.fig10-plot .main-svg' : '.view-stability .notice.warn',
  maneuver: hasPlan ? '#fig11a-plot .main-svg' : '.view-maneuver .notice.warn',
  studies: '#study-run, .view-studies .notice.warn',
  jobs: '#jobs-table tbody tr',
};
async function waitReady(id) {
  await page.waitForSelector(READY[id], { timeout: 90000 });
  if (id === 'tables' && hasModes) // all six cases, not only the first
    await page.waitForFunction(() => document.querySelectorAll('#table4 .badge, #table5 .badge').length >= 6, null, { timeout: 90000 });
}
async function openView(id, { viaNav = false } = {}) {
  if (viaNav) {
    if (await page.isVisible('#nav-toggle')) await page.click('#nav-toggle');
    await page.click(`#nav a[data-view="${id}"]`);
  } else await page.evaluate((v) => { location.hash = `#/${v}`; }, id);
  await page.waitForSelector(`.view-${id} h1`);
  await waitReady(id);
  if (id === 'maneuver' && hasManeuver) await page.waitForSelector('#maneuver-energy-plot .main-svg', { timeout: 60000 }).catch(() => {});
  await framesDrawn();
}
// A reload aborts the page's requests in flight (net::ERR_ABORTED): expected, not an error.
async function reloadPage() {
  expectNetworkErrors = true;
  try {
    await page.reload({ waitUntil: 'load' });
  } finally {
    expectNetworkErrors = false;
  }
}
const download = async (click) => {
  const [d] = await Promise.all([page.waitForEvent('download'), click()]);
  return { name: d.suggestedFilename(), path: await d.path() };
};
// Checks a CSV export: commented metadata lines first (with the wanted keys), then exactly one header.
function checkCsv(text, { keys = [], header }) {
  const lines = text.trim().split('\n');
  assert(lines[0].startsWith('# '), `CSV does not start with a metadata line: "${lines[0]}"`);
  for (const k of keys) assert(lines.some((l) => l.startsWith(`# ${k}: `) && l.length > k.length + 4), `CSV has no "# ${k}:" line`);
  const data = lines.filter((l) => !l.startsWith('#'));
  assert(data[0].startsWith(header), `CSV header is "${data[0]}"`);
  assert(data.filter((l) => l.startsWith(header)).length === 1, 'CSV repeats its header');
  assert(data.length > 1, 'CSV has no data rows');
}

await check('shell loads with six views and the server online', async () => {
  await page.goto(`${base}/`, { waitUntil: 'load' });
  await page.waitForSelector('body[data-ready="true"]');
  const links = await page.$$eval('#nav a', (a) => a.map((x) => x.textContent));
  assert(links.join(',') === 'Model,Tables,Stability,Maneuver,Studies,Jobs', `nav is ${links}`);
  await page.waitForSelector('#server-status.online');
});

await check('shell renders before the server data: navigation, heading and a waiting line', async () => {
  let release;
  const gate = new Promise((r) => (release = r));
  await page.route('**/api/presets', async (route) => { await gate; await route.continue(); });
  try {
    expectNetworkErrors = true; // a new document (not a hash change) aborts the old one's requests
    await page.goto(`${base}/?fresh#/tables`, { waitUntil: 'load' });
    expectNetworkErrors = false;
    await page.waitForSelector('#nav a[data-view="jobs"]');
    await page.waitForSelector('.view-tables h1');
    await page.waitForSelector('#meta-loading');
  } finally {
    release();
  }
  expectNetworkErrors = false;
  await page.waitForSelector('#meta-loading', { state: 'detached' });
  await page.unroute('**/api/presets');
  // back to the address the other checks use, once nothing is in flight (a new document aborts requests)
  await waitReady('tables');
  await page.goto(`${base}/#/tables`, { waitUntil: 'load' });
  await waitReady('tables');
});

await check('an unknown route shows a not-found notice, not another view', async () => {
  await page.evaluate(() => { location.hash = '#/no-such-view'; });
  await page.waitForSelector('#not-found');
  assert(/no view called "no-such-view"/.test(await page.textContent('#not-found')), 'notice does not name the route');
  assert(!(await page.$('#nav a.active')), 'a view is marked active for an unknown route');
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

// Pixels at the yellow end of the amplitude colour map (#fde725); the part colours have none.
const yellowPixels = (selector) => page.$eval(selector, (c) => {
  const t = document.createElement('canvas'); t.width = 400; t.height = 300;
  const g = t.getContext('2d'); g.drawImage(c, 0, 0, 400, 300);
  const d = g.getImageData(0, 0, 400, 300).data; let n = 0;
  for (let i = 0; i < d.length; i += 4) if (d[i] > 200 && d[i + 1] > 190 && d[i + 2] < 110) n++;
  return n;
});

await check('model view: colour by amplitude; a node picked in 3D names its number, name and position', async () => {
  await page.waitForSelector('#mode-table tbody tr[data-mode="0"]', { timeout: 60000 });
  await page.click('#mode-table tbody tr[data-mode="6"]');
  if ((await page.textContent('#anim-toggle')) === 'Pause') await page.click('#anim-toggle');
  await framesDrawn();
  assert((await yellowPixels('#model-viewport canvas')) === 0, 'yellow pixels before the amplitude colours are on');
  await page.click('#model-color');
  assert(await page.getAttribute('#model-color', 'aria-pressed') === 'true', 'colour toggle not pressed');
  await page.waitForSelector('#model-amp-legend', { state: 'visible' });
  const yellow = await eventually(async () => (await yellowPixels('#model-viewport canvas')) > 0);
  assert(yellow, 'no pixel at the high end of the amplitude colour map');
  await shot('model-amplitude');
  // find a node under the pointer: synthetic pointer moves inside the page (the readout is
  // synchronous), then a real click there
  const hit = await page.$eval('#model-viewport canvas', (c) => {
    const r = c.getBoundingClientRect();
    const tip = document.querySelector('.tooltip3d');
    for (let y = 0.2; y <= 0.8; y += 0.01) {
      for (let x = 0.2; x <= 0.8; x += 0.01) {
        // whole pixels: the click that follows reports integer coordinates
        const ev = { clientX: Math.round(r.left + x * r.width), clientY: Math.round(r.top + y * r.height), bubbles: true };
        if (document.elementFromPoint(ev.clientX, ev.clientY) !== c) continue; // under an overlay
        c.dispatchEvent(new PointerEvent('pointermove', ev));
        if (!tip.hidden && /^Node \d+/.test(tip.textContent)) return { x: ev.clientX, y: ev.clientY, tip: tip.textContent };
      }
    }
    return null;
  });
  assert(hit, 'no node under the pointer anywhere in the middle of the 3D view');
  assert(/\(-?[\d.]+, -?[\d.]+, -?[\d.]+\) ft/.test(hit.tip) && /amplitude \d+ % of max/.test(hit.tip), `node readout "${hit.tip}"`);
  await page.mouse.click(hit.x, hit.y);
  await page.waitForSelector('#model-node-info', { state: 'visible' });
  const picked = await page.getAttribute('#model-viewport', 'data-picked-node');
  assert((await page.textContent('#model-node-info')).startsWith(`Node ${picked}`), 'the pinned readout names another node');
  await page.click('#model-color');
  assert(await page.getAttribute('#model-color', 'aria-pressed') === 'false', 'colour toggle not released');
  await page.click('#anim-toggle');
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

await check('model view: the mode list is one tab stop; arrow keys move the selection', async () => {
  await page.click('#mode-table tbody tr[data-mode="3"]');
  const stops = await page.$$eval('#mode-table [tabindex="0"]', (e) => e.length);
  assert(stops === 1, `${stops} tab stops in the mode list`);
  await page.focus('#mode-table tbody tr[data-mode="3"]');
  await page.keyboard.press('ArrowDown');
  await page.waitForSelector('#mode-table tbody tr[data-mode="4"][aria-selected="true"]');
  assert((await page.getAttribute('#mode-title', 'data-mode')) === '5', 'ArrowDown did not show mode 5');
  const focused = await page.evaluate(() => document.activeElement?.dataset.mode);
  assert(focused === '4', `focus on row ${focused}`);
}, { skipIf: hasModes ? '' : 'the server has no "modes" kind yet' });

await check('model view: case, roll and mode survive a view switch and a reload', async () => {
  const want = await page.getAttribute('#mode-title', 'data-mode');
  await openView('tables', { viaNav: true });
  await openView('model', { viaNav: true });
  const same = async (when) => {
    await page.waitForFunction((m) => document.querySelector('#mode-title')?.dataset.mode === m, want, { timeout: 30000 })
      .catch(async () => assert(false, `${when}: mode ${await page.getAttribute('#mode-title', 'data-mode')} shown, ${want} expected`));
    assert(await page.inputValue('#model-case') === 'cantilever', `${when}: case is ${await page.inputValue('#model-case')}`);
    assert(await page.inputValue('#model-roll') === '180', `${when}: roll is ${await page.inputValue('#model-roll')}`);
  };
  await same('after a view switch');
  assert(/job=/.test(page.url()), `the address names no job: ${page.url()}`);
  await reloadPage();
  await page.waitForSelector(READY.model, { timeout: 60000 });
  await same('after a reload');
}, { skipIf: hasModes ? '' : 'the server has no "modes" kind yet' });

await check('model view: field messages from params_schema; no rounding; a 400 goes to its field without Retry', async () => {
  await page.fill('#model-count', '2.5');
  await page.click('#model-compute');
  await page.waitForSelector('#model-count-error:not([hidden])');
  assert(/whole number \(2\.5 is not\)/.test(await page.textContent('#model-count-error')), `message: ${await page.textContent('#model-count-error')}`);
  assert(await page.getAttribute('#model-count', 'aria-invalid') === 'true', 'field not marked invalid');
  const max = Number(await page.getAttribute('#model-count', 'max'));
  assert(Number.isFinite(max) && max >= 20, `Modes field has no schema maximum (${max})`);
  await page.fill('#model-count', String(max + 1));
  await page.click('#model-compute');
  await page.waitForFunction((m) => document.querySelector('#model-count-error')?.textContent.includes(`and ${m}`), max);
  await page.fill('#model-count', String(max));
  await page.waitForSelector('#model-count-error', { state: 'hidden' });
  // the server's refusal (400 naming params.count) is shown at the field, with no Retry
  expectNetworkErrors = true;
  await page.route('**/api/jobs', (route) => (route.request().method() === 'POST'
    ? route.fulfill({ status: 400, contentType: 'application/json', body: JSON.stringify({ error: { code: 'invalid_field', message: 'params.count: must be at most 7 here', field: 'params.count' } }) })
    : route.continue()));
  try {
    await page.fill('#model-count', '11');
    await page.click('#model-compute');
    await page.waitForFunction(() => /at most 7/.test(document.querySelector('#model-count-error')?.textContent || ''));
    assert(!(await page.$('.model-status .notice.error button')), 'a Retry button for a refused request');
  } finally {
    await page.unroute('**/api/jobs');
    expectNetworkErrors = false;
  }
  await page.fill('#model-count', '20');
  await page.click('#model-compute');
  await page.waitForSelector('#model-count-error', { state: 'hidden' });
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
  // a slender tube: ~30 colours where a blank view has 1 (the lab structure has > 100)
  let colours = 0;
  await eventually(async () => (colours = await canvasColours('#model-viewport canvas')) > 10);
  assert(colours > 10, `3D canvas blank for the custom structure (${colours} colours)`);
  await shot('model-custom');
  // the text survives a reload (localStorage) and a bad value is named by the server
  const text = JSON.parse(await page.inputValue('#model-json'));
  text.members[0].EI = -5;
  await page.fill('#model-json', JSON.stringify(text));
  expectNetworkErrors = true; // the server's 400 for the bad EI: Chromium logs "Failed to load resource"
  await reloadPage();
  expectNetworkErrors = true;
  await page.waitForSelector('#model-json:not([hidden])');
  assert(JSON.parse(await page.inputValue('#model-json')).members[0].EI === -5, 'custom structure lost on reload');
  await page.click('#model-compute');
  await page.waitForSelector('.model-status .notice.error', { timeout: 30000 });
  const msg = await page.textContent('.model-status .notice.error');
  assert(msg.includes('members[0].EI'), `the error does not name the field: "${msg}"`);
  expectNetworkErrors = false;
  await page.fill('#model-json', '{"nodes": [[0,0,0]');
  await page.click('#model-compute');
  await page.waitForSelector('#model-json-error');
  assert(/line 1, column/.test(await page.textContent('#model-json-error')), 'a JSON syntax error names no position');
  await page.click('#model-json-example');
  // back to the laboratory structure (the view keeps the last choice for the later checks)
  await page.selectOption('#model-structure', 'lab');
  await page.waitForSelector('#model-json', { state: 'hidden' });
  await page.waitForFunction(() => /laboratory|Actual/.test(document.querySelector('#model-case')?.selectedOptions[0]?.textContent || '') && document.querySelector('#mode-table tbody tr[data-mode="0"]'), null, { timeout: 60000 });
}, { skipIf: hasModes ? '' : 'the server has no "modes" kind yet' });

// A result that lands as the user follows a link rewrites the address (replaceState) before the
// browser dispatches the hashchange: the link's state must win (seen in CI, where the count-20
// job of the check before finished just as the custom-structure link was followed).
await check('a link followed while a view rewrites its address opens what the link says', async () => {
  await page.evaluate(() => {
    location.hash = '#/model?structure=custom';
    history.replaceState(null, '', '#/model?case=actual'); // the late write, before hashchange
  });
  await page.waitForSelector('#model-json', { state: 'visible', timeout: 15000 });
  assert(await page.inputValue('#model-structure') === 'custom', `structure ${await page.inputValue('#model-structure')} shown, custom expected`);
  await page.selectOption('#model-structure', 'lab');
  await page.waitForSelector('#model-json', { state: 'hidden' });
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

await check('stability view: the default sweep runs when the view opens; the paper\'s statements flagged', async () => {
  await page.goto(`${base}/#/stability`);
  await page.waitForFunction(() => document.querySelectorAll('.fig10-plot').length >= 2 &&
    [...document.querySelectorAll('.fig10-plot')].every((p) => Number(p.dataset.points) > 0), null, { timeout: 90000 });
  const verdicts = await page.$$eval('#stable-ranges tbody tr', (r) => r.map((x) => x.dataset.verdict));
  assert(verdicts.length === 2 && verdicts.every((v) => v === 'agrees' || v === 'differs'), `verdicts: ${verdicts}`);
  const notes = await page.$$eval('.fig10-plot .annotation-text', (e) => e.map((x) => x.textContent).join(' | '));
  assert(/paper: first two modes unstable at 0°/.test(notes) && /paper: stable -35° to 20°/.test(notes), `annotations: ${notes}`);
}, { skipIf: hasStability ? '' : 'the server has no "stability" kind yet' });

await check('stability view: sweep through the UI, Fig. 10 and Fig. 9 plotted', async () => {
  await page.goto(`${base}/#/stability`);
  await page.waitForSelector('#stability-run');
  await page.fill('#roll-step', '5');
  await page.click('#stability-run');
  // The run shows a progress bar per job; a sweep now takes ~30 ms, so the bar may be hidden
  // again before a check for visibility sees it: its being there is what is checked.
  await page.waitForSelector('#stability-jobs .progress', { state: 'attached' });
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

await check('stability view: the sweep survives a view switch and a reload; CSV with metadata and one header', async () => {
  const ids = new URL(page.url()).hash.split('jobs=')[1];
  assert(ids && ids.split(',').length === 2, `the address holds no job ids: ${page.url()}`);
  for (const when of ['view switch', 'reload']) {
    if (when === 'reload') await reloadPage();
    else { await openView('jobs', { viaNav: true }); await openView('stability', { viaNav: true }); }
    await page.waitForFunction(() => /deformed S_B/.test(document.querySelector('#fig10')?.textContent || '') &&
      [...document.querySelectorAll('.fig10-plot')].length === 2 && [...document.querySelectorAll('.fig10-plot')].every((p) => Number(p.dataset.points) > 0), null, { timeout: 30000 })
      .catch(() => assert(false, `after a ${when}: the deformed sweep is not back`));
    assert(await page.inputValue('#roll-step') === '5', `after a ${when}: step ${await page.inputValue('#roll-step')}`);
    assert(await page.inputValue('#stability-reading') === 'deformed', `after a ${when}: reading not kept`);
  }
  const csv = await download(() => page.click('#stability-csv'));
  checkCsv(readFileSync(csv.path, 'utf8'), { keys: ['title', 'spec', 'jobs', 'scole_version'], header: 'joint_z_ft,roll_deg' });
  const zip = await download(() => page.click('#stability-pack'));
  const bytes = readFileSync(zip.path);
  assert(zip.name.endsWith('.zip') && bytes.readUInt32LE(0) === 0x04034b50, `not a zip: ${zip.name}`);
  const names = bytes.toString('latin1');
  for (const n of ['scole-fig9-bending-vs-roll.svg', 'scole-fig9-bending-vs-roll.png', 'scole-stability.csv'])
    assert(names.includes(n), `the figure pack has no ${n}`);
  // each name is in a local header and in the central directory: two panels, four names
  assert((names.match(/scole-fig10[a-z]-eigenvalues-zB-[0-9.]+?\.svg/g) || []).length >= 4, 'the figure pack lacks the Fig. 10 panels');
}, { skipIf: hasStability ? '' : 'the server has no "stability" kind yet' });

await check('stability view: the elastic-only stiffness (the paper\'s Fig. 10 reading) agrees with the paper; kept in the address', async () => {
  assert(await page.isVisible('#stability-stiffness'), 'no stiffness selector');
  const options = await page.$$eval('#stability-stiffness option', (o) => o.map((x) => x.value));
  assert(options.includes('preloaded') && options.includes('elastic-only'), `stiffness options from params_schema: ${options}`);
  await page.selectOption('#stability-reading', 'paper');
  await page.selectOption('#stability-stiffness', 'elastic-only');
  await page.click('#stability-run');
  await page.waitForFunction(() => /elastic-only K_A/.test(document.querySelector('#fig10')?.textContent || '') &&
    [...document.querySelectorAll('.fig10-plot')].length === 2 && [...document.querySelectorAll('.fig10-plot')].every((p) => Number(p.dataset.points) > 0) &&
    !document.querySelector('#stability-run').disabled, null, { timeout: 90000 });
  // z_B1: both modes unstable at 0 deg; z_B2: stable over [-36.4, 23.0] deg, the paper's -35..20 at a 5-deg step.
  const verdicts = await page.$$eval('#stable-ranges tbody tr', (r) => r.map((x) => x.dataset.verdict));
  assert(verdicts.length === 2 && verdicts.every((v) => v === 'agrees'), `verdicts with elastic-only: ${verdicts}`);
  await reloadPage();
  await page.waitForFunction(() => /elastic-only K_A/.test(document.querySelector('#fig10')?.textContent || ''), null, { timeout: 30000 })
    .catch(() => assert(false, 'after a reload: the elastic-only sweep is not back'));
  assert(await page.inputValue('#stability-stiffness') === 'elastic-only', 'after a reload: stiffness not kept');
  await shot('stability-elastic-only', { fullPage: true });
}, { skipIf: !hasStability ? 'the server has no "stability" kind yet' : flag('--mock') ? 'the mock server has no stiffness readings' : '' });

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
  // issue 13 item 6: the vibration energy (about the quasi-static equilibrium) is 0 at t = 0, so the
  // summary's peak is not the static deflection's "at 0 s"; round-off prints as 0
  const peakRow = await page.$$eval('#maneuver-summary tr[data-key="peak"] td', (td) => td.map((x) => x.textContent));
  assert(/vibration/i.test(peakRow[0]) && !/at 0 s/.test(peakRow[2]) && Number.parseFloat(peakRow[2]) > 0, `peak energy row: ${peakRow}`);
  const e0 = await page.$eval('#maneuver-energy-plot', (p) => p.data[0].y[0]);
  assert(e0 === 0, `vibration energy at t = 0 plotted as ${e0}, not 0`);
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

await check('maneuver view: the overlaid time-lapse (Fig. 12) and one time cursor across the histories and the 3D view', async () => {
  assert(await page.$('#maneuver-viewport canvas'), 'no 3D view (WebGL) in the test browser');
  await page.click('#snap-overlay');
  assert(await page.getAttribute('#snap-overlay', 'aria-pressed') === 'true', 'overlay toggle not pressed');
  await page.waitForFunction(() => Number(document.querySelector('#maneuver-viewport').dataset.ghosts) >= 3);
  await page.$eval('#maneuver-fact', (r) => { r.value = '1'; r.dispatchEvent(new Event('input')); });
  await shot('maneuver-timelapse');
  // hovering the hub-rotation history moves the 3D snapshot to the nearest time, and the other
  // histories show their readout at that time too
  const before = await page.getAttribute('#snap-title', 'data-t');
  await page.$eval('#maneuver-hub-plot', (e) => e.scrollIntoView({ block: 'center' })); // the pointer moves in the viewport only
  const drag = await (await page.$('#maneuver-hub-plot .nsewdrag')).boundingBox();
  await page.mouse.move(drag.x + drag.width * 0.92, drag.y + drag.height / 2);
  await page.waitForFunction((b) => document.querySelector('#snap-title').dataset.t !== b, before, { timeout: 10000 })
    .catch(() => assert(false, `the 3D snapshot stayed at t = ${before} s while the history was hovered`));
  const linked = await page.$$eval('#maneuver-energy-plot .hoverlayer, #maneuver-effort-plot .hoverlayer', (h) => h.map((x) => x.childElementCount));
  assert(linked.length === 2 && linked.every((n) => n > 0), `no linked readout on the other histories (${linked})`);
  await page.mouse.move(5, 5);
  await page.click('#snap-overlay');
  await page.waitForFunction(() => document.querySelector('#maneuver-viewport').dataset.ghosts === '0');
}, { skipIf: hasManeuver ? '' : 'the server has no "maneuver" kind yet' });

await check('maneuver view: each figure\'s "Paper" toggle hides and shows the paper\'s values, and is kept', async () => {
  const btn = '#maneuver-energy-plot >> xpath=.. >> .paper-toggle';
  const paperVisible = () => page.$eval('#maneuver-energy-plot', (p) => (p._fullLayout.annotations || []).filter((a) => a.name === 'paper').map((a) => a.visible !== false));
  assert(Number(await page.getAttribute('#maneuver-energy-plot', 'data-paper-items')) >= 2, 'the energy plot marks no paper value');
  assert((await paperVisible()).every(Boolean), 'the paper values are hidden by default');
  await page.click(btn);
  assert(await page.getAttribute(btn, 'aria-pressed') === 'false', 'toggle not released');
  await page.waitForFunction(() => (document.querySelector('#maneuver-energy-plot')._fullLayout.annotations || []).filter((a) => a.name === 'paper').every((a) => a.visible === false));
  const other = await page.$eval('#maneuver-energy-plot', (p) => (p._fullLayout.annotations || []).filter((a) => a.name !== 'paper').every((a) => a.visible !== false));
  assert(other, 'the toggle hid the run\'s own marks too');
  assert(await page.evaluate(() => localStorage.getItem('scole.paper.scole-maneuver-energy')) === 'off', 'the choice is not kept');
  await page.click(btn);
  await page.waitForFunction(() => (document.querySelector('#maneuver-energy-plot')._fullLayout.annotations || []).filter((a) => a.name === 'paper').every((a) => a.visible !== false));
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
  await page.waitForFunction(() => document.getElementById('maneuver-energy-plot').dataset.traces === '2');
}, { skipIf: hasManeuver ? '' : 'the server has no "maneuver" kind yet' });

await check('maneuver view: runs labelled from their params with the paper figure, unique colours; grid layout; energy plot not squashed', async () => {
  const names = await page.$$eval('#maneuver-runs .run-name', (b) => b.map((x) => x.textContent));
  assert(/natural control \+ shape control \(Fig\. 15\)/.test(names[0]) && /no vibration control \(Fig\. 12b\)/.test(names[1]), `run names: ${names}`);
  const legend = await page.$$eval('#maneuver-energy-plot .legendtext', (e) => e.map((x) => x.textContent));
  assert(legend.some((t) => /Fig\. 15/.test(t)) && legend.some((t) => /Fig\. 12b/.test(t)), `legend: ${legend}`);
  const colours = await page.$$eval('#maneuver-runs .run-row', (r) => r.map((x) => x.dataset.color));
  assert(new Set(colours).size === colours.length, `colours: ${colours}`);
  await page.setViewportSize({ width: 1280, height: 800 });
  await framesDrawn();
  const tops = await page.$$eval('#maneuver-plots > .card', (c) => c.map((x) => Math.round(x.getBoundingClientRect().top)));
  assert(tops[0] === tops[1] && tops[2] === tops[3], `plots not in a two-column grid at 1280 px: tops ${tops}`);
  await page.check('#energy-modes');
  await page.waitForFunction(() => Number(document.querySelector('#maneuver-energy-plot').dataset.traces) > 3);
  await page.waitForFunction(() => (document.querySelector('#maneuver-energy-plot')._fullLayout?._size?.h || 0) >= 300, null, { timeout: 5000 })
    .catch(async () => assert(false, `energy plot area ${await page.$eval('#maneuver-energy-plot', (p) => p._fullLayout?._size?.h)} px high with the modes on`));
  const lx = await page.$eval('#maneuver-energy-plot', (p) => p._fullLayout.legend.x);
  assert(lx >= 1, `per-mode legend at x = ${lx} (over the axis title)`);
  await page.uncheck('#energy-modes');
  await page.setViewportSize({ width: 1600, height: 1000 });
}, { skipIf: hasManeuver ? '' : 'the server has no "maneuver" kind yet' });

await check('maneuver view: exports carry title and metadata (SVG/PNG caption with the job id, CSV comment lines)', async () => {
  const id = await page.getAttribute('#maneuver-runs .run-row.current', 'data-id');
  assert(id, 'the selected run has no job id');
  const svg = await download(() => page.click('.plot-card:has(#maneuver-energy-plot) [data-export="svg"]'));
  const text = readFileSync(svg.path, 'utf8');
  assert(svg.name.endsWith('.svg') && text.includes('<svg'), `not an SVG: ${svg.name}`);
  assert(text.includes('Energy vs time') && /job [0-9a-f-]{6,}/i.test(text) && text.includes('maneuver') && text.includes('Fig. 15'), 'the SVG lacks its title, job id, kind or figure');
  const png = await download(() => page.click('.plot-card:has(#maneuver-moment-plot) [data-export="png"]'));
  const head = readFileSync(png.path).subarray(0, 8).toString('hex');
  assert(head === '89504e470d0a1a0a', `not a PNG (${head})`);
  const csv = await download(() => page.click('#maneuver-csv'));
  const body = readFileSync(csv.path, 'utf8');
  checkCsv(body, { keys: ['kind', 'job_id', 'spec', 'scole_version'], header: 'time_s,' });
  assert(body.includes(`# job_id: ${id}`), 'the CSV names another job');
}, { skipIf: hasManeuver ? '' : 'the server has no "maneuver" kind yet' });

await check('maneuver view: runs and plan survive a view switch and a reload', async () => {
  const ids = await page.$$eval('#maneuver-runs .run-row', (r) => r.map((x) => x.dataset.id));
  for (const when of ['view switch', 'reload']) {
    if (when === 'reload') await reloadPage();
    else { await openView('model', { viaNav: true }); await openView('maneuver', { viaNav: true }); }
    await page.waitForFunction((n) => document.querySelectorAll('#maneuver-runs .run-row').length === n &&
      ['maneuver-energy-plot', 'maneuver-hub-plot', 'maneuver-effort-plot'].every((p) => document.getElementById(p)?.dataset.traces === String(n)), ids.length, { timeout: 30000 })
      .catch(async () => assert(false, `after a ${when}: ${await page.$$eval('#maneuver-runs .run-row', (r) => r.length)} runs (${ids.length} expected)`));
    const back = await page.$$eval('#maneuver-runs .run-row', (r) => r.map((x) => x.dataset.id));
    assert(back.join() === ids.join(), `after a ${when}: runs ${back}, expected ${ids}`);
    await page.waitForSelector('#plan-facts dd[data-fact="final"]', { timeout: 30000 });
    assert(await page.inputValue('#plan-dt') === '0.05', `after a ${when}: the plan's sampling time is ${await page.inputValue('#plan-dt')}`);
  }
}, { skipIf: hasManeuver && hasPlan ? '' : 'the server has no maneuver kinds yet' });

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
  const before = await page.$$eval('#maneuver-runs .run-row', (r) => r.length);
  await page.fill('#maneuver-R', '0');
  await page.click('#maneuver-run');
  await page.waitForSelector('#maneuver-R-error:not([hidden])');
  const text = await page.textContent('#maneuver-R-error');
  assert(/R \(Eq\. 24a\) must be a number between 0.000001 and/.test(text), `field message: ${text}`);
  assert(!(await page.isDisabled('#maneuver-run')) && !(await page.isVisible('.view-maneuver .job-panel:not([hidden])')), 'a job was started');
  assert((await page.$$eval('#maneuver-runs .run-row', (r) => r.length)) === before, 'a run was added');
  await page.fill('#maneuver-R', '0.01');
  await page.waitForSelector('#maneuver-R-error', { state: 'hidden' });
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

await check('jobs view: a filter with no match says so; the filter is kept in the address', async () => {
  await page.selectOption('#jobs-status', 'failed');
  await page.selectOption('#jobs-kind', 'selftest');
  await page.waitForFunction(() => document.querySelector('#jobs-empty') || document.querySelector('#jobs-table tbody tr[data-status="failed"]'));
  if (await page.$('#jobs-empty')) assert(/No failed selftest jobs/.test(await page.textContent('#jobs-empty')), `empty text: ${await page.textContent('#jobs-empty')}`);
  assert(/status=failed/.test(page.url()) && /kind=selftest/.test(page.url()), `address: ${page.url()}`);
  await page.selectOption('#jobs-status', '');
  await page.selectOption('#jobs-kind', '');
  await page.waitForSelector('#jobs-table tbody tr[data-status="succeeded"]');
});

await check('jobs view: "Open" reopens a maneuver result in its view, selected', async () => {
  await page.selectOption('#jobs-kind', 'maneuver');
  const row = await page.waitForSelector('#jobs-table tbody tr[data-status="succeeded"][data-kind="maneuver"]', { timeout: 20000 });
  const id = await row.getAttribute('data-id');
  const kept = await page.evaluate(() => (JSON.parse(localStorage.getItem('scole.maneuver') || '{}').runs || []).map((r) => r.id));
  await row.$eval('a.btn', (a) => a.click());
  await page.waitForSelector('.view-maneuver');
  await page.waitForSelector(`#maneuver-runs .run-row.current[data-id="${id}"]`, { timeout: 30000 });
  const runs = await page.$$eval('#maneuver-runs .run-row', (r) => r.map((x) => x.dataset.id));
  assert(kept.length >= 2 && kept.every((k) => runs.includes(k)), `the kept runs ${kept} are not all back beside the opened one: ${runs}`);
  await page.waitForFunction(() => Number(document.getElementById('maneuver-moment-plot')?.dataset.points) > 0, null, { timeout: 30000 });
  await openView('jobs', { viaNav: true });
  await page.selectOption('#jobs-kind', '');
}, { skipIf: hasManeuver ? '' : 'the server has no "maneuver" kind yet' });

const hasStudy = kindList.includes('study');
await check('studies view: a joint-height sweep plots a line, a Monte Carlo a scatter and a histogram; CSV with metadata', async () => {
  await openView('studies', { viaNav: true });
  await page.selectOption('#study-kind', 'stability');
  await page.selectOption('#study-param', 'joint_z');
  await page.fill('#study-from', '0.5'); // every height above the critical 0.4906 ft has a stable range
  await page.fill('#study-to', '1.2');
  await page.fill('#study-count', '5');
  await page.fill('#study-outputs', 'stable_ranges_deg[0][1]');
  await page.click('#study-run');
  await page.waitForFunction(() => Number(document.getElementById('study-plot')?.dataset.points) === 5 && !document.querySelector('#study-run').disabled,
    null, { timeout: 180000 });
  const summary = await page.textContent('#study-summary');
  assert(/5 cases \(sweep\): 5 succeeded, 0 failed/.test(summary), `summary: ${summary}`);
  assert(await page.isHidden('#study-histogram'), 'a sweep shows a histogram');
  const csv = await download(() => page.click('#study-csv'));
  checkCsv(readFileSync(csv.path, 'utf8'), { keys: ['title', 'spec', 'job_id', 'cases', 'base_kind'], header: 'case,params.joint_z,stable_ranges_deg[0][1],status' });
  assert(/#\/studies\?job=/.test(page.url()), `the address holds no study: ${page.url()}`);
  const sweepUrl = page.url();
  await page.selectOption('#study-mode', 'mc');
  await page.fill('#study-samples', '6');
  await page.fill('#study-seed', '7');
  await page.click('#study-run');
  await page.waitForFunction(() => Number(document.getElementById('study-plot')?.dataset.points) === 6 && Number(document.getElementById('study-histogram')?.dataset.points) === 6 &&
    !document.querySelector('#study-run').disabled, null, { timeout: 180000 });
  const mc = await page.textContent('#study-summary');
  const mcUrl = page.url();
  assert(/Monte Carlo, seed 7/.test(mc), `summary: ${mc}`);
  await shot('studies', { fullPage: true });
  // A reopened study (reload, or a link to it) shows its form as it ran, not the defaults.
  const formNow = () => page.evaluate(() => Object.fromEntries(['study-kind', 'study-param', 'study-mode', 'study-from', 'study-to', 'study-count',
    'study-samples', 'study-seed', 'study-sigma', 'study-outputs', 'study-example'].map((id) => [id, document.getElementById(id)?.value])));
  await page.goto(sweepUrl);
  await reloadPage();
  await page.waitForFunction(() => Number(document.getElementById('study-plot')?.dataset.points) === 5, null, { timeout: 30000 });
  let form = await formNow();
  for (const [id, want] of Object.entries({ 'study-kind': 'stability', 'study-param': 'joint_z', 'study-mode': 'grid', 'study-from': '0.5', 'study-to': '1.2',
    'study-count': '5', 'study-outputs': 'stable_ranges_deg[0][1]', 'study-example': '' }))
    assert(form[id] === want, `reopened sweep: #${id} is ${form[id]}, not ${want}`);
  assert(await page.isHidden('#study-form-note'), 'a sweep the form can show needs no note');
  // Run again from the restored form: the same spec (the same base case), so the store's cached result.
  const sweepJob = new URL(sweepUrl).hash.split('job=')[1];
  await page.click('#study-run');
  await page.waitForFunction((id) => /job=/.test(location.hash) && !location.hash.includes(`job=${id}`) && !document.querySelector('#study-run').disabled, sweepJob, { timeout: 30000 });
  const rerun = await page.evaluate(async () => (await fetch(`/api/jobs/${location.hash.split('job=')[1]}`)).json());
  assert(rerun.cached === true, `the restored form ran another spec: ${JSON.stringify({ cached: rerun.cached, stage: rerun.stage })}`);
  await page.goto(mcUrl);
  await reloadPage();
  await page.waitForFunction(() => Number(document.getElementById('study-histogram')?.dataset.points) === 6, null, { timeout: 30000 });
  form = await formNow();
  for (const [id, want] of Object.entries({ 'study-mode': 'mc', 'study-samples': '6', 'study-seed': '7', 'study-sigma': '0.05', 'study-param': 'joint_z' }))
    assert(form[id] === want, `reopened Monte Carlo: #${id} is ${form[id]}, not ${want}`);
  assert(await page.isVisible('#study-samples'), 'the Monte Carlo fields are shown');
  // Run unchanged: the base case keeps its joint height (not the middle of the range), so the
  // store answers from its cache.
  const mcJob = new URL(mcUrl).hash.split('job=')[1];
  await page.click('#study-run');
  await page.waitForFunction((id) => /job=/.test(location.hash) && !location.hash.includes(`job=${id}`) && !document.querySelector('#study-run').disabled, mcJob, { timeout: 60000 });
  const mcRerun = await page.evaluate(async () => (await fetch(`/api/jobs/${location.hash.split('job=')[1]}`)).json());
  assert(mcRerun.cached === true, `the restored Monte Carlo form ran another spec: ${JSON.stringify(mcRerun.spec?.params?.base?.params)}`);
  // A study posted by a script, its base at 0.55 ft (not the form's middle of the range): reopened
  // and run unchanged, it is the same study.
  const scripted = await page.evaluate(async () => (await (await fetch('/api/jobs', { method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ kind: 'study', params: { base: { kind: 'stability', params: { step_deg: 5, bending: false, joint_z: 0.55 } },
      monte_carlo: { samples: 3, seed: 2, dispersions: { 'params.joint_z': { dist: 'normal', rel_sigma: 0.02 } } }, outputs: ['stable_ranges_deg[0][1]'] } }) })).json()).id);
  await page.goto(`${base}/#/studies?job=${scripted}`);
  await reloadPage();
  await page.waitForFunction(() => Number(document.getElementById('study-histogram')?.dataset.points) === 3, null, { timeout: 60000 });
  await page.click('#study-run');
  await page.waitForFunction((id) => /job=/.test(location.hash) && !location.hash.includes(`job=${id}`) && !document.querySelector('#study-run').disabled, scripted, { timeout: 60000 });
  const scriptedRerun = await page.evaluate(async () => (await fetch(`/api/jobs/${location.hash.split('job=')[1]}`)).json());
  assert(scriptedRerun.cached === true, `the reopened scripted study ran with base ${JSON.stringify(scriptedRerun.spec?.params?.base?.params?.joint_z)}, not 0.55`);
}, { skipIf: hasStudy && hasStability ? '' : 'the server has no "study" or "stability" kind' });

const VIEWS = ['model', 'tables', 'stability', 'maneuver', 'studies', 'jobs'];
const docsShots = join(artifacts, 'docs');
mkdirSync(docsShots, { recursive: true });

await check('phone layout 390x844: no view scrolls sideways; the navigation is a menu', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto(`${base}/#/model`);
  await page.waitForSelector(READY.model, { timeout: 60000 });
  assert(await page.isVisible('#nav-toggle'), 'no menu button at 390 px');
  assert(!(await page.isVisible('#nav a[data-view="jobs"]')), 'the navigation links are shown without opening the menu');
  await page.click('#nav-toggle');
  assert(await page.getAttribute('#nav-toggle', 'aria-expanded') === 'true', 'menu button not expanded');
  await page.waitForSelector('#nav a[data-view="jobs"]', { state: 'visible' });
  await page.keyboard.press('Escape');
  await page.waitForSelector('#nav a[data-view="jobs"]', { state: 'hidden' });
  const wide = [];
  for (const v of VIEWS) {
    await openView(v, { viaNav: true });
    await page.waitForSelector('#nav a[data-view="jobs"]', { state: 'hidden' });
    const w = await page.evaluate(() => document.scrollingElement.scrollWidth);
    if (w > 390) {
      const culprits = await page.evaluate(() => [...document.querySelectorAll('body *')].filter((e) => e.getBoundingClientRect().right > 391 && !e.closest('.table-wrap, .modebar, svg'))
        .slice(0, 4).map((e) => `${e.tagName.toLowerCase()}#${e.id}.${[...e.classList].join('.')} right=${Math.round(e.getBoundingClientRect().right)}`));
      wide.push(`${v}: ${w} px (${culprits.join(', ')})`);
    }
    await shot(`docs/${v}-phone`);
  }
  assert(!wide.length, `pages wider than 390 px: ${wide.join('; ')}`);
  await page.setViewportSize({ width: 1600, height: 1000 });
});

await check('accessibility: axe-core finds 0 serious and 0 critical issues in every view (light and dark theme)', async () => {
  assert(axePath, 'axe-core is not installed in web/node_modules (npm ci in web/)');
  await page.setViewportSize({ width: 1280, height: 800 });
  const found = [];
  for (const scheme of ['light', 'dark']) {
    await page.emulateMedia({ colorScheme: scheme });
    for (const v of VIEWS) {
      await openView(v, { viaNav: true });
      if (scheme === 'light') await shot(`docs/${v}-desktop`);
      for (const f of await axeFindings()) found.push(`${scheme} ${v}: ${f}`);
    }
  }
  await page.emulateMedia({ colorScheme: 'light' });
  await page.setViewportSize({ width: 1600, height: 1000 });
  assert(!found.length, `axe findings:\n    ${found.join('\n    ')}`);
});

await check('dark theme follows the system setting', async () => {
  const light = await page.evaluate(() => getComputedStyle(document.body).backgroundColor);
  assert(light.match(/\d+/g).slice(0, 3).map(Number).reduce((a, b) => a + b) > 600, `light page background ${light}`);
  await page.emulateMedia({ colorScheme: 'dark' });
  const bg = await page.evaluate(() => getComputedStyle(document.body).backgroundColor);
  const [r, g, b] = bg.match(/\d+/g).map(Number);
  assert(r + g + b < 150, `page background ${bg} in the dark theme`);
  await page.emulateMedia({ colorScheme: 'light' });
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
