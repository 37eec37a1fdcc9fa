// The OpenAPI document as clients' tools read it (issue 14 item 1): starts the real `scole serve`
// on a free loopback port, fetches /api/openapi.json, validates it with a standard validator
// (@apidevtools/swagger-parser: 0 errors) and generates a typed client from it
// (openapi-typescript: must succeed and declare the JobSpec schema).
//
//   node openapi.test.mjs SCOLE_BINARY [--web DIR]
//   node openapi.test.mjs --url http://127.0.0.1:8080     (an already running server)
//
// Exit 0 passed, 1 failed, 77 skipped (web/node_modules without the two packages).
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const SKIP = 77;
const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '../..');
const argv = process.argv.slice(2);
const opt = (n, d) => { const i = argv.indexOf(n); return i >= 0 && argv[i + 1] ? argv[i + 1] : d; };
const webDir = resolve(opt('--web', join(repo, 'web')));
const binary = argv.find((a, i) => !a.startsWith('--') && !(i > 0 && ['--web', '--url'].includes(argv[i - 1])));

// ---- the tools, from web/node_modules (devDependencies of web/package.json)
const require = createRequire(join(webDir, 'package.json'));
let SwaggerParser, openapiTS, astToString;
try {
  SwaggerParser = require('@apidevtools/swagger-parser');
  // require.resolve finds the CommonJS build: its module.exports arrives as the default export.
  const m = await import(pathToFileURL(require.resolve('openapi-typescript')).href);
  openapiTS = typeof m.default === 'function' ? m.default : m.default?.default;
  astToString = m.astToString ?? m.default?.astToString;
  if (typeof openapiTS !== 'function' || typeof astToString !== 'function') throw new Error('openapi-typescript exports no openapiTS()/astToString()');
} catch (e) {
  console.log(`SKIP: @apidevtools/swagger-parser or openapi-typescript is not installed in ${webDir}/node_modules (run npm ci in web/): ${e.message.split('\n')[0]}`);
  process.exit(SKIP);
}

const fail = (msg) => {
  console.error(`FAIL ${msg}`);
  process.exit(1);
};

// ---- the server
let base = opt('--url', '');
let server = null;
let serverLog = '';
const tmp = mkdtempSync(join(tmpdir(), 'scole-openapi-'));
process.on('exit', () => {
  if (server && server.exitCode === null) server.kill('SIGTERM');
  rmSync(tmp, { recursive: true, force: true });
});
if (!base) {
  if (!binary || !existsSync(binary)) fail(`usage: node openapi.test.mjs SCOLE_BINARY (got ${binary || 'nothing'})`);
  // --port 0: the first line on stdout names the port the server bound.
  server = spawn(binary, ['serve', '--port', '0', '--workers', '1', '--db', join(tmp, 'scole.db'), '--web', webDir], { stdio: ['ignore', 'pipe', 'pipe'] });
  server.stderr.on('data', (d) => (serverLog += d));
  base = await new Promise((res, rej) => {
    const timer = setTimeout(() => rej(new Error('no port announced within 20 s')), 20000);
    let out = '';
    server.stdout.on('data', (d) => {
      out += d;
      serverLog += d;
      const m = /https?:\/\/[^\s/]+:(\d+)/.exec(out) || /port (\d+)/i.exec(out);
      if (m) { clearTimeout(timer); res(`http://127.0.0.1:${m[1]}`); }
    });
    server.once('exit', (code) => { clearTimeout(timer); rej(new Error(`server exited with code ${code}`)); });
  }).catch((e) => fail(`${e.message}\n--- server output ---\n${serverLog}`));
}

// ---- fetch, validate, generate
let doc;
const until = Date.now() + 20000;
for (;;) {
  try {
    const r = await fetch(`${base}/api/openapi.json`, { signal: AbortSignal.timeout(2000) });
    if (!r.ok) fail(`GET /api/openapi.json answered ${r.status}`);
    doc = await r.json();
    break;
  } catch (e) {
    if (Date.now() > until) fail(`GET ${base}/api/openapi.json: ${e.message}\n${serverLog}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}
console.log(`fetched the OpenAPI ${doc.openapi} document: ${Object.keys(doc.paths || {}).length} paths, ${Object.keys(doc.components?.schemas || {}).length} schemas`);

try {
  // validate() dereferences a copy and checks the document against the OpenAPI schema and the spec's rules.
  await SwaggerParser.validate(structuredClone(doc));
} catch (e) {
  const details = Array.isArray(e.details) ? e.details : [];
  const lines = details.slice(0, 40).map((d) => `  ${(d.instancePath || d.path || []).toString()}: ${d.message}`);
  fail(`swagger-parser rejects the document (${details.length || 1} errors): ${e.message.split('\n')[0]}\n${lines.join('\n')}`);
}
console.log('PASS swagger-parser: the document is valid');

let ts;
try {
  ts = astToString(await openapiTS(structuredClone(doc)));
} catch (e) {
  fail(`openapi-typescript failed: ${e.message}`);
}
for (const name of ['JobSpec', 'Job', 'Error'])
  if (!new RegExp(`\\b${name}\\s*:`).test(ts)) fail(`openapi-typescript's client declares no ${name} schema`);
if (!/"\/api\/jobs"/.test(ts)) fail('openapi-typescript\'s client has no /api/jobs path');
console.log(`PASS openapi-typescript: ${ts.split('\n').length} lines of types, JobSpec among them`);
process.exit(0);
