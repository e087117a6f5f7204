// Replay in 3D: the real episode of an individual, drawn with three.js from the replay JSON's
// geometry (MuJoCo conventions: z up, sizes are half-sizes/radii, capsules and cylinders along
// their local z, quaternions w x y z), with the SENSE and MOVE traces beside it.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { api, paths, url } from './api.js';
import { h, fmt, link, notify } from './util.js';
import { TraceChart } from './chart.js';

const quat = (q) => new THREE.Quaternion(q[1], q[2], q[3], q[0]);

function checkerTexture(rgba) {
  const c = document.createElement('canvas');
  c.width = c.height = 128;
  const g = c.getContext('2d');
  const base = new THREE.Color(rgba[0], rgba[1], rgba[2]);
  const light = base.clone().lerp(new THREE.Color(1, 1, 1), 0.35);
  const dark = base.clone().multiplyScalar(0.8);
  g.fillStyle = `#${light.getHexString()}`;
  g.fillRect(0, 0, 128, 128);
  g.fillStyle = `#${dark.getHexString()}`;
  g.fillRect(0, 0, 64, 64);
  g.fillRect(64, 64, 64, 64);
  const t = new THREE.CanvasTexture(c);
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  t.colorSpace = THREE.SRGBColorSpace;
  t.anisotropy = 4;
  return t;
}

function geomObject(g, meshes) {
  const s = g.size;
  let geo;
  const rgba = g.rgba || [0.6, 0.6, 0.6, 1];
  const color = new THREE.Color(rgba[0], rgba[1], rgba[2]);
  let material = new THREE.MeshStandardMaterial({
    color,
    roughness: 0.65,
    metalness: 0.05,
    transparent: rgba[3] < 1,
    opacity: rgba[3],
  });
  switch (g.type) {
    case 'plane': {
      const w = s[0] > 0 ? 2 * s[0] : 200;
      const d = s[1] > 0 ? 2 * s[1] : 200;
      geo = new THREE.PlaneGeometry(w, d);
      const tex = checkerTexture(rgba);
      const cell = 0.25; // m per checker square
      tex.repeat.set(w / (2 * cell), d / (2 * cell));
      material = new THREE.MeshStandardMaterial({ map: tex, roughness: 0.95, metalness: 0 });
      break;
    }
    case 'sphere':
      geo = new THREE.SphereGeometry(s[0], 24, 16);
      break;
    case 'ellipsoid':
      geo = new THREE.SphereGeometry(1, 24, 16);
      geo.scale(s[0], s[1], s[2]);
      break;
    case 'capsule':
      geo = new THREE.CapsuleGeometry(s[0], 2 * s[1], 8, 16);
      geo.rotateX(Math.PI / 2);
      break;
    case 'cylinder':
      geo = new THREE.CylinderGeometry(s[0], s[0], 2 * s[1], 24);
      geo.rotateX(Math.PI / 2);
      break;
    case 'box':
      geo = new THREE.BoxGeometry(2 * s[0], 2 * s[1], 2 * s[2]);
      break;
    case 'mesh': {
      const m = meshes[g.mesh];
      if (!m) return null;
      geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
      geo.setIndex(m.faces);
      geo = geo.toNonIndexed();
      geo.computeVertexNormals();
      material.flatShading = true;
      break;
    }
    default:
      return null;
  }
  const obj = new THREE.Mesh(geo, material);
  obj.position.set(...g.pos);
  obj.quaternion.copy(quat(g.quat));
  obj.castShadow = g.type !== 'plane';
  obj.receiveShadow = true;
  obj.userData.type = g.type;
  return obj;
}

export class ReplayScene {
  constructor(container, replay) {
    this.replay = replay;
    this.container = container;
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    renderer.shadowMap.enabled = true;
    renderer.shadowMap.type = THREE.PCFSoftShadowMap;
    renderer.outputColorSpace = THREE.SRGBColorSpace;
    container.append(renderer.domElement);
    renderer.domElement.id = 'replay-canvas';
    this.renderer = renderer;

    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xdfe7ef);
    scene.fog = new THREE.Fog(0xdfe7ef, 8, 40);
    this.scene = scene;
    scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.4));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.castShadow = true;
    sun.shadow.mapSize.set(1024, 1024);
    const sc = sun.shadow.camera;
    sc.left = sc.bottom = -3;
    sc.right = sc.top = 3;
    sc.near = 0.1;
    sc.far = 30;
    scene.add(sun, sun.target);
    this.sun = sun;

    const geo = replay.geometry;
    this.bodies = geo.bodies.map(() => new THREE.Group());
    for (const b of this.bodies) scene.add(b);
    let hasPlane = false;
    const types = {};
    for (const g of geo.geoms) {
      if (g.rgba && g.rgba[3] === 0) continue;
      const obj = geomObject(g, geo.meshes || []);
      if (!obj) continue;
      if (g.type === 'plane') hasPlane = true;
      (g.body >= 0 ? this.bodies[g.body] : scene).add(obj);
      types[g.type] = (types[g.type] || 0) + 1;
    }
    container.dataset.types = JSON.stringify(types);
    if (!hasPlane) {
      const floor = geomObject(
        { type: 'plane', size: [0, 0, 1], pos: [0, 0, 0], quat: [1, 0, 0, 0], rgba: [0.55, 0.6, 0.65, 1] },
        [],
      );
      scene.add(floor);
    }

    // the torso's path over the whole episode, on the ground
    const f = replay.frames;
    const torso = replay.torso ?? 0;
    const pts = f.pos.map((p) => new THREE.Vector3(p[torso][0], p[torso][1], 0.003));
    if (pts.length > 1) {
      const line = new THREE.Line(
        new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineBasicMaterial({ color: 0xd97706 }),
      );
      scene.add(line);
    }

    // size of the robot, for the camera distance
    this.setFrame(0);
    const box = new THREE.Box3();
    for (const b of this.bodies) box.expandByObject(b);
    const size = box.isEmpty() ? 1 : Math.max(0.2, box.getSize(new THREE.Vector3()).length());
    this.size = size;

    const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 200);
    camera.up.set(0, 0, 1);
    const start = this.torsoPosition(0);
    camera.position.set(start.x + 1.1 * size, start.y - 1.5 * size, start.z + 0.75 * size);
    this.camera = camera;
    const controls = new OrbitControls(camera, renderer.domElement);
    controls.target.copy(start);
    controls.update();
    this.controls = controls;
    this.follow = true;
    this.lastTarget = start.clone();

    this.ro = new ResizeObserver(() => this.resize());
    this.ro.observe(container);
    this.resize();
    this.render();
  }

  torsoPosition(i) {
    const p = this.replay.frames.pos[i][this.replay.torso ?? 0];
    return new THREE.Vector3(p[0], p[1], p[2]);
  }

  resize() {
    const w = Math.max(200, this.container.clientWidth);
    const hgt = Math.max(200, this.container.clientHeight);
    this.renderer.setSize(w, hgt, true);
    this.camera.aspect = w / hgt;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  setFrame(i) {
    const f = this.replay.frames;
    i = Math.max(0, Math.min(f.t.length - 1, i));
    this.frame = i;
    const pos = f.pos[i];
    const q = f.quat[i];
    this.bodies.forEach((b, k) => {
      b.position.set(pos[k][0], pos[k][1], pos[k][2]);
      b.quaternion.copy(quat(q[k]));
    });
    if (this.camera && this.follow) {
      const t = this.torsoPosition(i);
      const d = t.clone().sub(this.lastTarget);
      this.camera.position.add(d);
      this.controls.target.add(d);
      this.lastTarget.copy(t);
      this.controls.update();
    }
    if (this.sun) {
      const t = this.torsoPosition(i);
      this.sun.position.set(t.x + 3, t.y - 2, t.z + 6);
      this.sun.target.position.copy(t);
    }
  }

  render() {
    if (this.renderer) this.renderer.render(this.scene, this.camera);
  }

  destroy() {
    this.ro.disconnect();
    this.controls.dispose();
    this.renderer.dispose();
    this.renderer.domElement.remove();
    this.renderer = null;
  }
}

export async function replayView(root, params, id, run, iid) {
  run = Number(run);
  const duration = params.get('duration') || undefined;
  const status = h('p', { class: 'note', id: 'replay-status' }, 'Running the episode on the server…');
  const stage = h('div', { class: 'stage', id: 'replay-stage' });
  root.append(
    h(
      'section',
      { class: 'card', id: 'replay-card' },
      h(
        'div',
        { class: 'title-row' },
        h(
          'h2',
          {},
          link(`#/experiment/${encodeURIComponent(id)}`, id),
          ` · run ${run} · `,
          link(`#/individual/${encodeURIComponent(id)}/${run}/${iid}`, `individual #${iid}`),
          ' · replay',
        ),
      ),
      status,
    ),
  );
  const replay = await api.get(paths.replay(id, run, iid), { duration, fps: params.get('fps') || undefined });
  const f = replay.frames;
  const n = f.t.length;
  const dt = n > 1 ? f.t[1] - f.t[0] : 1 / 30;
  const tEnd = n ? f.t[n - 1] : 0;

  const timeLabel = h('span', { class: 'mono time', id: 'replay-time' });
  const slider = h('input', {
    type: 'range',
    min: 0,
    max: Math.max(0, n - 1),
    value: 0,
    step: 1,
    id: 'replay-slider',
    class: 'grow',
  });
  const playBtn = h('button', { class: 'btn primary', id: 'replay-play', title: 'play / pause (space)' }, '▶ Play');
  const backBtn = h('button', { class: 'btn', id: 'replay-back', title: 'one frame back (←)' }, '‹ frame');
  const stepBtn = h('button', { class: 'btn', id: 'replay-step', title: 'one frame on (→)' }, 'frame ›');
  const speed = h(
    'select',
    { id: 'replay-speed', title: 'speed' },
    [0.1, 0.25, 0.5, 1, 2, 4].map((s) => h('option', { value: s, selected: s === 1 }, `${s}×`)),
  );
  const follow = h('input', { type: 'checkbox', checked: true, id: 'replay-follow' });
  const videoHref = url(paths.video(id, run, iid), { duration });
  const res = replay.result || {};
  const senseEl = h('div', { id: 'sense-chart' });
  const moveEl = h('div', { id: 'move-chart' });

  status.textContent = `${replay.robot}: ${n} frames over ${fmt(tEnd, 2)} s · fitness ${fmt(res.fitness, 4)} · distance ${fmt(res.distance, 3)} m · end: ${res.end_reason ?? '–'}`;
  const card = root.lastChild;
  // the server renders the video on request: fetch it, then save it, so that a failure shows
  const videoName = `${id}-run-${run}-${iid}.mp4`;
  const videoLink = h(
    'a',
    {
      class: 'btn',
      href: videoHref,
      download: videoName,
      id: 'video-link',
      title: 'the sigel render video of this episode',
    },
    '⤓ video.mp4',
  );
  videoLink.addEventListener('click', async (ev) => {
    ev.preventDefault();
    if (videoLink.dataset.busy) return;
    videoLink.dataset.busy = '1';
    videoLink.textContent = 'rendering…';
    try {
      const answer = await fetch(videoHref);
      if (!answer.ok) {
        const body = await answer.json().catch(() => ({}));
        throw new Error(body.error || `HTTP ${answer.status}`);
      }
      const blob = await answer.blob();
      const a = h('a', { href: URL.createObjectURL(blob), download: videoName });
      document.body.append(a);
      a.click();
      setTimeout(() => {
        URL.revokeObjectURL(a.href);
        a.remove();
      }, 1000);
    } catch (err) {
      notify(`video: ${err.message}`);
    } finally {
      delete videoLink.dataset.busy;
      videoLink.textContent = '⤓ video.mp4';
    }
  });
  card.querySelector('.title-row').append(h('div', { class: 'actions' }, videoLink));
  card.append(
    h(
      'div',
      { class: 'replay' },
      h(
        'div',
        { class: 'replay-main' },
        stage,
        h(
          'div',
          { class: 'transport' },
          backBtn,
          playBtn,
          stepBtn,
          slider,
          timeLabel,
          speed,
          h('label', { class: 'small' }, follow, ' follow torso'),
        ),
      ),
      h(
        'div',
        { class: 'replay-side' },
        h('h3', {}, 'SENSE (sensor readings)'),
        senseEl,
        h('h3', {}, 'MOVE (actuator commands)'),
        moveEl,
      ),
    ),
  );

  const scene = new ReplayScene(stage, replay);
  const tr = replay.trace || { t: [], sensors: [], controls: [] };
  const transpose = (rows) => (rows.length ? rows[0].map((_, j) => rows.map((r) => r[j])) : []);
  const sense = new TraceChart(senseEl, { height: 190 });
  const move = new TraceChart(moveEl, { height: 190 });
  const sCols = transpose(tr.sensors || []);
  const mCols = transpose(tr.controls || []);
  sense.set(
    tr.t,
    sCols,
    tr.sensor_names && tr.sensor_names.length === sCols.length ? tr.sensor_names : sCols.map((_, i) => `s${i}`),
  );
  move.set(
    tr.t,
    mCols,
    tr.actuator_names && tr.actuator_names.length === mCols.length ? tr.actuator_names : mCols.map((_, i) => `a${i}`),
  );

  let playing = false;
  let t = 0;
  let last = 0;
  let raf = 0;
  function show(i, fromSlider) {
    scene.setFrame(i);
    scene.render();
    t = f.t[scene.frame] ?? 0;
    if (!fromSlider) slider.value = scene.frame;
    timeLabel.textContent = `${t.toFixed(2)} / ${tEnd.toFixed(2)} s`;
    stage.dataset.frame = String(scene.frame);
    sense.setCursor(t);
    move.setCursor(t);
  }
  function frameAt(time) {
    let lo = 0;
    let hi = n - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (f.t[mid] <= time + 1e-9) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }
  function tick(now) {
    if (!playing) return;
    const el = (now - last) / 1000;
    last = now;
    t += el * Number(speed.value);
    if (t >= tEnd) {
      t = tEnd;
      setPlaying(false);
    }
    show(frameAt(t));
    raf = requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on;
    playBtn.textContent = on ? '⏸ Pause' : '▶ Play';
    if (on) {
      if (scene.frame >= n - 1) {
        show(0);
        t = 0;
      }
      last = performance.now();
      raf = requestAnimationFrame(tick);
    } else cancelAnimationFrame(raf);
  }
  playBtn.onclick = () => setPlaying(!playing);
  stepBtn.onclick = () => {
    setPlaying(false);
    show(scene.frame + 1);
  };
  backBtn.onclick = () => {
    setPlaying(false);
    show(scene.frame - 1);
  };
  slider.oninput = () => {
    setPlaying(false);
    show(Number(slider.value), true);
  };
  follow.onchange = () => {
    scene.follow = follow.checked;
    if (follow.checked) scene.lastTarget.copy(scene.controls.target);
  };
  scene.controls.addEventListener('change', () => {
    if (!playing) scene.render();
  });
  const keys = (ev) => {
    if (ev.target.tagName === 'INPUT' && ev.target.type !== 'range') return;
    if (ev.key === ' ') {
      ev.preventDefault();
      setPlaying(!playing);
    }
    if (ev.key === 'ArrowRight') {
      ev.preventDefault();
      stepBtn.onclick();
    }
    if (ev.key === 'ArrowLeft') {
      ev.preventDefault();
      backBtn.onclick();
    }
  };
  document.addEventListener('keydown', keys);
  show(0);
  stage.dataset.ready = '1';
  void dt;
  return () => {
    setPlaying(false);
    document.removeEventListener('keydown', keys);
    scene.destroy();
    sense.destroy();
    move.destroy();
  };
}
