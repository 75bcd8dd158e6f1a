// drnsim replay viewer (docs/viewer.md). Reads window.DRNSIM_MANIFEST (data/manifest.js) and
// the run's typed arrays, each a base64 string in its own data/NAME.js (scripts load from
// file://, fetch() does not), decodes each once into a Float32Array / Uint8Array, checks its
// length and FNV-1a checksum against the manifest, and draws the building, the UAVs, their
// trajectories and radar beams, the targets and a belief map on the floor.
//
// Frames: the simulator is z up (x east, y north); three.js is y up. A simulator point
// (x, y, z) is drawn at (x, z, −y), the same mapping drnsim uses for building.glb.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const $ = (id) => document.getElementById(id);
const W = (x, y, z) => new THREE.Vector3(x, z, -y);

// Floor-map palette (sRGB): free, occupied, unknown. Shared with the test hook.
const PALETTE = [
  [60, 184, 120],
  [210, 40, 60],
  [128, 128, 138],
];
const UAV_COLOURS = [
  0x3d7fff, 0xffb020, 0x20d0d0, 0xff60c0, 0xa0e040, 0xb080ff, 0xff7040, 0xf0f0f0,
];
const GRID_STEPS_PER_S = 4;  // playback speed 1x in grid mode

function fail(message) {
  const box = $('error');
  box.textContent = 'drnsim view: error: ' + message;
  window.drnsimError = message;
  document.body.dataset.error = '1';
}

function loadScript(src) {
  return new Promise((resolve, reject) => {
    const s = document.createElement('script');
    s.src = src;
    s.onload = () => resolve();
    s.onerror = () => reject(new Error(`${src}: missing or unreadable (expected the data file ` +
                                       `drnsim view wrote; run drnsim view again)`));
    document.head.appendChild(s);
  });
}

function base64ToBytes(b64) {
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(b64);
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}

function fnv1a(bytes) {
  let h = 0x811c9dc5;
  for (let i = 0; i < bytes.length; ++i) {
    h ^= bytes[i];
    h = Math.imul(h, 0x01000193);
  }
  return h >>> 0;
}

function decode(name, spec) {
  const store = window.DRNSIM_DATA || {};
  const b64 = store[name];
  if (typeof b64 !== 'string') throw new Error(`${spec.script}: holds no array '${name}'`);
  let bytes;
  try {
    bytes = base64ToBytes(b64);
  } catch (e) {
    throw new Error(`${spec.script}: not base64 (${e.message}): corrupt file`);
  }
  delete store[name];
  if (bytes.length !== spec.bytes)
    throw new Error(`${spec.script}: got ${bytes.length} bytes, expected ${spec.bytes} ` +
                    `(manifest.json): corrupt file`);
  if (fnv1a(bytes) !== spec.fnv1a)
    throw new Error(`${spec.script}: checksum ${fnv1a(bytes)}, expected ${spec.fnv1a} ` +
                    `(manifest.json): corrupt file`);
  const count = spec.shape.reduce((a, b) => a * b, 1);
  if (spec.dtype === 'float32') {
    if (count * 4 !== bytes.length)
      throw new Error(`${spec.script}: ${bytes.length} bytes for shape [${spec.shape}]`);
    return new Float32Array(bytes.buffer, bytes.byteOffset, count);
  }
  if (spec.dtype === 'uint8' && count !== bytes.length)
    throw new Error(`${spec.script}: ${bytes.length} bytes for shape [${spec.shape}]`);
  return bytes;
}

// Largest i with a[i] <= t (0 if t < a[0]).
function lowerIndex(a, t) {
  let lo = 0, hi = a.length - 1;
  if (t <= a[0]) return 0;
  if (t >= a[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (a[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

function lerpAngleDeg(a, b, f) {
  let d = ((b - a) % 360 + 540) % 360 - 180;
  return a + d * f;
}

function drawChart(canvas, opts) {
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height;
  const L = 70, R = 14, T = 14, B = 44;
  ctx.clearRect(0, 0, w, h);
  ctx.fillStyle = '#15181c';
  ctx.fillRect(0, 0, w, h);
  const [x0, x1] = opts.x, [y0, y1] = opts.y;
  const px = (x) => L + (x - x0) / (x1 - x0 || 1) * (w - L - R);
  const py = (y) => h - B - (y - y0) / (y1 - y0 || 1) * (h - T - B);
  ctx.strokeStyle = '#555';
  ctx.lineWidth = 1;
  ctx.strokeRect(L, T, w - L - R, h - T - B);
  ctx.fillStyle = '#bbb';
  ctx.font = '20px system-ui, sans-serif';
  ctx.textAlign = 'right';
  for (const y of [y0, (y0 + y1) / 2, y1]) ctx.fillText(+y.toPrecision(3) + '', L - 6, py(y) + 7);
  ctx.textAlign = 'center';
  for (const x of [x0, Math.round((x0 + x1) / 2), x1]) ctx.fillText(x + '', px(x), h - B + 24);
  ctx.fillText(opts.xlabel, (L + w - R) / 2, h - 4);
  for (const band of opts.bands || []) {
    ctx.fillStyle = band.colour;
    ctx.beginPath();
    band.x.forEach((x, i) => (i ? ctx.lineTo(px(x), py(band.hi[i])) : ctx.moveTo(px(x), py(band.hi[i]))));
    for (let i = band.x.length - 1; i >= 0; --i) ctx.lineTo(px(band.x[i]), py(band.lo[i]));
    ctx.closePath();
    ctx.fill();
  }
  for (const s of opts.series) {
    ctx.strokeStyle = s.colour;
    ctx.lineWidth = 2.5;
    ctx.setLineDash(s.dash ? [8, 6] : []);
    ctx.beginPath();
    s.x.forEach((x, i) => (i ? ctx.lineTo(px(x), py(s.y[i])) : ctx.moveTo(px(x), py(s.y[i]))));
    ctx.stroke();
  }
  ctx.setLineDash([]);
  if (opts.marker !== undefined) {
    ctx.strokeStyle = '#fff';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(px(opts.marker), T);
    ctx.lineTo(px(opts.marker), h - B);
    ctx.stroke();
  }
}

class Viewer {
  constructor(man, arr) {
    this.man = man;
    this.arr = arr;
    this.M = man.uavs;
    this.K = man.steps;
    this.S = arr.times.length;
    this.B = man.radar.num_beams;
    this.flight = man.mode === 'flight';
    this.t = 0;
    this.playing = false;
    this.mapIndex = -1;
    this.lastScanKey = '';
  }

  // Pose of UAV i at time t: x, y, z (m), yaw (deg), interpolated between samples.
  pose(i, t) {
    const { times, poses } = this.arr;
    const s = lowerIndex(times, t);
    const o = (i * this.S + s) * 4;
    if (s + 1 >= this.S || t <= times[s]) return [poses[o], poses[o + 1], poses[o + 2], poses[o + 3]];
    const f = (t - times[s]) / (times[s + 1] - times[s]);
    const q = o + 4;
    return [poses[o] + (poses[q] - poses[o]) * f, poses[o + 1] + (poses[q + 1] - poses[o + 1]) * f,
            poses[o + 2] + (poses[q + 2] - poses[o + 2]) * f, lerpAngleDeg(poses[o + 3], poses[q + 3], f)];
  }

  // The last step that has ended at time t (0 before the first).
  stepAt(t) {
    return lowerIndex(this.arr.step_times, t + 1e-6);
  }

  build() {
    const man = this.man;
    const host = $('view');
    let renderer;
    try {
      renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    } catch (e) {
      throw new Error('WebGL is not available in this browser (' + e.message + ')');
    }
    this.renderer = renderer;
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(host.clientWidth, host.clientHeight);
    renderer.setClearColor(0x1d2126);
    host.appendChild(renderer.domElement);
    const scene = (this.scene = new THREE.Scene());
    scene.add(new THREE.HemisphereLight(0xffffff, 0x445566, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(20, 40, 10);
    scene.add(sun);

    const bmin = man.bounds_m.min, bmax = man.bounds_m.max;
    const g = man.grid;
    const cx = (bmin[0] + bmax[0]) / 2, cy = (bmin[1] + bmax[1]) / 2;
    const span = Math.max(bmax[0] - bmin[0], bmax[1] - bmin[1], g.width * g.cell_m, g.height * g.cell_m);
    this.floorZ = bmin[2];
    const camera = (this.camera = new THREE.PerspectiveCamera(45, host.clientWidth / host.clientHeight, 0.05, span * 20));
    camera.position.copy(W(cx, cy - span * 0.75, span * 1.2));
    const controls = (this.controls = new OrbitControls(camera, renderer.domElement));
    controls.target.copy(W(cx, cy, 0));
    controls.update();
    controls.addEventListener('change', () => this.render());
    window.addEventListener('resize', () => {
      camera.aspect = host.clientWidth / host.clientHeight;
      camera.updateProjectionMatrix();
      renderer.setSize(host.clientWidth, host.clientHeight);
      this.render();
    });

    this.buildOverlay();
    this.buildUavs();
    this.buildTargets();
    this.buildPanels();
  }

  loadBuilding() {
    const bytes = this.arr.building;
    const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
    return new Promise((resolve, reject) => {
      new GLTFLoader().parse(buffer, '', (gltf) => {
        gltf.scene.traverse((o) => {
          if (o.isMesh) {
            o.material.side = THREE.DoubleSide;
            o.material.transparent = true;
            o.material.opacity = 0.55;
            o.material.depthWrite = false;
          }
        });
        this.building = gltf.scene;
        this.scene.add(gltf.scene);
        resolve();
      }, (e) => reject(new Error('building.glb (data/building.js): ' + (e.message || e))));
    });
  }

  buildOverlay() {
    const g = this.man.grid;
    const w = g.width, h = g.height;
    this.overlayPixels = new Uint8Array(w * h * 4);
    const tex = (this.overlayTexture = new THREE.DataTexture(this.overlayPixels, w, h, THREE.RGBAFormat));
    tex.magFilter = THREE.NearestFilter;
    tex.minFilter = THREE.NearestFilter;
    tex.generateMipmaps = false;
    tex.colorSpace = THREE.SRGBColorSpace;
    tex.needsUpdate = true;
    const geo = new THREE.PlaneGeometry(w * g.cell_m, h * g.cell_m);
    geo.rotateX(-Math.PI / 2);  // local +y → three −z = simulator +y; uv v = 0 at y = origin
    const mat = new THREE.MeshBasicMaterial({ map: tex, transparent: true, opacity: 0.85,
                                              depthWrite: false, toneMapped: false,
                                              polygonOffset: true, polygonOffsetFactor: -2 });
    const mesh = (this.overlay = new THREE.Mesh(geo, mat));
    mesh.position.copy(W(g.origin_m[0] + w * g.cell_m / 2, g.origin_m[1] + h * g.cell_m / 2, this.floorZ + 0.03));
    mesh.renderOrder = 1;
    this.scene.add(mesh);
  }

  // Map m of the manifest onto the floor (−1: none).
  setMap(m) {
    this.mapIndex = m;
    this.overlay.visible = m >= 0;
    if (m >= 0) {
      const g = this.man.grid;
      const n = g.width * g.height;
      const values = this.arr.maps.subarray(m * n, (m + 1) * n);
      const thr = this.man.map_classes;
      for (let c = 0; c < n; ++c) {
        const p = (255 - values[c]) / 255;
        const cls = p > thr.occupied_thresh ? 1 : p < thr.free_thresh ? 0 : 2;
        const col = PALETTE[cls];
        this.overlayPixels[4 * c] = col[0];
        this.overlayPixels[4 * c + 1] = col[1];
        this.overlayPixels[4 * c + 2] = col[2];
        this.overlayPixels[4 * c + 3] = 255;
      }
      this.overlayTexture.needsUpdate = true;
    }
    $('map').value = String(m);
    this.render();
  }

  buildUavs() {
    // Markers at least 1/150 of the building's size, so that a big building's UAVs show.
    const b = this.man.bounds_m;
    const r = Math.max(this.man.uav_radius_m, Math.max(b.max[0] - b.min[0], b.max[1] - b.min[1]) / 150);
    const altitude = this.man.grid.altitude_m;
    this.uavs = [];
    this.trails = [];
    const beamPos = new Float32Array(this.M * this.B * 2 * 3);
    const beamCol = new Float32Array(this.M * this.B * 2 * 3);
    const hitPos = new Float32Array(this.M * this.B * 3);
    const hitCol = new Float32Array(this.M * this.B * 3);
    for (let i = 0; i < this.M; ++i) {
      const colour = new THREE.Color(UAV_COLOURS[i % UAV_COLOURS.length]);
      const group = new THREE.Group();
      const body = new THREE.Mesh(new THREE.SphereGeometry(r, 20, 14),
                                  new THREE.MeshStandardMaterial({ color: colour, roughness: 0.5 }));
      const nose = new THREE.Mesh(new THREE.ConeGeometry(r * 0.5, r * 1.2, 12),
                                  new THREE.MeshStandardMaterial({ color: 0xffffff }));
      nose.geometry.rotateZ(-Math.PI / 2);
      nose.position.x = r * 1.4;
      group.add(body, nose);
      this.scene.add(group);
      this.uavs.push(group);
      // Trajectory: the whole path faint, the part flown so far bright.
      const pts = new Float32Array(this.S * 3);
      const poses = this.arr.poses;
      for (let s = 0; s < this.S; ++s) {
        const o = (i * this.S + s) * 4;
        const v = W(poses[o], poses[o + 1], (this.flight ? poses[o + 2] : altitude) - 0.05);
        pts.set([v.x, v.y, v.z], s * 3);
      }
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(pts, 3));
      const full = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.25 }));
      const done = new THREE.Line(geo.clone(), new THREE.LineBasicMaterial({ color: colour }));
      this.scene.add(full, done);
      this.trails.push({ full, done });
      for (let b = 0; b < this.B; ++b) {
        hitCol.set([colour.r, colour.g, colour.b], (i * this.B + b) * 3);
      }
      const chip = document.createElement('span');
      chip.style.background = '#' + colour.getHexString();
      chip.textContent = 'UAV ' + i;
      $('uavs').appendChild(chip);
    }
    const beamGeo = new THREE.BufferGeometry();
    beamGeo.setAttribute('position', new THREE.BufferAttribute(beamPos, 3));
    beamGeo.setAttribute('color', new THREE.BufferAttribute(beamCol, 3));
    this.beams = new THREE.LineSegments(beamGeo, new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.8 }));
    this.beams.frustumCulled = false;
    const hitGeo = new THREE.BufferGeometry();
    hitGeo.setAttribute('position', new THREE.BufferAttribute(hitPos, 3));
    hitGeo.setAttribute('color', new THREE.BufferAttribute(hitCol, 3));
    this.hits = new THREE.Points(hitGeo, new THREE.PointsMaterial({ size: 0.12, vertexColors: true }));
    this.hits.frustumCulled = false;
    this.scene.add(this.beams, this.hits);
    this.beamsOn = !!this.arr.scans;
    if (!this.arr.scans) $('beams').disabled = true;
  }

  buildTargets() {
    this.targets = [];
    const list = $('targets');
    for (const t of this.man.targets) {
      const mesh = new THREE.Mesh(new THREE.OctahedronGeometry(0.3),
                                  new THREE.MeshStandardMaterial({ color: 0xe03030, emissive: 0x401010 }));
      mesh.position.copy(W(t.position_m[0], t.position_m[1], t.position_m[2]));
      const pole = new THREE.Mesh(new THREE.CylinderGeometry(0.03, 0.03, Math.max(t.position_m[2] - this.floorZ, 0.01)),
                                  new THREE.MeshBasicMaterial({ color: 0xaaaaaa }));
      pole.position.copy(W(t.position_m[0], t.position_m[1], (t.position_m[2] + this.floorZ) / 2));
      this.scene.add(mesh, pole);
      const li = document.createElement('li');
      list.appendChild(li);
      this.targets.push({ spec: t, mesh, li });
    }
  }

  buildPanels() {
    const man = this.man;
    $('meta').textContent = `${man.scene_name}, ${man.mode} mode, ${man.uavs} UAVs, ${man.cooperation}, ` +
      `run ${man.run}, episode ${man.episode} of ${man.episodes}, ${man.steps} steps` +
      (man.khat > 0 ? `, success at step ${man.khat}` : ', no success in this episode');
    $('notes').textContent = (man.notes || []).join('\n');
    const select = $('map');
    for (const m of man.maps) {
      const o = document.createElement('option');
      o.value = String(m.index);
      o.textContent = `${m.label} (${m.file})`;
      select.appendChild(o);
    }
    select.addEventListener('change', () => this.setMap(Number(select.value)));
    $('beams').addEventListener('change', (e) => { this.beamsOn = e.target.checked; this.update(); });
    $('trails').addEventListener('change', () => this.update());
    $('building').addEventListener('change', (e) => { if (this.building) this.building.visible = e.target.checked; this.render(); });
    const slider = $('slider');
    const tEnd = this.arr.times[this.S - 1];
    slider.min = '0';
    slider.max = String(this.flight ? tEnd : this.K);
    slider.step = this.flight ? 'any' : '1';
    slider.value = '0';
    slider.addEventListener('input', () => { this.playing = false; $('play').textContent = 'play'; this.setTime(Number(slider.value)); });
    $('play').addEventListener('click', () => this.togglePlay());
    this.drawCharts();
  }

  drawCharts() {
    const sr = this.man.sr;
    const n = sr.episode.length;
    drawChart($('sr'), {
      x: [1, Math.max(n, 2)], y: [0, 1], xlabel: 'episode',
      bands: [{ x: sr.episode, lo: sr.lo.map((v) => Math.max(0, v)), hi: sr.hi.map((v) => Math.min(1, v)), colour: 'rgba(90,150,255,0.25)' }],
      series: [{ x: sr.episode, y: sr.cumulative, colour: '#5a96ff' }],
      marker: this.man.episode,
    });
    const eps = Object.keys(this.man.is);
    const colours = ['#f0a030', '#40c0a0', '#e060a0', '#a0a0ff', '#c0e050'];
    let ymin = Infinity, ymax = -Infinity;
    const series = [];
    eps.forEach((e, k) => {
      const c = this.man.is[e];
      for (const v of c.mean_uav.concat(c.team)) { ymin = Math.min(ymin, v); ymax = Math.max(ymax, v); }
      series.push({ x: c.step, y: c.mean_uav, colour: colours[k % colours.length] });
      series.push({ x: c.step, y: c.team, colour: colours[k % colours.length], dash: true });
    });
    if (!isFinite(ymin)) { ymin = 0; ymax = 1; }
    const shown = this.man.is[String(this.man.episode)] ? this.step : undefined;
    drawChart($('is'), { x: [1, Math.max(this.K, 2)], y: [Math.min(0, ymin), ymax], xlabel: 'step (episodes ' + eps.join(', ') + ')', series, marker: shown });
  }

  togglePlay() {
    this.playing = !this.playing;
    $('play').textContent = this.playing ? 'pause' : 'play';
    const tEnd = this.flight ? this.arr.times[this.S - 1] : this.K;
    if (this.playing && this.t >= tEnd) this.t = 0;
    let last = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      const dt = (now - last) / 1000;
      last = now;
      const speed = Number($('speed').value);
      this.setTime(Math.min(tEnd, this.t + dt * speed * (this.flight ? 1 : GRID_STEPS_PER_S)), true);
      if (this.t >= tEnd) { this.playing = false; $('play').textContent = 'play'; return; }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  setTime(t, fromPlay = false) {
    this.t = t;
    if (fromPlay) $('slider').value = String(this.flight ? t : Math.floor(t));
    this.update();
  }

  update() {
    const t = this.t;
    const altitude = this.man.grid.altitude_m;
    const step = (this.step = this.stepAt(this.flight ? t : Math.floor(t + 1e-9)));
    for (let i = 0; i < this.M; ++i) {
      const p = this.pose(i, t);
      this.uavs[i].position.copy(W(p[0], p[1], this.flight ? p[2] : altitude));
      this.uavs[i].rotation.y = p[3] * Math.PI / 180;
      const sample = lowerIndex(this.arr.times, t);
      const showTrails = $('trails').checked;
      this.trails[i].full.visible = showTrails;
      this.trails[i].done.visible = showTrails;
      this.trails[i].done.geometry.setDrawRange(0, sample + 1);
    }
    this.updateBeams(step);
    for (const tg of this.targets) {
      const f = tg.spec.found_step;
      const found = f !== null && step >= f;
      tg.mesh.material.color.set(found ? 0x30d050 : 0xe03030);
      tg.li.className = found ? 'found' : '';
      tg.li.textContent = `${tg.spec.name} at cell (${tg.spec.cell[0]}, ${tg.spec.cell[1]}): ` +
        (f === null ? 'not found in this episode' : `found at step ${f}` + (found ? ' ✓' : ''));
    }
    const tEnd = this.flight ? this.arr.times[this.S - 1] : this.K;
    $('time').textContent = this.flight ? `t ${t.toFixed(2)} / ${tEnd.toFixed(2)} s, step ${step} / ${this.K}`
                                        : `step ${step} / ${this.K}`;
    this.drawCharts();
    this.render();
  }

  // Beams of the scan that ended step k (none at k = 0), from the scan's pose.
  updateBeams(k) {
    const on = this.beamsOn && this.arr.scans && k >= 1;
    this.beams.visible = on;
    this.hits.visible = on;
    if (!on) return;
    const key = `${k}`;
    if (key === this.lastScanKey) return;
    this.lastScanKey = key;
    const az = this.man.radar.beam_azimuth_deg;
    const rmax = this.man.radar.max_range_m;
    const altitude = this.man.grid.altitude_m;
    const pos = this.beams.geometry.attributes.position.array;
    const col = this.beams.geometry.attributes.color.array;
    const hit = this.hits.geometry.attributes.position.array;
    const ts = this.arr.step_times[k];
    for (let i = 0; i < this.M; ++i) {
      const p = this.pose(i, ts);
      const z = this.flight ? p[2] : altitude;
      const colour = new THREE.Color(UAV_COLOURS[i % UAV_COLOURS.length]);
      for (let b = 0; b < this.B; ++b) {
        const r = this.arr.scans[(i * this.K + (k - 1)) * this.B + b];
        const a = (p[3] + az[b]) * Math.PI / 180;
        const len = r >= 0 ? r : rmax;
        const o = W(p[0], p[1], z), e = W(p[0] + len * Math.cos(a), p[1] + len * Math.sin(a), z);
        const j = (i * this.B + b) * 6;
        pos.set([o.x, o.y, o.z, e.x, e.y, e.z], j);
        const c = r >= 0 ? [colour.r, colour.g, colour.b] : [0.28, 0.3, 0.33];
        col.set([c[0] * 0.5, c[1] * 0.5, c[2] * 0.5, c[0], c[1], c[2]], j);
        const h = r >= 0 ? e : o;
        hit.set([h.x, h.y, h.z], (i * this.B + b) * 3);
      }
    }
    this.beams.geometry.attributes.position.needsUpdate = true;
    this.beams.geometry.attributes.color.needsUpdate = true;
    this.hits.geometry.attributes.position.needsUpdate = true;
  }

  render() {
    if (this.renderer) this.renderer.render(this.scene, this.camera);
  }

  // Test hooks (tests/viewer/page_test.mjs).
  hooks() {
    const v = this;
    return {
      state: () => ({ t: v.t, step: v.step, mapIndex: v.mapIndex, mode: v.man.mode }),
      markerWorldPositions: () => v.uavs.map((g) => [g.position.x, -g.position.z, g.position.y]),
      markerScreenPositions: () => {
        const rect = v.renderer.domElement.getBoundingClientRect();
        v.camera.updateMatrixWorld();
        return v.uavs.map((g) => {
          const p = g.position.clone().project(v.camera);
          return [rect.left + (p.x + 1) / 2 * rect.width, rect.top + (1 - p.y) / 2 * rect.height];
        });
      },
      // Renders the floor overlay alone, top-down, `scale` pixels per cell, and classifies the
      // pixel at each cell's centre by the nearest palette colour: classes[x + y·width] with
      // 0 free, 1 occupied, 2 unknown, −1 none (row 0 at the grid's bottom, as in the PGM's
      // last line).
      overlayTopDown: (m, scale = 4) => {
        v.setMap(m);
        const g = v.man.grid;
        const w = g.width * scale, h = g.height * scale;
        const rt = new THREE.WebGLRenderTarget(w, h);
        rt.texture.colorSpace = THREE.SRGBColorSpace;
        const x0 = g.origin_m[0], y0 = g.origin_m[1];
        const x1 = x0 + g.width * g.cell_m, y1 = y0 + g.height * g.cell_m;
        const cam = new THREE.OrthographicCamera(x0, x1, y1, y0, 0.01, 1000);
        cam.position.set(0, v.floorZ + 100, 0);
        cam.up.set(0, 0, -1);
        cam.lookAt(0, v.floorZ, 0);
        const scene = new THREE.Scene();
        const mesh = new THREE.Mesh(v.overlay.geometry, v.overlay.material.clone());
        mesh.material.opacity = 1;
        mesh.material.transparent = false;
        mesh.position.copy(v.overlay.position);
        scene.add(mesh);
        // The camera's x axis is simulator x, its up is simulator y: shift the frustum so that
        // view x ∈ [x0, x1] and view y ∈ [y0, y1] in simulator metres.
        v.renderer.setRenderTarget(rt);
        v.renderer.setClearColor(0x000000);
        v.renderer.render(scene, cam);
        const px = new Uint8Array(w * h * 4);
        v.renderer.readRenderTargetPixels(rt, 0, 0, w, h, px);
        v.renderer.setRenderTarget(null);
        v.renderer.setClearColor(0x1d2126);
        rt.dispose();
        mesh.material.dispose();
        const classes = new Array(g.width * g.height);
        for (let y = 0; y < g.height; ++y)
          for (let x = 0; x < g.width; ++x) {
            const o = ((y * scale + (scale >> 1)) * w + x * scale + (scale >> 1)) * 4;
            let best = -1, bestD = 60 * 60;
            PALETTE.forEach((c, k) => {
              const d = (px[o] - c[0]) ** 2 + (px[o + 1] - c[1]) ** 2 + (px[o + 2] - c[2]) ** 2;
              if (d < bestD) { bestD = d; best = k; }
            });
            classes[x + y * g.width] = best;
          }
        v.render();
        return { width: g.width, height: g.height, classes };
      },
    };
  }
}

async function main() {
  const man = window.DRNSIM_MANIFEST;
  if (!man) throw new Error('data/manifest.js: missing or unreadable (expected the manifest drnsim view writes)');
  if (man.error) {
    fail(man.error);
    return;
  }
  if (man.format !== 'drnsim-view 1')
    throw new Error(`data/manifest.js: format '${man.format}', expected 'drnsim-view 1'`);
  const names = Object.keys(man.arrays);
  for (const need of ['times', 'step_times', 'poses', 'maps', 'building'])
    if (!man.arrays[need]) throw new Error(`manifest.json: no array '${need}'`);
  const timings = (window.drnsimTimings = { start: performance.now() });
  await Promise.all(names.map((n) => loadScript(man.arrays[n].script)));
  timings.loaded = performance.now();
  const arr = {};
  for (const n of names) arr[n] = decode(n, man.arrays[n]);
  timings.decoded = performance.now();
  const viewer = new Viewer(man, arr);
  viewer.build();
  await viewer.loadBuilding();
  timings.built = performance.now();
  window.drnsimTest = viewer.hooks();
  const team = man.maps.findIndex((m) => m.name === 'belief_team');
  viewer.setMap(team);
  viewer.setTime(0);
  timings.rendered = performance.now();
  requestAnimationFrame(() => {
    // Reading one pixel back waits for the GPU to finish the first frame (WebGL calls are
    // queued; shader compilation in the GPU process is not seen by JavaScript otherwise).
    const gl = viewer.renderer.getContext();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    window.drnsimReadyMs = timings.ready = performance.now();
    window.drnsimReady = true;
    document.body.dataset.ready = '1';
  });
}

main().catch((e) => fail(e.message || String(e)));
