// Three.js rendering of the SCOLE structure: undeformed shape dashed (as in the paper's
// figures), deformed shape as tubes coloured by part, shuttle plate and lumped masses
// moving rigidly with the shuttle, the universal joint as a star. z_O is up.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { shapeRow, shuttleNode, elementPoints } from './modeshape.js';
import { GROUP_STYLE, AMP_STOPS } from './style3d.js';

const ZERO6 = [0, 0, 0, 0, 0, 0];

function textSprite(text, { color = '#111827', size = 28, bold = true } = {}) {
  const c = document.createElement('canvas');
  const ctx = c.getContext('2d');
  ctx.font = `${bold ? '600 ' : ''}${size}px Inter, "DejaVu Sans", sans-serif`;
  const w = Math.ceil(ctx.measureText(text).width) + 8;
  c.width = w;
  c.height = size + 10;
  ctx.font = `${bold ? '600 ' : ''}${size}px Inter, "DejaVu Sans", sans-serif`;
  ctx.fillStyle = color;
  ctx.textBaseline = 'middle';
  ctx.fillText(text, 4, c.height / 2);
  const tex = new THREE.CanvasTexture(c);
  tex.colorSpace = THREE.SRGBColorSpace;
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false, sizeAttenuation: false, transparent: true }));
  const h = 0.022;
  s.scale.set((h * c.width) / c.height, h, 1);
  s.renderOrder = 10;
  return s;
}

function starSprite() {
  const c = document.createElement('canvas');
  c.width = c.height = 64;
  const g = c.getContext('2d');
  g.beginPath();
  for (let k = 0; k < 10; k++) {
    const r = k % 2 ? 12 : 29;
    const a = -Math.PI / 2 + (k * Math.PI) / 5;
    g.lineTo(32 + r * Math.cos(a), 32 + r * Math.sin(a));
  }
  g.closePath();
  g.fillStyle = '#f59e0b';
  g.strokeStyle = '#78350f';
  g.lineWidth = 3;
  g.fill();
  g.stroke();
  const tex = new THREE.CanvasTexture(c);
  tex.colorSpace = THREE.SRGBColorSpace;
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false, sizeAttenuation: false }));
  s.scale.set(0.034, 0.034, 1);
  s.renderOrder = 11;
  return s;
}

const UP = new THREE.Vector3(0, 1, 0);

// Colour of a relative amplitude t in [0, 1] on the AMP_STOPS map.
const _ca = new THREE.Color(), _cb = new THREE.Color(), _cg = new THREE.Color();
function amplitudeColor(t, out) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0));
  let k = 0;
  while (k < AMP_STOPS.length - 2 && x > AMP_STOPS[k + 1][0]) k++;
  const [t0, c0] = AMP_STOPS[k], [t1, c1] = AMP_STOPS[k + 1];
  return out.copy(_ca.setHex(c0)).lerp(_cb.setHex(c1), (x - t0) / (t1 - t0));
}
const PICK_PX = 9; // a node is picked when the pointer is within this many pixels of it

function gravityDirection(r) {
  const v = r.gravity_direction || r.gravity;
  if (Array.isArray(v) && v.length === 3 && Math.hypot(...v) > 0) return new THREE.Vector3(...v).normalize();
  if (r.case === 'actual' || r.case === 'massless-cable') return new THREE.Vector3(0, 0, -1);
  if (r.case === 'cantilever') {
    const roll = Number(r.roll_deg) || 0;
    if (Math.abs(roll) < 1e-9) return new THREE.Vector3(0, 0, -1);
    if (Math.abs(Math.abs(roll) - 180) < 1e-9) return new THREE.Vector3(0, 0, 1);
  }
  return null; // zero gravity, or a direction this client would have to guess
}
const SEG = 8; // pieces per element when drawing the deformed shape
const _m = new THREE.Matrix4(), _q = new THREE.Quaternion(), _v = new THREE.Vector3(), _a = new THREE.Vector3(), _b = new THREE.Vector3(), _sc = new THREE.Vector3();

export class StructureScene {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, alpha: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    container.append(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(32, 1, 0.05, 500);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.12;
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(8, -12, 20);
    this.scene.add(sun);
    this.root = new THREE.Group();
    this.scene.add(this.root);
    this.buildGizmo();
    this.tip = document.createElement('div');
    this.tip.className = 'tooltip3d';
    this.tip.hidden = true;
    container.append(this.tip);
    this.ray = new THREE.Raycaster();
    this._move = (ev) => this.hover(ev);
    this._click = (ev) => this.pick(ev);
    this.renderer.domElement.addEventListener('pointermove', this._move);
    this.renderer.domElement.addEventListener('click', this._click);
    this.renderer.domElement.addEventListener('pointerleave', () => (this.tip.hidden = true));
    this.showCable = true;
    this.amplitude = 0; // displayed displacement = amplitude * field
    this.field = null; // [[ux,uy,uz,rx,ry,rz] per node]
    this.animate = true;
    this.colorMode = 'part'; // 'part' (mast, antenna, cable colours) or 'amplitude'
    this.phaseHz = 0.6; // visual oscillation rate
    this.t0 = performance.now();
    this._resize = () => this.resize();
    this.ro = new ResizeObserver(this._resize);
    this.ro.observe(container);
    this.resize();
    this._loop = () => {
      this.raf = requestAnimationFrame(this._loop);
      this.frame();
    };
    this.raf = requestAnimationFrame(this._loop);
  }

  dispose() {
    cancelAnimationFrame(this.raf);
    this.ro.disconnect();
    this.controls.dispose();
    this.root.traverse((o) => {
      o.geometry?.dispose?.();
      if (o.material) [].concat(o.material).forEach((m) => { m.map?.dispose?.(); m.dispose?.(); });
    });
    this.renderer.domElement.removeEventListener('pointermove', this._move);
    this.renderer.domElement.removeEventListener('click', this._click);
    this.setGhosts([]);
    this.renderer.dispose();
    this.renderer.domElement.remove();
    this.tip.remove();
  }

  resize() {
    const w = this.container.clientWidth || 800;
    const h = this.container.clientHeight || 600;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  setModel(result) {
    this.result = result;
    this.root.clear();
    const nodes = (result.nodes || []).map((p) => new THREE.Vector3(p[0] || 0, p[1] || 0, p[2] || 0));
    this.nodes = nodes;
    const elements = (result.elements || []).filter(([i, j]) => nodes[i] && nodes[j]);
    const groups = result.element_groups || [];
    this.elements = elements.map(([i, j], e) => ({ i, j, group: groups[e] || 'structure' }));
    this.b = shuttleNode(result);
    // names of nodes (node_tags: joint, hub, mast_tip..., or a custom structure's node_names)
    this.nodeNames = nodes.map(() => []);
    for (const [name, i] of Object.entries(result.node_tags || {})) if (Number.isInteger(i) && this.nodeNames[i]) this.nodeNames[i].push(name);

    // undeformed: dashed lines
    const pts = [];
    for (const { i, j } of this.elements) pts.push(nodes[i], nodes[j]);
    const dashed = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(pts),
      new THREE.LineDashedMaterial({ color: 0x64748b, dashSize: 0.14, gapSize: 0.1, transparent: true, opacity: 0.75 }));
    dashed.computeLineDistances();
    this.undeformed = dashed;
    this.root.add(dashed);

    // deformed: tubes, SEG straight pieces per element along the element's own interpolation
    this.tubes = new THREE.Group();
    const geo = new THREE.CylinderGeometry(1, 1, 1, 10, 1, true);
    const byGroup = {};
    this.elements.forEach((el, k) => (byGroup[el.group] ||= []).push(k));
    this.instanced = Object.entries(byGroup).map(([group, list]) => {
      const st = GROUP_STYLE[group] || GROUP_STYLE.structure;
      // white material: the colour of each piece is its instance colour (part or amplitude)
      const mesh = new THREE.InstancedMesh(geo, new THREE.MeshStandardMaterial({ color: 0xffffff, roughness: 0.45, metalness: 0.25 }), list.length * SEG);
      mesh.userData = { group, list, radius: st.radius, color: st.color };
      for (let n = 0; n < list.length * SEG; n++) mesh.setColorAt(n, _cg.setHex(st.color));
      mesh.frustumCulled = false;
      this.tubes.add(mesh);
      return mesh;
    });
    this.root.add(this.tubes);

    // node markers for the small appendage masses
    const tags = result.node_tags || {};
    this.markers = [];
    this.pickables = [];
    const sphere = new THREE.SphereGeometry(1, 18, 12);
    for (const [tag, color, r] of [['mast_tip', 0x1e3a8a, 0.11], ['hub', 0x92400e, 0.1]]) {
      if (!Number.isInteger(tags[tag]) || !nodes[tags[tag]]) continue;
      const m = new THREE.Mesh(sphere, new THREE.MeshStandardMaterial({ color, roughness: 0.5 }));
      m.scale.setScalar(r);
      m.userData.node = tags[tag];
      m.userData.info = tag === 'mast_tip' ? 'Antenna–mast attachment (lumped mass)' : 'Antenna hub (lumped mass)';
      this.markers.push(m);
      this.pickables.push(m);
      this.root.add(m);
    }
    // joint star and anchor
    this.star = null;
    if (Number.isInteger(tags.joint) && nodes[tags.joint]) {
      this.star = starSprite();
      this.star.userData.node = tags.joint;
      this.root.add(this.star);
    }
    if (Number.isInteger(tags.anchor) && nodes[tags.anchor]) {
      const a = nodes[tags.anchor];
      const ceiling = new THREE.Mesh(new THREE.BoxGeometry(1.6, 1.6, 0.08), new THREE.MeshStandardMaterial({ color: 0x9ca3af, roughness: 0.8 }));
      ceiling.position.set(a.x, a.y, a.z + 0.04);
      ceiling.userData.cable = true;
      this.root.add(ceiling);
      this.anchor = ceiling;
    }

    // shuttle: pivot at the shuttle node, children in absolute coordinates
    const pb = nodes[this.b] || new THREE.Vector3();
    this.pb = pb.clone();
    this.pivot = new THREE.Group();
    this.pivot.position.copy(pb);
    const body = new THREE.Group();
    body.position.copy(pb).multiplyScalar(-1);
    this.pivot.add(body);
    this.body = body;
    // The joint B as a star: a mesh node when the cable is there, else the shuttle's reference point.
    const B = result.shuttle?.joint;
    if (!this.star && Array.isArray(B)) {
      this.star = starSprite();
      this.star.position.set(B[0], B[1], B[2]);
      body.add(this.star);
    }
    const outline = result.shuttle?.outline || [];
    if (outline.length >= 3) {
      const z = outline.reduce((s, p) => s + (p[2] || 0), 0) / outline.length;
      const shape = new THREE.Shape(outline.map((p) => new THREE.Vector2(p[0], p[1])));
      const plateGeo = new THREE.ExtrudeGeometry(shape, { depth: 0.12, bevelEnabled: false });
      const plate = new THREE.Mesh(plateGeo, new THREE.MeshStandardMaterial({ color: 0xcbd5e1, roughness: 0.7, metalness: 0.1, transparent: true, opacity: 0.85, side: THREE.DoubleSide }));
      plate.position.z = z - 0.06;
      body.add(plate);
      const edge = new THREE.LineSegments(new THREE.EdgesGeometry(plateGeo), new THREE.LineBasicMaterial({ color: 0x334155 }));
      edge.position.z = z - 0.06;
      body.add(edge);
      const ring = outline.concat([outline[0]]).map((p) => new THREE.Vector3(p[0], p[1], z));
      const ghost = new THREE.Line(new THREE.BufferGeometry().setFromPoints(ring), new THREE.LineDashedMaterial({ color: 0x64748b, dashSize: 0.14, gapSize: 0.1 }));
      ghost.computeLineDistances();
      this.root.add(ghost);
    }
    const masses = result.shuttle?.lumped_masses || [];
    for (const lm of masses) {
      if (/plate/i.test(lm.name || '')) continue; // the plate itself is drawn as the plate
      const p = lm.position || [0, 0, 0];
      const r = 0.22 * Math.cbrt(Math.max(lm.mass || 0.1, 0.05));
      const m = new THREE.Mesh(sphere, new THREE.MeshStandardMaterial({ color: 0x7c3aed, roughness: 0.4, metalness: 0.2 }));
      m.scale.setScalar(r);
      m.position.set(p[0], p[1], p[2]);
      body.add(m);
      m.userData.info = `${lm.name}: ${lm.mass} slug at (${p.map((x) => Number(x).toFixed(3)).join(', ')}) ft`;
      this.pickables.push(m);
    }
    this.root.add(this.pivot);

    // gravity, when the case has it, as an arrow in the corner gizmo
    this.setGravity(gravityDirection(result));

    this.setCableVisible(this.showCable);
    this.picked = null;
    this.updateDeformed(0);
    this.updateColors();
    this.fit();
  }

  // Per-node amplitude of the current field: |u| (translation), relative to its largest value.
  nodeAmplitudes() {
    if (!this.field) return null;
    const a = this.nodes.map((_, i) => {
      const u = shapeRow(this.field, i);
      return Math.hypot(u[0], u[1], u[2]);
    });
    const max = Math.max(0, ...a);
    return { value: a, max, relative: a.map((x) => (max > 0 ? x / max : 0)) };
  }

  // 'part': the parts' colours; 'amplitude': each piece coloured by the field's amplitude there.
  setColorMode(mode) {
    this.colorMode = mode === 'amplitude' ? 'amplitude' : 'part';
    this.updateColors();
  }

  updateColors() {
    if (!this.instanced) return;
    const amp = this.colorMode === 'amplitude' ? this.nodeAmplitudes() : null;
    for (const mesh of this.instanced) {
      const { list, color } = mesh.userData;
      let n = 0;
      for (const k of list) {
        const { i, j } = this.elements[k];
        for (let q = 0; q < SEG; q++) {
          if (amp) {
            const t = (q + 0.5) / SEG;
            amplitudeColor((1 - t) * amp.relative[i] + t * amp.relative[j], _cg);
          } else _cg.setHex(color);
          mesh.setColorAt(n++, _cg);
        }
      }
      if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
    }
  }

  setField(field, amplitude, { animate = true, shuttleMotion = null } = {}) {
    this.field = field;
    this.shuttleMotion = shuttleMotion;
    this.amplitude = amplitude;
    this.animate = animate;
    this.t0 = performance.now();
    this.updateDeformed(this.animate ? 0 : 1);
    this.updateColors();
  }

  setAmplitude(a) {
    this.amplitude = a;
    if (!this.animate) this.updateDeformed(1);
  }

  setAnimate(on) {
    this.animate = on;
    this.t0 = performance.now();
    if (!on) this.updateDeformed(1);
  }

  // Overlaid time-lapse (the paper's Fig. 12): each ghost is a line drawing of the structure
  // (cable left out) deformed by its field x amplitude and turned by its attitude `angle` rad
  // about `axis` through `pivot`; older snapshots fainter. An empty list removes them.
  setGhosts(ghosts = []) {
    if (this.ghosts) {
      this.scene.remove(this.ghosts);
      this.ghosts.traverse((o) => { o.geometry?.dispose?.(); o.material?.dispose?.(); });
      this.ghosts = null;
    }
    if (!ghosts.length || !this.nodes) return;
    this.ghosts = new THREE.Group();
    ghosts.forEach((g, k) => {
      const pts = [];
      for (const { i, j, group } of this.elements) {
        if (group === 'cable') continue;
        const pa = this.nodes[i], pb = this.nodes[j];
        const ua = g.field ? shapeRow(g.field, i) : ZERO6, ub = g.field ? shapeRow(g.field, j) : ZERO6;
        const line = elementPoints([pa.x, pa.y, pa.z], [pb.x, pb.y, pb.z], ua, ub, g.amplitude || 0, SEG);
        for (let q = 0; q < SEG; q++) pts.push(new THREE.Vector3(...line[q]), new THREE.Vector3(...line[q + 1]));
      }
      const ring = this.result?.shuttle?.outline || [];
      for (let q = 0; q < ring.length; q++) pts.push(new THREE.Vector3(...ring[q]), new THREE.Vector3(...ring[(q + 1) % ring.length]));
      const opacity = 0.25 + 0.6 * ((k + 1) / ghosts.length);
      const lines = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineBasicMaterial({ color: g.color ?? 0x0f766e, transparent: true, opacity }));
      const q = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(...(g.axis || [1, 0, 0])).normalize(), g.angle || 0);
      const p = new THREE.Vector3(...(g.pivot || [0, 0, 0]));
      lines.quaternion.copy(q);
      lines.position.copy(p).sub(p.clone().applyQuaternion(q));
      this.ghosts.add(lines);
    });
    this.ghosts.userData.count = ghosts.length;
    this.scene.add(this.ghosts);
  }

  // Rigid attitude of the whole drawing: `angle` rad about `axis` through `pivot` (ft), e.g.
  // the maneuver's roll about x_O through the joint. 0 restores the nominal attitude.
  setAttitude(angle = 0, axis = [1, 0, 0], pivot = [0, 0, 0]) {
    const q = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(...axis).normalize(), angle || 0);
    const p = new THREE.Vector3(...pivot);
    this.root.quaternion.copy(q);
    this.root.position.copy(p).sub(p.clone().applyQuaternion(q));
  }

  setCableVisible(on) {
    this.showCable = on;
    if (!this.instanced) return;
    for (const m of this.instanced) if (m.userData.group === 'cable') m.visible = on;
    if (this.anchor) this.anchor.visible = on;
    // dashed undeformed lines: rebuild without cable when hidden
    const pts = [];
    for (const { i, j, group } of this.elements) if (on || group !== 'cable') pts.push(this.nodes[i], this.nodes[j]);
    this.undeformed.geometry.dispose();
    this.undeformed.geometry = new THREE.BufferGeometry().setFromPoints(pts);
    this.undeformed.computeLineDistances();
  }

  displaced(i, s) {
    const p = this.nodes[i];
    if (!this.field || !s) return p.clone();
    const u = shapeRow(this.field, i);
    return new THREE.Vector3(p.x + s * u[0], p.y + s * u[1], p.z + s * u[2]);
  }

  updateDeformed(phase) {
    const s = this.amplitude * phase;
    const pos = this.nodes.map((_, i) => this.displaced(i, s));
    this.currentPositions = pos;
    for (const mesh of this.instanced) {
      const { list, radius } = mesh.userData;
      let n = 0;
      for (const k of list) {
        const { i, j } = this.elements[k];
        const pa = this.nodes[i], pb = this.nodes[j];
        const ua = this.field && s ? shapeRow(this.field, i) : ZERO6;
        const ub = this.field && s ? shapeRow(this.field, j) : ZERO6;
        const pts = elementPoints([pa.x, pa.y, pa.z], [pb.x, pb.y, pb.z], ua, ub, s, SEG);
        for (let q = 0; q < SEG; q++) {
          _a.fromArray(pts[q]);
          _b.fromArray(pts[q + 1]);
          _v.subVectors(_b, _a);
          const len = _v.length() || 1e-6;
          _q.setFromUnitVectors(UP, _v.divideScalar(len));
          _a.addScaledVector(_v, len / 2);
          _sc.set(radius, len * 1.02, radius);
          _m.compose(_a, _q, _sc);
          mesh.setMatrixAt(n++, _m);
        }
      }
      mesh.instanceMatrix.needsUpdate = true;
    }
    for (const mk of this.markers) mk.position.copy(pos[mk.userData.node]);
    if (this.star && Number.isInteger(this.star.userData.node)) this.star.position.copy(pos[this.star.userData.node]);
    // Shuttle rigid motion: the mode's shuttle_motion (translation of B, rotation) when the
    // engine sends it, else the six components of the node clamped to the shuttle.
    let u = this.field ? shapeRow(this.field, this.b) : [0, 0, 0, 0, 0, 0];
    let pivot = this.nodes[this.b] || new THREE.Vector3();
    const sm = this.shuttleMotion;
    const B = this.result?.shuttle?.joint;
    if (sm && Array.isArray(sm.translation) && Array.isArray(sm.rotation) && Array.isArray(B)) {
      u = [...sm.translation, ...sm.rotation].map((x) => (Number.isFinite(x) ? x : 0));
      pivot = new THREE.Vector3(B[0], B[1], B[2]);
    }
    if (!this.pb.equals(pivot)) {
      this.pb.copy(pivot);
      this.body.position.copy(pivot).multiplyScalar(-1);
    }
    this.pivot.position.set(this.pb.x + s * u[0], this.pb.y + s * u[1], this.pb.z + s * u[2]);
    const rv = new THREE.Vector3(u[3], u[4], u[5]).multiplyScalar(s);
    const ang = rv.length();
    if (ang > 1e-12) this.pivot.quaternion.setFromAxisAngle(rv.normalize(), ang);
    else this.pivot.quaternion.identity();
  }

  // The mesh node nearest to the pointer on screen (within PICK_PX), drawn where it is now.
  nodeAt(ev) {
    if (!this.nodes?.length) return null;
    const rect = this.renderer.domElement.getBoundingClientRect();
    const px = ev.clientX - rect.left, py = ev.clientY - rect.top;
    this.root.updateMatrixWorld();
    let best = null, bestD = PICK_PX;
    const pos = this.currentPositions || this.nodes;
    pos.forEach((p, i) => {
      if (!this.showCable && this.isCableOnly(i)) return;
      _v.copy(p).applyMatrix4(this.root.matrixWorld).project(this.camera);
      if (_v.z > 1) return; // behind the camera
      const d = Math.hypot((_v.x + 1) * rect.width / 2 - px, (1 - _v.y) * rect.height / 2 - py);
      if (d < bestD) { bestD = d; best = i; }
    });
    return best;
  }

  isCableOnly(i) {
    const touching = this.elements.filter((e) => e.i === i || e.j === i);
    return touching.length > 0 && touching.every((e) => e.group === 'cable');
  }

  // Node number (0-based index in the result's nodes), names, position and amplitude.
  nodeInfo(i) {
    const p = this.nodes[i];
    const groups = [...new Set(this.elements.filter((e) => e.i === i || e.j === i).map((e) => e.group))];
    const amp = this.nodeAmplitudes();
    return {
      node: i,
      names: this.nodeNames?.[i] || [],
      groups,
      position: [p.x, p.y, p.z],
      amplitude: amp ? amp.relative[i] : null,
      text: `Node ${i}${this.nodeNames?.[i]?.length ? ` (${this.nodeNames[i].join(', ')})` : ''} · ${groups.join('/') || 'free'} · (${[p.x, p.y, p.z].map((x) => x.toFixed(3)).join(', ')}) ft${amp ? ` · amplitude ${(amp.relative[i] * 100).toFixed(0)} % of max` : ''}`,
    };
  }

  // Click: pick the node under the pointer (or clear); the container gets a 'nodepick' event.
  pick(ev) {
    const i = this.nodeAt(ev);
    this.picked = i;
    const info = i === null ? null : this.nodeInfo(i);
    if (i === null) delete this.container.dataset.pickedNode;
    else this.container.dataset.pickedNode = String(i);
    this.container.dispatchEvent(new CustomEvent('nodepick', { detail: info }));
  }

  hover(ev) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((ev.clientX - rect.left) / rect.width) * 2 - 1, -((ev.clientY - rect.top) / rect.height) * 2 + 1);
    this.ray.setFromCamera(ndc, this.camera);
    const hit = this.pickables?.length ? this.ray.intersectObjects(this.pickables, false)[0] : null;
    const node = hit ? null : this.nodeAt(ev);
    if (!hit && node === null) {
      this.tip.hidden = true;
      return;
    }
    this.tip.textContent = hit ? hit.object.userData.info : this.nodeInfo(node).text;
    this.tip.style.left = `${ev.clientX - rect.left + 14}px`;
    this.tip.style.top = `${ev.clientY - rect.top + 10}px`;
    this.tip.hidden = false;
  }

  // Axes x_O y_O z_O in a corner, turning with the camera.
  buildGizmo() {
    this.gizmo = new THREE.Scene();
    this.gizmoCam = new THREE.OrthographicCamera(-2.3, 2.3, 2.3, -2.3, 0.1, 10);
    [[1, 0, 0, 0xdc2626, 'x_O'], [0, 1, 0, 0x059669, 'y_O'], [0, 0, 1, 0x2563eb, 'z_O']].forEach(([x, y, z, c, t]) => {
      const dir = new THREE.Vector3(x, y, z);
      this.gizmo.add(new THREE.ArrowHelper(dir, new THREE.Vector3(), 1, c, 0.3, 0.16));
      const s = textSprite(t, { color: `#${c.toString(16).padStart(6, '0')}`, size: 30 });
      s.material.sizeAttenuation = true;
      s.scale.set((0.62 * s.scale.x) / s.scale.y, 0.62, 1);
      s.position.copy(dir.multiplyScalar(1.38));
      this.gizmo.add(s);
    });
  }

  setGravity(g) {
    if (this.gArrow) {
      this.gizmo.remove(this.gArrow, this.gLabel);
      this.gArrow.dispose?.();
      this.gLabel.material.map?.dispose();
      this.gLabel.material.dispose();
      this.gArrow = this.gLabel = null;
    }
    if (!g) return;
    this.gDir = g.clone();
    this.gArrow = new THREE.ArrowHelper(g, new THREE.Vector3(), 1.1, 0x7c2d12, 0.3, 0.16);
    this.gLabel = textSprite('g', { color: '#7c2d12', size: 30 });
    this.gLabel.material.sizeAttenuation = true;
    this.gLabel.scale.set((0.62 * this.gLabel.scale.x) / this.gLabel.scale.y, 0.62, 1);
    this.gizmo.add(this.gArrow, this.gLabel);
  }

  renderGizmo() {
    const size = 150;
    const w = this.container.clientWidth || 800;
    const dir = new THREE.Vector3().subVectors(this.camera.position, this.controls.target).normalize();
    this.gizmoCam.position.copy(dir.multiplyScalar(4));
    this.gizmoCam.up.copy(this.camera.up);
    this.gizmoCam.lookAt(0, 0, 0);
    if (this.gArrow) {
      // beside the axes, to the right on screen, whatever the view
      this.gizmoCam.updateMatrixWorld();
      const right = new THREE.Vector3().setFromMatrixColumn(this.gizmoCam.matrixWorld, 0);
      this.gArrow.position.copy(right).multiplyScalar(1.75).addScaledVector(this.gDir, -0.55);
      this.gLabel.position.copy(this.gArrow.position).addScaledVector(this.gDir, 1.4);
    }
    const r = this.renderer;
    r.autoClear = false;
    r.clearDepth();
    r.setScissorTest(true);
    r.setViewport(w - size - 12, 84, size, size);
    r.setScissor(w - size - 12, 84, size, size);
    r.render(this.gizmo, this.gizmoCam);
    r.setScissorTest(false);
    r.setViewport(0, 0, w, this.container.clientHeight || 600);
    r.autoClear = true;
  }

  frame() {
    if (this.field && this.animate) {
      const t = (performance.now() - this.t0) / 1000;
      this.updateDeformed(Math.sin(2 * Math.PI * this.phaseHz * t));
    }
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
    this.renderGizmo();
  }

  // Bounds of the spacecraft, with the cable only when asked for.
  bounds(withCable = false) {
    const box = new THREE.Box3();
    this.nodes.forEach((p, i) => {
      if (withCable || !this.isCableOnly(i)) box.expandByPoint(p);
    });
    for (const p of this.result?.shuttle?.outline || []) box.expandByPoint(new THREE.Vector3(...p));
    for (const lm of this.result?.shuttle?.lumped_masses || []) if (lm.position) box.expandByPoint(new THREE.Vector3(...lm.position).add(new THREE.Vector3(0, 0, 0.8)));
    if (box.isEmpty()) box.setFromCenterAndSize(new THREE.Vector3(), new THREE.Vector3(10, 10, 10));
    return box;
  }

  // view: 'iso' (from above and slightly behind the shuttle, as the paper), 'front', 'side', 'top'
  fit(view = 'iso', { withCable = false } = {}) {
    const box = this.bounds(withCable);
    const c = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const r = Math.max(size.length() / 2, 1);
    const dist = (r / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2))) * 1.15;
    const dirs = { iso: [-0.9, -0.55, 0.45], front: [0, -1, 0.0001], side: [1, 0, 0.0001], top: [0.0001, -0.0001, 1] };
    const d = new THREE.Vector3(...(dirs[view] || dirs.iso)).normalize();
    this.camera.up.set(0, 0, 1);
    if (view === 'top') this.camera.up.set(0, 1, 0);
    this.camera.position.copy(c).addScaledVector(d, dist);
    this.camera.near = dist / 100;
    this.camera.far = dist * 10;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(c);
    this.controls.update();
  }

  pngDataUrl() {
    this.renderer.render(this.scene, this.camera);
    this.renderGizmo();
    return this.renderer.domElement.toDataURL('image/png');
  }
}
