// Mode-shape helpers (pure: no DOM, no three.js): node groups, rigid-body motion of
// the shuttle, and a plain-words description of a mode derived from its shape. The
// engine's own "description" is shown when it sends one; this is the fallback.

export function nodeGroups(result) {
  const n = (result.nodes || []).length;
  const groups = Array.from({ length: n }, () => new Set());
  (result.elements || []).forEach(([i, j], e) => {
    const g = (result.element_groups || [])[e] || 'structure';
    groups[i]?.add(g);
    groups[j]?.add(g);
  });
  return groups;
}

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm2 = (a) => a[0] * a[0] + a[1] * a[1] + a[2] * a[2];

export function shapeRow(shape, i) {
  const r = shape?.[i];
  if (!Array.isArray(r)) return [0, 0, 0, 0, 0, 0];
  return [0, 1, 2, 3, 4, 5].map((k) => (Number.isFinite(r[k]) ? r[k] : 0));
}

// Index of the node that carries the shuttle's rigid motion.
export function shuttleNode(result) {
  const t = result.node_tags || {};
  for (const k of ['mast_base', 'joint']) if (Number.isInteger(t[k])) return t[k];
  return 0;
}

// Largest translational amplitude of a shape (ft per unit of shape).
export function peakTranslation(shape) {
  let m = 0;
  for (const r of shape || []) if (Array.isArray(r)) m = Math.max(m, Math.hypot(r[0] || 0, r[1] || 0, r[2] || 0));
  return m;
}

const AX = ['x', 'y', 'z'];
const ORD = ['first', 'second', 'third', 'fourth', 'fifth', 'sixth', 'seventh', 'eighth', 'ninth', 'tenth'];
const argmax = (v) => v.reduce((b, x, i) => (x > v[b] ? i : b), 0);

// Returns {type, axis, text} for one mode. `counts` carries ordinals across calls.
export function classifyMode(result, shape, frequencyHz, counts = {}) {
  const nodes = result.nodes || [];
  const groups = nodeGroups(result);
  const b = shuttleNode(result);
  const pb = nodes[b] || [0, 0, 0];
  const ub = shapeRow(shape, b);
  const T = ub.slice(0, 3);
  const R = ub.slice(3, 6);
  let eCable = 0, eRigid = 0, eElastic = 0;
  const cableDir = [0, 0, 0];
  const elasticDir = [0, 0, 0];
  let torsion = 0;
  const tags = result.node_tags || {};
  nodes.forEach((p, i) => {
    const u = shapeRow(shape, i);
    const g = groups[i];
    const onlyCable = g.size > 0 && [...g].every((x) => x === 'cable');
    if (onlyCable) {
      const d = u.slice(0, 3);
      eCable += norm2(d);
      d.forEach((x, k) => (cableDir[k] += x * x));
      return;
    }
    const rigid = [0, 1, 2].map((k) => T[k] + cross(R, sub(p, pb))[k]);
    const e = sub(u.slice(0, 3), rigid);
    eRigid += norm2(rigid);
    eElastic += norm2(e);
    e.forEach((x, k) => (elasticDir[k] += x * x));
    if (i === tags.mast_tip) torsion = Math.abs(u[5] - R[2]) * 2.0; // hexagon radius 2 ft
  });
  const total = eCable + eRigid + eElastic || 1;
  const f = Math.abs(frequencyHz ?? 0);
  const bump = (key) => (counts[key] = (counts[key] || 0) + 1);
  if (eCable / total > 0.5) {
    const k = argmax(cableDir);
    if (k === 2) return { type: 'cable-axial', axis: 'z', text: 'cable axial' };
    const n = bump(`cable-${AX[k]}`);
    return { type: 'cable-bending', axis: AX[k], text: `${ORD[n - 1] || `${n}th`} cable bending, ${AX[k]} direction` };
  }
  if (eElastic / total < 0.08) {
    const rot = R.map((x) => x * x * 25); // rotations weighed by a 5 ft lever
    const tr = T.map((x) => x * x);
    const kr = argmax(rot), kt = argmax(tr);
    const rigidBody = f < 1e-3;
    if (rot[kr] >= tr[kt]) {
      const name = ['roll', 'pitch', 'yaw'][kr];
      return { type: 'rigid-rotation', axis: AX[kr], text: rigidBody ? `${name} rigid-body` : `${name} (gravity-stiffened rocking)` };
    }
    if (rigidBody) return { type: 'rigid-translation', axis: AX[kt], text: `translation ${AX[kt]} rigid-body` };
    return { type: 'pendulum', axis: AX[kt], text: kt === 2 ? 'vertical bounce' : `pendulum ${AX[kt]}` };
  }
  const kd = argmax(elasticDir);
  if (torsion * torsion > Math.max(elasticDir[0], elasticDir[1])) {
    const n = bump('torsion');
    return { type: 'appendage-torsion', axis: 'z', text: `${ORD[n - 1] || `${n}th`} appendage torsion` };
  }
  if (kd === 2) {
    const n = bump('antenna');
    return { type: 'antenna-bending', axis: 'z', text: `${ORD[n - 1] || `${n}th`} antenna out-of-plane bending` };
  }
  const n = bump('bending');
  return { type: 'appendage-bending', axis: AX[kd], text: `${ORD[n - 1] || `${n}th`} appendage bending, ${AX[kd]}_O z_O plane` };
}

export function describeModes(result) {
  const counts = {};
  return (result.modes || []).map((m) => {
    const derived = classifyMode(result, m.shape, m.frequency_hz, counts);
    return { ...derived, text: m.description || derived.text, derived: !m.description };
  });
}

// Points along a beam element from node a to node b, displaced by s times the nodal
// vectors ua, ub ([ux,uy,uz,rx,ry,rz]): linear along the axis, Hermite cubic across it
// (slopes from the nodal rotations), as the finite element itself interpolates.
// Returns seg+1 points [x,y,z].
export function elementPoints(pa, pb, ua, ub, s, seg = 8) {
  const d = sub(pb, pa);
  const L = Math.hypot(d[0], d[1], d[2]) || 1e-12;
  const e = d.map((x) => x / L);
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const ta = ua.slice(0, 3), tb = ub.slice(0, 3);
  const axA = dot(ta, e), axB = dot(tb, e);
  const wa = ta.map((x, k) => x - axA * e[k]);
  const wb = tb.map((x, k) => x - axB * e[k]);
  const sa = cross(ua.slice(3, 6), e); // slope of the transverse displacement at a
  const sb = cross(ub.slice(3, 6), e);
  const pts = [];
  for (let k = 0; k <= seg; k++) {
    const x = k / seg;
    const n1 = 1 - 3 * x * x + 2 * x * x * x, n2 = x - 2 * x * x + x * x * x;
    const n3 = 3 * x * x - 2 * x * x * x, n4 = -x * x + x * x * x;
    const ax = (1 - x) * axA + x * axB;
    pts.push([0, 1, 2].map((c) => pa[c] + x * d[c] + s * (ax * e[c] + n1 * wa[c] + n2 * L * sa[c] + n3 * wb[c] + n4 * L * sb[c])));
  }
  return pts;
}
