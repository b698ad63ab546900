// The 3D view: world (z up, metres), reference and flown paths, obstacles and windows, and
// each vehicle as a small quadrotor (body, arms, rotors) posed from the log's position and
// quaternion (w, x, y, z) of R_WB at the replay time.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Line2 } from 'three/addons/lines/Line2.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import { LineGeometry } from 'three/addons/lines/LineGeometry.js';
import { ConvexGeometry } from 'three/addons/geometries/ConvexGeometry.js';
import { el, num, vehicleColor } from './format.js';
import { locate } from './timeline.js';

const FRONT = 0xef4444;
const ARM = 0x1f2937;

// WebGL, and whether it is a software rasteriser (SwiftShader, llvmpipe: a headless browser
// or a machine without a GPU), where antialiasing and a large shadow map cost seconds.
function webglInfo() {
  try {
    const c = document.createElement('canvas');
    const gl = window.WebGLRenderingContext && (c.getContext('webgl2') || c.getContext('webgl'));
    if (!gl) return { ok: false };
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    const name = ext ? String(gl.getParameter(ext.UNMASKED_RENDERER_WEBGL)) : '';
    const lose = gl.getExtension('WEBGL_lose_context');
    if (lose) lose.loseContext();
    return { ok: true, software: /swiftshader|llvmpipe|softpipe|software/i.test(name) };
  } catch (e) {
    return { ok: false };
  }
}

// A quadrotor in its body frame (x forward, z along the thrust), metres.
function buildQuadrotor(geometry, colorHex, ghost) {
  const group = new THREE.Group();
  const tip = geometry.tip_to_tip || 0.1;
  const rr = geometry.rotor_radius || tip * 0.2;
  const h = geometry.body_height || tip * 0.2;
  const armR = Math.max(tip * 0.014, 0.0008);
  const opacity = ghost ? 0.32 : 1;
  const mat = (color, extra = {}) => new THREE.MeshPhongMaterial({
    color, shininess: 40, transparent: Boolean(ghost || extra.transparent), opacity: ghost ? opacity * (extra.opacity || 1) : (extra.opacity || 1), depthWrite: !ghost && !extra.transparent, side: extra.side || THREE.FrontSide,
  });
  const bodyMat = mat(colorHex);
  let maxArm = 0;
  for (const r of geometry.rotors) maxArm = Math.max(maxArm, Math.hypot(r[0], r[1]));
  const bodyW = Math.max(maxArm * 0.55, tip * 0.2);
  const body = new THREE.Mesh(new THREE.BoxGeometry(bodyW, bodyW * 0.62, h * 0.42), bodyMat);
  body.castShadow = !ghost;
  group.add(body);
  const nose = new THREE.Mesh(new THREE.BoxGeometry(bodyW * 0.25, bodyW * 0.3, h * 0.2), mat(FRONT));
  nose.position.set(bodyW * 0.55, 0, 0);
  group.add(nose);
  const blades = [];
  geometry.rotors.forEach((r) => {
    const p = new THREE.Vector3(r[0], r[1], r[2]);
    const len = p.length();
    const front = r[0] > 1e-9;
    if (len > 1e-9) {
      const arm = new THREE.Mesh(new THREE.CylinderGeometry(armR, armR, len, 10), mat(front ? FRONT : ARM));
      arm.position.copy(p).multiplyScalar(0.5);
      arm.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), p.clone().normalize());
      arm.castShadow = !ghost;
      group.add(arm);
    }
    const motor = new THREE.Mesh(new THREE.CylinderGeometry(armR * 2.2, armR * 2.2, h * 0.45, 16), mat(0x111827));
    motor.rotation.x = Math.PI / 2;
    motor.position.copy(p);
    group.add(motor);
    const disc = new THREE.Mesh(new THREE.CircleGeometry(rr, 32),
      mat(front ? 0xfca5a5 : 0x94a3b8, { transparent: true, opacity: 0.28 }));
    disc.position.set(p.x, p.y, p.z + h * 0.26);
    group.add(disc);
    const ring = new THREE.Mesh(new THREE.TorusGeometry(rr, Math.max(armR * 0.45, 0.0005), 4, 32), mat(front ? FRONT : 0x475569));
    ring.position.copy(disc.position);
    group.add(ring);
    const blade = new THREE.Group();
    const b = new THREE.Mesh(new THREE.BoxGeometry(rr * 1.9, rr * 0.16, h * 0.05), mat(0x0f172a));
    blade.add(b);
    blade.position.set(p.x, p.y, p.z + h * 0.3);
    blade.userData.spin = r[3] || 1;
    group.add(blade);
    blades.push(blade);
  });
  // The thrust direction b3: the attitude a reader wants to see at a window.
  const arrow = new THREE.Group();
  const shaft = new THREE.Mesh(new THREE.CylinderGeometry(armR * 0.6, armR * 0.6, tip * 0.9, 8), mat(colorHex));
  shaft.rotation.x = Math.PI / 2;
  shaft.position.z = tip * 0.45;
  const head = new THREE.Mesh(new THREE.ConeGeometry(tip * 0.06, tip * 0.22, 12), mat(colorHex));
  head.rotation.x = Math.PI / 2;
  head.position.z = tip * 1.0;
  arrow.add(shaft, head);
  arrow.visible = !ghost;
  group.add(arrow);
  group.userData.blades = blades;
  group.userData.arrow = arrow;
  return group;
}

function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  const m = x / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

// Vertices of { x : n_i . x <= d_i } (every triple of planes, kept if inside all).
function polytopeVertices(normals, offsets) {
  const pts = [];
  const n = normals.map((v) => new THREE.Vector3(v[0], v[1], v[2]));
  const tol = 1e-9 * (1 + Math.max(...offsets.map(Math.abs)));
  for (let i = 0; i < n.length; i++) {
    for (let j = i + 1; j < n.length; j++) {
      for (let k = j + 1; k < n.length; k++) {
        const m = new THREE.Matrix3().set(n[i].x, n[i].y, n[i].z, n[j].x, n[j].y, n[j].z, n[k].x, n[k].y, n[k].z);
        if (Math.abs(m.determinant()) < 1e-12) continue;
        const x = new THREE.Vector3(offsets[i], offsets[j], offsets[k]).applyMatrix3(m.clone().invert());
        if (n.every((nv, q) => nv.dot(x) <= offsets[q] + tol)) pts.push(x);
      }
    }
  }
  return pts;
}

function frameBasis(win) {
  const n = new THREE.Vector3(...win.normal).normalize();
  const l = new THREE.Vector3(...win.long_axis);
  l.addScaledVector(n, -l.dot(n)).normalize();
  const s = new THREE.Vector3().crossVectors(n, l);
  return { n, l, s };
}

export class SceneView {
  constructor(container, data, timeline) {
    this.data = data;
    this.timeline = timeline;
    this.container = container;
    this.vehicles = [];
    this.contacts = [];
    this.ghosts = [];
    this.follow = false;
    const info = webglInfo();
    this.ok = info.ok;
    // Full quality on a GPU, or when asked for (#hq, e.g. for screenshots).
    this.lite = info.software && !/hq/.test(location.hash);
    this.build();
  }

  build() {
    const data = this.data;
    const view = el('div', { class: 'ff-scene-view', id: 'ff-scene-view' });
    this.view = view;
    const card = el('div', { class: 'ff-card ff-scene' }, view);
    this.container.append(card);
    if (!this.ok) {
      view.append(el('div', { class: 'ff-nowebgl', text: 'This browser has no WebGL: the 3D replay cannot be drawn (the plots below do not need it).' }));
      return;
    }
    const renderer = new THREE.WebGLRenderer({ antialias: !this.lite, alpha: true });
    renderer.setPixelRatio(this.lite ? 1 : Math.min(window.devicePixelRatio || 1, 2));
    renderer.shadowMap.enabled = !this.lite;  // software WebGL: no shadow pass
    renderer.shadowMap.type = THREE.PCFShadowMap;
    renderer.domElement.id = 'ff-scene-canvas';
    renderer.domElement.tabIndex = 0;
    view.append(renderer.domElement);
    this.renderer = renderer;
    const scene = new THREE.Scene();
    this.scene = scene;
    const camera = new THREE.PerspectiveCamera(40, 2, 0.001, 1e5);
    camera.up.set(0, 0, 1);
    this.camera = camera;

    // Extent of everything drawn.
    const box = new THREE.Box3();
    const addPath = (p) => { for (let i = 0; i < p.x.length; i++) box.expandByPoint(new THREE.Vector3(p.x[i], p.y[i], p.z[i])); };
    for (const v of data.vehicles) { addPath(v.path); if (v.reference) addPath(v.reference); }
    const world = data.world || { boxes: [], polytopes: [], windows: [] };
    for (const b of world.boxes || []) { box.expandByPoint(new THREE.Vector3(...b.min)); box.expandByPoint(new THREE.Vector3(...b.max)); }
    for (const w of world.windows || []) box.expandByPoint(new THREE.Vector3(...w.center));
    if (world.bounds) { box.expandByPoint(new THREE.Vector3(...world.bounds.min)); box.expandByPoint(new THREE.Vector3(...world.bounds.max)); }
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 1));
    const size = box.getSize(new THREE.Vector3());
    const extent = Math.max(size.x, size.y, size.z, 0.5);
    this.box = box;
    this.extent = extent;

    scene.add(new THREE.HemisphereLight(0xffffff, 0xb8c2cc, 1.9));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    const centre = box.getCenter(new THREE.Vector3());
    sun.position.copy(centre).add(new THREE.Vector3(0.35 * extent, -0.55 * extent, 1.6 * extent));
    sun.target.position.copy(centre);
    sun.castShadow = true;
    sun.shadow.mapSize.set(this.lite ? 1024 : 2048, this.lite ? 1024 : 2048);
    const sc = sun.shadow.camera;
    sc.left = sc.bottom = -extent; sc.right = sc.top = extent; sc.near = 0.01; sc.far = 6 * extent;
    sun.shadow.bias = -0.0005;
    scene.add(sun, sun.target);

    // Ground and grid at z = 0 (or below everything drawn).
    const zGround = Math.min(0, box.min.z);
    const step = niceStep(extent / 8);
    const half = Math.ceil((extent * 0.9) / step) * step;
    const ground = new THREE.Mesh(new THREE.PlaneGeometry(2 * half + 2 * step, 2 * half + 2 * step),
      new THREE.MeshPhongMaterial({ color: 0xdfe4eb, shininess: 0 }));
    ground.position.set(Math.round(centre.x / step) * step, Math.round(centre.y / step) * step, zGround - 1e-4 * extent);
    ground.receiveShadow = true;
    scene.add(ground);
    const grid = new THREE.GridHelper(2 * half, Math.round((2 * half) / step), 0x94a3b8, 0xcbd5e1);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(ground.position.x, ground.position.y, zGround);
    scene.add(grid);
    this.gridStep = step;
    const axes = new THREE.AxesHelper(step);
    axes.position.set(0, 0, zGround + 1e-3 * extent);
    scene.add(axes);

    this.lineMaterials = [];
    const line = (p, color, width, dashed, opacity = 1) => {
      const pos = [];
      for (let i = 0; i < p.x.length; i++) pos.push(p.x[i], p.y[i], p.z[i]);
      if (pos.length < 6) return null;
      const g = new LineGeometry();
      g.setPositions(pos);
      // Every line is "dashed" (a solid one with no gap), so that all share one shader.
      const m = new LineMaterial({ color, linewidth: width, dashed: true, dashSize: extent / 60, gapSize: dashed ? extent / 90 : 0, transparent: opacity < 1, opacity });
      this.lineMaterials.push(m);
      const l = new Line2(g, m);
      l.computeLineDistances();
      scene.add(l);
      return l;
    };

    // World.
    if (world.bounds) {
      const b = new THREE.Box3(new THREE.Vector3(...world.bounds.min), new THREE.Vector3(...world.bounds.max));
      scene.add(new THREE.Box3Helper(b, 0x94a3b8));
    }
    const obstacleMat = new THREE.MeshPhongMaterial({ color: 0x64748b, shininess: 10, transparent: true, opacity: 0.55 });
    for (const b of world.boxes || []) {
      const s = new THREE.Vector3(...b.max).sub(new THREE.Vector3(...b.min));
      const m = new THREE.Mesh(new THREE.BoxGeometry(s.x, s.y, s.z), obstacleMat);
      m.position.copy(new THREE.Vector3(...b.min).add(new THREE.Vector3(...b.max)).multiplyScalar(0.5));
      m.castShadow = true;
      scene.add(m);
      const e = new THREE.LineSegments(new THREE.EdgesGeometry(m.geometry), new THREE.LineBasicMaterial({ color: 0x334155 }));
      e.position.copy(m.position);
      scene.add(e);
    }
    for (const p of world.polytopes || []) {
      const pts = polytopeVertices(p.normals, p.offsets);
      if (pts.length < 4) continue;
      const g = new ConvexGeometry(pts);
      const m = new THREE.Mesh(g, obstacleMat);
      m.castShadow = true;
      scene.add(m);
      scene.add(new THREE.LineSegments(new THREE.EdgesGeometry(g, 20), new THREE.LineBasicMaterial({ color: 0x334155 })));
    }
    const frameMat = new THREE.MeshPhongMaterial({ color: 0xf59e0b, shininess: 30 });
    for (const w of world.windows || []) {
      const { n, l, s } = frameBasis(w);
      const c = new THREE.Vector3(...w.center);
      const fw = w.frame_width, th = w.thickness;
      const basis = new THREE.Matrix4().makeBasis(l, s, n);
      const bar = (along, across, offL, offS) => {
        const m = new THREE.Mesh(new THREE.BoxGeometry(along, across, th), frameMat);
        m.quaternion.setFromRotationMatrix(basis);
        m.position.copy(c).addScaledVector(l, offL).addScaledVector(s, offS);
        m.castShadow = true;
        scene.add(m);
      };
      bar(w.long_side + 2 * fw, fw, 0, (w.short_side + fw) / 2);
      bar(w.long_side + 2 * fw, fw, 0, -(w.short_side + fw) / 2);
      bar(fw, w.short_side, (w.long_side + fw) / 2, 0);
      bar(fw, w.short_side, -(w.long_side + fw) / 2, 0);
    }

    // Waypoints (the trajectory's knots).
    const wpMat = new THREE.MeshPhongMaterial({ color: 0xffffff, shininess: 60, transparent: true, opacity: 0.65 });
    for (const w of data.waypoints || []) {
      const r = extent / 320;
      const m = new THREE.Mesh(new THREE.SphereGeometry(r, 16, 12), wpMat);
      m.position.set(...w.position);
      scene.add(m);
    }

    // Vehicles, paths, trails.
    this.scaleFactor = this.defaultScale();
    data.vehicles.forEach((v, i) => {
      const color = new THREE.Color(vehicleColor(data, i));
      if (v.reference) line(v.reference, 0x475569, 1.6, true, 0.9);
      const full = line(v.path, color, 2.2, false, v.reference ? 0.35 : 0.55);
      const trail = line(v.path, color, 3.2, false);
      const quad = buildQuadrotor(v.geometry, color, false);
      quad.traverse((o) => { if (o.isMesh) o.castShadow = true; });
      scene.add(quad);
      this.vehicles.push({ data: v, quad, trail, full, angle: 0, color });
    });
    for (const c of data.contacts || []) {
      if (!c.point) continue;
      const m = new THREE.Mesh(new THREE.SphereGeometry(extent / 120, 16, 12), new THREE.MeshPhongMaterial({ color: 0xdc2626, emissive: 0x7f1d1d }));
      m.position.set(...c.point);
      m.visible = false;
      scene.add(m);
      this.contacts.push({ c, mesh: m });
    }

    this.controls = new OrbitControls(camera, renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => this.render());
    this.setView('3/4');

    // Overlays.
    this.hud = el('div', { class: 'ff-hud' });
    view.append(this.hud);
    const legend = el('div', { class: 'ff-legend3d' },
      data.vehicles.map((v, i) => el('div', {}, el('span', { class: 'ff-sw', style: `background:${vehicleColor(data, i)}` }), `${v.name} (${data.kind === 'plan' ? 'planned' : 'flown'})`)),
      data.vehicles.some((v) => v.reference) ? el('div', {}, el('span', { class: 'ff-sw dash' }), 'reference') : null,
      (world.windows || []).length ? el('div', {}, el('span', { class: 'ff-sw', style: 'background:#f59e0b;height:6px' }), 'window frame') : null,
      (world.boxes || []).length + (world.polytopes || []).length ? el('div', {}, el('span', { class: 'ff-sw', style: 'background:#64748b;height:6px' }), 'obstacle') : null,
      (data.waypoints || []).length ? el('div', {}, el('span', { class: 'ff-sw', style: 'background:#fff;border:1px solid #0f172a;height:7px;width:7px;border-radius:50%' }), 'waypoint') : null,
      el('div', { style: 'color:#6b7280;margin-top:2px' }, `grid ${num(step)} m, `, this.scaleNote = el('span')));
    this.legend = legend;
    view.append(legend);
    const views = el('div', { class: 'ff-views' });
    const names = ['3/4', 'top', 'side', 'front'];
    if ((world.windows || []).length) names.push('window');
    for (const name of names) views.append(el('button', { class: 'ff-btn', text: name, onclick: () => { this.follow = false; this.followBtn.classList.remove('on'); this.setView(name); } }));
    this.followBtn = el('button', { class: 'ff-btn', text: 'follow', title: 'keep the camera on the first vehicle', onclick: () => { this.follow = !this.follow; this.followBtn.classList.toggle('on', this.follow); this.update(this.timeline.t); } });
    views.append(this.followBtn);
    view.append(views);

    new ResizeObserver(() => this.resize()).observe(view);
    this.resize();
    this.timeline.on((t) => this.update(t));
    this.update(this.timeline.t);
  }

  // 0: auto, each vehicle drawn at least MIN_PIXELS across (true size when the camera is
  // close enough); otherwise a fixed factor.
  defaultScale() { return 0; }

  setScale(s) {
    this.scaleFactor = s;
    this.render();
  }

  applyScale() {
    const MIN_PIXELS = 30;
    const h = this.view.clientHeight || 500;
    const k = 2 * Math.tan((this.camera.fov * Math.PI) / 360);
    let shown = 1;
    const fit = (obj, tip) => {
      let s = this.scaleFactor;
      if (!s) {
        const d = Math.max(this.camera.position.distanceTo(obj.position), 1e-6);
        s = Math.max(1, (MIN_PIXELS * d * k) / (h * tip));
      }
      obj.scale.setScalar(s);
      return s;
    };
    this.vehicles.forEach((v, i) => {
      const s = fit(v.quad, v.data.geometry.tip_to_tip || 0.1);
      if (i === 0) shown = s;
    });
    for (const g of this.ghosts) fit(g, g.userData.tip);
    if (this.scaleNote) this.scaleNote.textContent = shown > 1.05 ? `vehicles drawn x${num(shown, 2)}` : 'vehicles to scale';
  }

  setView(name) {
    const box = this.box;
    const c = box.getCenter(new THREE.Vector3());
    const r = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 0.3);
    const dir = (az, el) => new THREE.Vector3(Math.cos(el) * Math.cos(az), Math.cos(el) * Math.sin(az), Math.sin(el));
    const deg = Math.PI / 180;
    let d = dir(-125 * deg, 24 * deg), dist = 2.1 * r;
    if (name === 'top') d = dir(-90 * deg, 89.5 * deg);
    if (name === 'side') d = dir(-90 * deg, 4 * deg);
    if (name === 'front') d = dir(180 * deg, 4 * deg);
    if (name === 'window') {
      const w = this.data.world.windows[0];
      const { n, l } = frameBasis(w);
      c.set(...w.center);
      // From ahead of the opening, off to one side and a little above: the roll reads.
      const up = new THREE.Vector3(0, 0, 1);
      let side = new THREE.Vector3().crossVectors(up, n);
      if (side.lengthSq() < 1e-9) side = l.clone();
      side.normalize();
      d = n.clone().multiplyScalar(-0.62).addScaledVector(side, -0.62).addScaledVector(up, 0.3).normalize();
      dist = Math.max(4.5 * w.long_side, 0.6);
    }
    this.camera.position.copy(c).addScaledVector(d, dist);
    this.controls.target.copy(c);
    this.controls.update();
    this.render();
  }

  // Pose of vehicle v at time t: linear in position, slerp in attitude.
  pose(v, t) {
    const rp = v.data.replay;
    const [k, a] = locate(rp.t, t);
    const k1 = Math.min(k + 1, rp.t.length - 1);
    const P = rp.position, Q = rp.quaternion;
    const p = new THREE.Vector3(
      P[3 * k] + a * (P[3 * k1] - P[3 * k]), P[3 * k + 1] + a * (P[3 * k1 + 1] - P[3 * k + 1]), P[3 * k + 2] + a * (P[3 * k1 + 2] - P[3 * k + 2]));
    const q0 = new THREE.Quaternion(Q[4 * k + 1], Q[4 * k + 2], Q[4 * k + 3], Q[4 * k]).normalize();
    const q1 = new THREE.Quaternion(Q[4 * k1 + 1], Q[4 * k1 + 2], Q[4 * k1 + 3], Q[4 * k1]).normalize();
    const q = new THREE.Quaternion().slerpQuaternions(q0, q1, a);
    let w = 0;
    if (rp.rotors) {
      for (let i = 0; i < rp.rotors; i++) w += rp.rotor_speed[rp.rotors * k + i];
      w /= rp.rotors;
    }
    return { p, q, k, w };
  }

  update(t) {
    if (!this.ok) return;
    const hud = [`<b>t</b> ${t.toFixed(3)} s`];
    this.vehicles.forEach((v, i) => {
      const { p, q, w } = this.pose(v, t);
      v.quad.position.copy(p);
      v.quad.quaternion.copy(q);
      // Blades turn at a fixed fraction of the rotor speed, so that they read as spinning.
      v.angle = t * (w > 0 ? Math.min(w, 3000) * 0.02 : 20);
      for (const b of v.quad.userData.blades) b.rotation.z = b.userData.spin * v.angle;
      if (v.trail) {
        const [k] = locate(v.data.path.t, t);
        v.trail.geometry.instanceCount = Math.max(0, k);
      }
      if (i < 4) {
        const b3z = 1 - 2 * (q.x * q.x + q.y * q.y);
        const tilt = Math.acos(Math.max(-1, Math.min(1, b3z))) * 180 / Math.PI;
        hud.push(`<b>${v.data.name}</b> z ${p.z.toFixed(2)} m, tilt ${tilt.toFixed(1)}&deg;`);
      }
      if (i === 0 && this.follow) {
        const delta = p.clone().sub(this.controls.target);
        this.camera.position.add(delta);
        this.controls.target.copy(p);
        this.controls.update();
      }
    });
    if (this.vehicles.length) hud.push(`<span style="color:#94a3b8">tilt from the ${this.data.kind === 'plan' ? 'flatness map' : 'log'}'s quaternion</span>`);
    for (const c of this.contacts) {
      const age = t - c.c.time;
      c.mesh.visible = age >= 0;
      c.mesh.scale.setScalar(age >= 0 && age < 0.3 ? 1 + 2 * (0.3 - age) / 0.3 : 1);
    }
    this.hud.innerHTML = hud.join('<br>');
    this.render();
  }

  // Semi-transparent copies of each vehicle at equal arc-length spacing along its path.
  setSnapshots(on, count = 14) {
    for (const g of this.ghosts) this.scene.remove(g);
    this.ghosts = [];
    if (on) {
      for (const v of this.vehicles) {
        const rp = v.data.replay;
        const n = rp.t.length;
        if (n < 2) continue;
        const s = [0];
        for (let k = 1; k < n; k++) {
          s.push(s[k - 1] + Math.hypot(rp.position[3 * k] - rp.position[3 * k - 3], rp.position[3 * k + 1] - rp.position[3 * k - 2], rp.position[3 * k + 2] - rp.position[3 * k - 1]));
        }
        for (let j = 0; j < count; j++) {
          const target = (s[n - 1] * (j + 0.5)) / count;
          const [k, a] = locate(s, target);
          const t = rp.t[k] + a * ((rp.t[Math.min(k + 1, n - 1)] || rp.t[k]) - rp.t[k]);
          const { p, q } = this.pose(v, t);
          const g = buildQuadrotor(v.data.geometry, v.color, true);
          g.position.copy(p);
          g.quaternion.copy(q);
          g.userData.tip = v.data.geometry.tip_to_tip || 0.1;
          this.scene.add(g);
          this.ghosts.push(g);
        }
      }
    }
    this.render();
  }

  resize() {
    if (!this.renderer) return;
    const w = this.view.clientWidth, h = this.view.clientHeight;
    // The observer's first call repeats the size already set: on a software rasteriser a
    // frame is expensive (hundreds of ms for a long run), so draw only when it changed.
    if (!w || !h || (w === this.width && h === this.height)) return;
    this.width = w;
    this.height = h;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    for (const m of this.lineMaterials) m.resolution.set(w, h);
    this.render();
  }

  render() {
    if (!this.renderer || this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      const started = performance.now();
      this.applyScale();
      this.renderer.render(this.scene, this.camera);
      this.rendered = (this.rendered || 0) + 1;
      if (this.rendered === 1) this.firstFrameMs = performance.now() - started;
    });
  }
}
