// A stand-in for `scole serve` that follows the REST contract with synthetic numbers,
// for developing the dashboard before (or without) the physics kinds, and for testing
// its error paths. NOT used by the CTest browser test, which drives the real server.
//   node tests/browser/mock-server.mjs --port 8099 --web web [--no-physics]
import { createServer } from 'node:http';
import { readFileSync, existsSync, statSync } from 'node:fs';
import { join, extname, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const opt = (name, def) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : def; };
const port = Number(opt('--port', 8099));
const web = resolve(opt('--web', join(here, '../../web')));
const physics = !args.includes('--no-physics');
const reference = JSON.parse(readFileSync(join(here, '../../docs/reference/paper-values.json'), 'utf8'));

// ---- geometry as lab-model.md derives it
function geometry() {
  const nodes = [], elements = [], groups = [];
  const add = (p) => (nodes.push(p), nodes.length - 1);
  const link = (i, j, g) => { elements.push([i, j]); groups.push(g); };
  const J = reference.locations_table3.universal_joint;
  const A = reference.locations_table3.mast_attachment;
  const anchor = add([J[0], J[1], J[2] + 11]);
  let prev = anchor;
  for (let k = 1; k < 12; k++) { const n = add([J[0], J[1], J[2] + 11 - k * 11 / 12]); link(prev, n, 'cable'); prev = n; }
  const joint = add([...J]); link(prev, joint, 'cable');
  const base = add([...A]); link(joint, base, 'rigid');
  prev = base;
  for (let k = 1; k <= 10; k++) { const n = add([A[0], A[1], A[2] - k]); link(prev, n, 'mast'); prev = n; }
  const tip = prev;
  const T = nodes[tip];
  const hubP = [T[0] + 2 * Math.cos(Math.PI / 3), T[1] + 2 * Math.sin(Math.PI / 3), T[2]];
  const hub = add(hubP);
  const verts = [];
  for (let k = 0; k < 6; k++) {
    const a = (240 + 60 * k) * Math.PI / 180;
    verts.push(k === 0 ? tip : add([hubP[0] + 2 * Math.cos(a), hubP[1] + 2 * Math.sin(a), T[2]]));
  }
  const tube = (i, j) => {
    let p = i;
    for (let k = 1; k < 4; k++) {
      const q = add(nodes[i].map((x, d) => x + (nodes[j][d] - x) * k / 4)); link(p, q, 'antenna'); p = q;
    }
    link(p, j, 'antenna');
  };
  for (let k = 0; k < 6; k++) { tube(verts[k], verts[(k + 1) % 6]); tube(hub, verts[k]); }
  const outline = [[4.2, 0, 0], [3.2, 0.9, 0], [1.5, 1.4, 0], [-2.6, 1.6, 0], [-3.6, 3.4, 0], [-4.4, 3.4, 0], [-4.6, 1.2, 0], [-4.6, -1.2, 0], [-4.4, -3.4, 0], [-3.6, -3.4, 0], [-2.6, -1.6, 0], [1.5, -1.4, 0], [3.2, -0.9, 0]];
  return { nodes, elements, element_groups: groups, node_tags: { anchor, joint, mast_base: base, mast_tip: tip, hub }, shuttle: { outline, lumped_masses: reference.shuttle_lumped_masses_table2 } };
}

function modes(params) {
  const g = geometry();
  const c = params.case || 'actual';
  const t4 = reference.table4_natural_frequencies_hz;
  const key = { actual: 'actual', 'massless-cable': 'massless_cable', 'zero-gravity': 'zero_gravity', 'rigid-antenna': 'rigid_antenna' }[c];
  let freqs;
  if (c === 'cantilever') freqs = (Math.abs(params.roll_deg || 0) > 90 ? reference.table5_cantilever_frequencies_hz.roll_180_deg : reference.table5_cantilever_frequencies_hz.roll_0_deg).slice();
  else freqs = t4[key].filter((x) => x !== null).slice().sort((a, b) => a - b);
  freqs = freqs.map((f, i) => f * (1 + (i % 3 === 0 ? 0.004 : -0.006) * (i > 4 ? 1 : 0) + (c === 'actual' && (i === 1 || i === 6) ? 0.19 * (i === 1 ? 1 : 0.15) : 0))).slice(0, params.count || 20); // a few deliberately out of tolerance
  const z0 = g.nodes[g.node_tags.mast_base][2];
  const mk = (i) => g.nodes.map((p, n) => {
    const depth = Math.max(0, z0 - p[2]) / 10;
    const isCable = p[2] > reference.locations_table3.universal_joint[2] + 1e-9;
    const s = Math.sin(Math.PI * depth * (1 + (i % 4) / 2));
    if (isCable) { const h = (p[2] - 0.49) / 11; return i % 5 === 2 ? [Math.sin(Math.PI * h * 2), 0, 0, 0, 0, 0] : [0.02 * h, 0, 0, 0, 0, 0]; }
    if (freqs[i] < 0.01) return i % 2 ? [0, 0, 0, 0, 0, 0.05] : [0.02 * depth, 0, 0, 0, 0.02, 0];
    return i % 2 ? [0.1 * s, 0.02 * s, 0, 0, 0, 0] : [0.02 * s, 0.1 * s, 0.01 * depth, 0, 0, 0];
  });
  const rows = freqs.map((f, i) => ({ index: i + 1, frequency_hz: f, eigenvalue: Math.sign(f) * (2 * Math.PI * f) ** 2, stable: true, shape: mk(i) }));
  const defl = g.nodes.map((p) => { const d = Math.max(0, z0 - p[2]) / 10; return [-0.03 * d * d, -0.05 * d * d, -0.01 * d, 0, 0, 0]; });
  return {
    case: c, frequencies_hz: freqs, eigenvalues: rows.map((r) => r.eigenvalue), modes: rows, ...g,
    static: c.includes('zero') || c === 'rigid-antenna' ? { converged: true, iterations: 0, deflection: g.nodes.map(() => [0, 0, 0, 0, 0, 0]) } : { converged: true, iterations: 4, deflection: defl, true_mass_center: [-0.15452, 0.01041, 0.48175] },
    timing_ms: { assembly: 2.1, static: 1.3, eigen: 9.8, total: 13.7 },
  };
}

// A custom structure: its own nodes and members, synthetic frequencies (the 9-ft example's ~1.3 Hz first).
function customModes(m, p) {
  const names = m.node_names || {};
  const ref = (r) => (typeof r === 'string' ? names[r] : r);
  const nodes = m.nodes || [];
  const elements = (m.members || []).map((e) => [ref(e.from), ref(e.to)]);
  const freqs = Array.from({ length: Math.min(p.count || 6, 6) }, (_, i) => 1.3 * (i + 1) ** 2);
  const shape = (i) => nodes.map((q, n) => [Math.sin((n / Math.max(1, nodes.length - 1)) * Math.PI * (i + 0.5)) * 0.1, 0, 0, 0, 0, 0]);
  return { frequencies_hz: freqs, eigenvalues: freqs.map((f) => (2 * Math.PI * f) ** 2), modes: freqs.map((f, i) => ({ index: i + 1, frequency_hz: f, eigenvalue: (2 * Math.PI * f) ** 2, stable: true, shape: shape(i) })),
    nodes, elements, element_groups: (m.members || []).map((e) => e.group || 'member'), node_tags: {}, static: { converged: true, iterations: 0, deflection: nodes.map(() => [0, 0, 0, 0, 0, 0]) } };
}

function stability(p, progress) {
  const roll = [];
  for (let a = p.roll_from_deg; a <= p.roll_to_deg + 1e-9; a += p.step_deg) roll.push(Number(a.toFixed(6)));
  const dz = (p.joint_z - 0.4915) * 40;
  const eig = roll.map((a) => {
    const t = a * Math.PI / 180;
    return [0, dz * Math.cos(t + 0.13) - 0.02 * Math.sin(2 * t) + 0.012, dz * 1.2 * Math.cos(t - 0.1) + 0.03].slice(0, p.count).sort((x, y) => x - y);
  });
  const stable = eig.map((e) => e.every((x) => x >= -1e-12));
  const ranges = [];
  let start = null;
  roll.forEach((a, i) => { if (stable[i] && start === null) start = a; if ((!stable[i] || i === roll.length - 1) && start !== null) { ranges.push([start, stable[i] ? a : roll[i - 1]]); start = null; } });
  const bend = roll.map((a) => { const c = Math.cos(a * Math.PI / 180); return [0.822 + 0.081 * c, 0.832 + 0.09 * c]; });
  return { roll_deg: roll, eigenvalues: eig, bending_hz: bend, stable, stable_ranges_deg: ranges, joint_z: p.joint_z };
}

// The mock's params_schema (the dashboard reads defaults, ranges, enums and units from it), in
// the form the real server publishes; the real ones come from api/kinds/*.cpp.
const MOCK_SCHEMAS = {
  modes: { type: 'object', properties: {
    case: { type: 'string', enum: ['actual', 'massless-cable', 'zero-gravity', 'rigid-antenna', 'cantilever'], default: 'actual' },
    roll_deg: { type: 'number', minimum: -360, maximum: 360, default: 0, 'x-unit': 'deg' },
    count: { type: 'integer', minimum: 1, maximum: 60, default: 20 },
    include_shapes: { type: 'boolean', default: true } } },
  stability: { type: 'object', properties: {
    joint_z: { type: 'number', minimum: 0.3, maximum: 2, 'x-unit': 'ft' },
    roll_from_deg: { type: 'number', minimum: -180, maximum: 180, default: -90, 'x-unit': 'deg' },
    roll_to_deg: { type: 'number', minimum: -180, maximum: 180, default: 90, 'x-unit': 'deg' },
    step_deg: { type: 'number', minimum: 0.1, maximum: 90, default: 1, 'x-unit': 'deg' },
    count: { type: 'integer', minimum: 1, maximum: 3, default: 3 },
    joint_reference: { type: 'string', enum: ['absolute', 'model-mass-center'], default: 'absolute' } } },
};

// ---- jobs
const jobs = [];
let seq = 0;
const now = () => new Date().toISOString();
function submit(spec) {
  const kinds = physics ? ['modes', 'stability', 'selftest'] : ['selftest'];
  if (!spec || !kinds.includes(spec.kind)) return [400, { error: { code: 'unknown_kind', message: `unknown job kind "${spec?.kind}"`, field: 'kind' } }];
  const p = spec.params || {};
  const custom = spec.model && typeof spec.model === 'object' && !spec.model.preset ? spec.model : null;
  const badMember = (custom?.members || []).findIndex((m) => !(m.EI > 0));
  if (custom && badMember >= 0) return [400, { error: { code: 'invalid_field', message: `model.members[${badMember}].EI must be positive`, field: `model.members[${badMember}].EI` } }];
  if (spec.kind === 'modes' && p.count !== undefined && (p.count < 1 || p.count > 60)) return [400, { error: { code: 'invalid_field', message: 'count must be between 1 and 60', field: 'params.count' } }];
  const job = { id: `j${String(++seq).padStart(6, '0')}`, kind: spec.kind, status: 'queued', progress: 0, stage: 'queued', created_at: now(), started_at: null, finished_at: null, error: null, spec };
  jobs.unshift(job);
  const steps = spec.kind === 'stability' ? 12 : spec.kind === 'selftest' ? (p.steps || 5) : 3;
  const ms = spec.kind === 'selftest' ? (p.step_ms || 10) : spec.kind === 'stability' ? 120 : 100;
  let k = 0;
  setTimeout(function tick() {
    if (job.status === 'cancelled') return;
    if (k === 0) { job.status = 'running'; job.started_at = now(); }
    k++;
    job.progress = Math.min(1, k / steps);
    job.stage = spec.kind === 'stability' ? `roll sweep ${k}/${steps}` : spec.kind === 'modes' ? ['assembly', 'static', 'eigen'][Math.min(2, k - 1)] : `step ${k}`;
    if (k >= steps) {
      job.status = 'succeeded'; job.finished_at = now(); job.stage = 'done';
      job.result = spec.kind === 'modes' && custom ? customModes(custom, p) : spec.kind === 'modes' ? modes(p) : spec.kind === 'stability' ? stability({ roll_from_deg: -90, roll_to_deg: 90, step_deg: 1, count: 3, ...p }) : { steps: k };
      return;
    }
    setTimeout(tick, ms);
  }, 50);
  return [202, { id: job.id, status: 'queued' }];
}

const MIME = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.svg': 'image/svg+xml', '.json': 'application/json', '.png': 'image/png' };
const send = (res, code, body) => { res.writeHead(code, { 'Content-Type': 'application/json' }); res.end(JSON.stringify(body)); };
const pub = (j) => { const { result, ...rest } = j; return rest; }; // the real server's job carries its spec

createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  const path = url.pathname;
  let body = '';
  req.on('data', (d) => (body += d));
  req.on('end', () => {
    if (path === '/api/health') return send(res, 200, { status: 'ok', version: 'mock', database: ':memory:', schema_version: 1, workers: 1 });
    if (path === '/api/reference') return send(res, 200, reference);
    if (path === '/api/presets') return send(res, 200, { kinds: (physics ? ['modes', 'stability', 'selftest'] : ['selftest']).map((name) => ({ name, summary: name, params_schema: MOCK_SCHEMAS[name] || {} })) });
    if (path === '/api/jobs' && req.method === 'POST') { let spec; try { spec = JSON.parse(body); } catch { return send(res, 400, { error: { code: 'bad_json', message: 'body is not JSON', field: '' } }); } const [c, b] = submit(spec); return send(res, c, b); }
    if (path === '/api/jobs') {
      let list = jobs.filter((j) => (!url.searchParams.get('status') || j.status === url.searchParams.get('status')) && (!url.searchParams.get('kind') || j.kind === url.searchParams.get('kind')));
      const off = Number(url.searchParams.get('offset') || 0), lim = Number(url.searchParams.get('limit') || 50);
      return send(res, 200, { jobs: list.slice(off, off + lim).map(pub), total: list.length });
    }
    let m = path.match(/^\/api\/jobs\/([^/]+)(\/result)?$/);
    if (m) {
      const j = jobs.find((x) => x.id === m[1]);
      if (!j) return send(res, 404, { error: { code: 'not_found', message: `no job ${m[1]}`, field: 'id' } });
      if (req.method === 'DELETE') { if (!['succeeded', 'failed'].includes(j.status)) { j.status = 'cancelled'; j.finished_at = now(); } return send(res, 200, pub(j)); }
      if (m[2]) return j.status === 'succeeded' ? send(res, 200, j.result) : send(res, 409, { error: { code: 'not_finished', message: `job is ${j.status}`, field: '' } });
      return send(res, 200, pub(j));
    }
    if (path.startsWith('/api/')) return send(res, 404, { error: { code: 'not_found', message: 'no such endpoint', field: '' } });
    let file = join(web, path === '/' ? 'index.html' : decodeURIComponent(path));
    if (!file.startsWith(web) || !existsSync(file) || statSync(file).isDirectory()) { res.writeHead(404); return res.end('not found'); }
    res.writeHead(200, { 'Content-Type': MIME[extname(file)] || 'application/octet-stream' });
    res.end(readFileSync(file));
  });
}).listen(port, '127.0.0.1', () => console.log(`mock server on http://127.0.0.1:${port} (web ${web}, physics ${physics})`));
