// The 3D viewer of graspdb's HTML reports. The C++ side (report/src/html.cc)
// writes the page: this bundle, a stylesheet and the report as JSON in
// <script id="graspdb-data">. Everything here only draws what that JSON says;
// the frames and colours are decided in C++. World frame W, z up, metres.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { CSS2DRenderer, CSS2DObject } from 'three/examples/jsm/renderers/CSS2DRenderer.js';

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

const doc = JSON.parse(document.getElementById('graspdb-data').textContent);

// ---- decoding -------------------------------------------------------------
function decode(text, Type) {
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}
const floats = (t) => decode(t, Float32Array);
const bytes = (t) => decode(t, Uint8Array);
const uints = (t) => decode(t, Uint32Array);

function material(item, kind) {
  const opacity = item.opacity ?? 1;
  const common = { transparent: opacity < 1, opacity, depthWrite: opacity >= 1 };
  if (kind === 'line') return new THREE.LineBasicMaterial({ color: item.color ?? '#ffffff', vertexColors: !!item.c, ...common });
  return new THREE.MeshStandardMaterial({
    color: item.c ? '#ffffff' : (item.color ?? '#cccccc'), vertexColors: !!item.c, side: THREE.DoubleSide,
    roughness: 0.7, metalness: 0.0, ...common,
  });
}

function placed(object, item) {
  if (item.m) {
    object.matrixAutoUpdate = false;
    object.matrix.fromArray(item.m);
  }
  return object;
}

// Colour bytes are sRGB (as the legend's swatches); three.js wants vertex colours linear.
const srgbToLinear = new Float32Array(256).map((_, i) => {
  const c = i / 255;
  return c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4);
});

function colouredGeometry(item) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(floats(item.p), 3));
  if (item.c) {
    const raw = bytes(item.c);
    const linear = new Float32Array(raw.length);
    for (let i = 0; i < raw.length; ++i) linear[i] = srgbToLinear[raw[i]];
    g.setAttribute('color', new THREE.BufferAttribute(linear, 3));
  }
  return g;
}

// One report item (see report/include/graspdb/report/html_report.h) as a three.js object.
function build(item) {
  switch (item.t) {
    case 'points': {
      const m = new THREE.PointsMaterial({ size: item.size ?? 0.004, color: item.c ? '#ffffff' : item.color, vertexColors: !!item.c });
      return new THREE.Points(colouredGeometry(item), m);
    }
    case 'lines':
      return placed(new THREE.LineSegments(colouredGeometry(item), material(item, 'line')), item);
    case 'mesh': {
      const g = colouredGeometry(item);
      if (item.i) g.setIndex(new THREE.BufferAttribute(uints(item.i), 1));
      g.computeVertexNormals();
      return placed(new THREE.Mesh(g, material(item)), item);
    }
    case 'box': {
      const g = new THREE.BoxGeometry(item.size[0], item.size[1], item.size[2]);
      if (item.wire) return placed(new THREE.LineSegments(new THREE.EdgesGeometry(g), material(item, 'line')), item);
      return placed(new THREE.Mesh(g, material(item)), item);
    }
    case 'cylinder': {
      const g = new THREE.CylinderGeometry(item.r, item.r, item.h, 40, 1, !!item.open);
      g.rotateX(Math.PI / 2);  // three.js cylinders run along y; ours along z
      return placed(new THREE.Mesh(g, material(item)), item);
    }
    case 'sphere':
      return placed(new THREE.Mesh(new THREE.SphereGeometry(item.r, 32, 20), material(item)), item);
    case 'polygon': {
      const shape = new THREE.Shape(item.pts.map(([u, v]) => new THREE.Vector2(u, v)));
      return placed(new THREE.Mesh(new THREE.ShapeGeometry(shape), material(item)), item);
    }
    case 'axes':
      return placed(new THREE.AxesHelper(item.size ?? 0.05), item);
    case 'label': {
      const div = document.createElement('div');
      div.className = 'label';
      div.textContent = item.text;
      if (item.color) div.style.borderColor = item.color;
      const label = new CSS2DObject(div);
      label.position.fromArray(item.pos);
      return label;
    }
    default:
      throw new Error('graspdb report: unknown item type ' + item.t);
  }
}

// ---- page -------------------------------------------------------------------
const side = document.getElementById('side');
const main = document.getElementById('main');
const tablesPanel = document.getElementById('tables');

function element(tag, attrs = {}, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function renderTable(table) {
  const wrap = element('div', { class: 'table' });
  if (table.title) wrap.appendChild(element('h3', {}, table.title));
  const t = element('table');
  const head = element('tr');
  for (const c of table.columns) head.appendChild(element('th', {}, c));
  t.appendChild(head);
  for (const row of table.rows) {
    const tr = element('tr');
    for (const cell of row) tr.appendChild(element('td', {}, String(cell)));
    t.appendChild(tr);
  }
  wrap.appendChild(t);
  return wrap;
}

document.title = doc.title;
side.appendChild(element('h1', {}, doc.title));
if (doc.subtitle) side.appendChild(element('p', { class: 'subtitle' }, doc.subtitle));

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
const background = new THREE.Color('#1d2026');
renderer.setClearColor(background);
main.appendChild(renderer.domElement);
const labels = new CSS2DRenderer();
labels.domElement.className = 'labels';
main.appendChild(labels.domElement);

const camera = new THREE.PerspectiveCamera(45, 1, 0.005, 50);
const controls = new OrbitControls(camera, labels.domElement);
controls.enableDamping = false;

let scene = null;
let animation = null;
let viewIndex = -1;
let viewPanel = null;
let firstFrame = true;

function resize() {
  const w = main.clientWidth, h = main.clientHeight;
  renderer.setSize(w, h);
  labels.setSize(w, h);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}

// Counts the pixels that are not background: the browser test's evidence that
// WebGL drew the scene.
function checkRendered() {
  const gl = renderer.getContext();
  const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  const pixels = new Uint8Array(w * h * 4);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  const hex = background.getHex();  // sRGB, as the canvas holds it (.r .g .b are linear)
  const bg = [(hex >> 16) & 255, (hex >> 8) & 255, hex & 255];
  let drawn = 0, cleared = 0;
  for (let i = 0; i < pixels.length; i += 4) {
    const d = Math.abs(pixels[i] - bg[0]) + Math.abs(pixels[i + 1] - bg[1]) + Math.abs(pixels[i + 2] - bg[2]);
    if (d <= 6) ++cleared;
    else if (d > 24) ++drawn;
  }
  // Both must be there: a scene drawn over a cleared background.
  document.documentElement.dataset.renderedPixels = String(drawn);
  document.documentElement.dataset.backgroundPixels = String(cleared);
  document.documentElement.dataset.canvasPixels = String(w * h);
  document.documentElement.dataset.canvasSize = w + 'x' + h + ' in ' + main.clientWidth + 'x' + main.clientHeight;
}

function render() {
  renderer.render(scene, camera);
  labels.render(scene, camera);
  // Checked once the canvas has its layout size (not the default 300 x 150).
  if (firstFrame && main.clientWidth > 0 && main.clientHeight > 0) {
    firstFrame = false;
    checkRendered();
  }
}

// ---- animation of the arm ------------------------------------------------------
function setupAnimation(spec, group) {
  const bodies = spec.bodies.map((body) => {
    const g = new THREE.Group();
    g.matrixAutoUpdate = false;
    for (const shape of body.shapes) g.add(build({ color: body.color, opacity: body.opacity, ...shape }));
    group.add(g);
    return g;
  });
  const poses = floats(spec.poses);  // frames x bodies x 7: x y z qx qy qz qw, in W
  const times = floats(spec.times);
  const count = spec.bodies.length;
  const frameSet = spec.frame_set;  // per frame: 0 gripper open, 1 closed on the object
  const q = new THREE.Quaternion(), p = new THREE.Vector3(), one = new THREE.Vector3(1, 1, 1);
  const state = {
    t: spec.start ?? 0, playing: false, duration: times[times.length - 1],
    show(t) {
      state.t = t;
      let f = 0;
      while (f + 1 < times.length && times[f + 1] <= t) ++f;
      for (let b = 0; b < count; ++b) {
        const o = (f * count + b) * 7;
        p.set(poses[o], poses[o + 1], poses[o + 2]);
        q.set(poses[o + 3], poses[o + 4], poses[o + 5], poses[o + 6]);
        bodies[b].matrix.compose(p, q, one);
        bodies[b].visible = spec.bodies[b].set === undefined || spec.bodies[b].set === frameSet[f];
      }
      const segment = spec.segments.find((s) => t >= s.start && t <= s.end);
      if (state.slider) {
        state.slider.value = String(t);
        state.readout.textContent = t.toFixed(2) + ' s' + (segment ? ' · ' + segment.name : '');
      }
    },
  };
  return state;
}

function animationControls(state) {
  const box = element('div', { class: 'animation' });
  box.appendChild(element('h2', {}, 'Arm motion'));
  const button = element('button', {}, 'play');
  const slider = element('input', { type: 'range', min: '0', max: String(state.duration), step: '0.01' });
  const readout = element('div', { class: 'readout' });
  state.slider = slider;
  state.readout = readout;
  button.onclick = () => {
    state.playing = !state.playing;
    button.textContent = state.playing ? 'pause' : 'play';
    state.last = performance.now();
  };
  slider.oninput = () => { state.show(parseFloat(slider.value)); render(); };
  box.append(button, slider, readout);
  return box;
}

// ---- views ----------------------------------------------------------------------
function dispose(object) {
  object.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material) o.material.dispose();
  });
}

function showView(index) {
  viewIndex = index;
  const view = doc.views[index];
  // The last view's labels are DOM elements of their own: remove them too.
  if (scene) dispose(scene);
  labels.domElement.replaceChildren();
  scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight('#ffffff', '#404050', 2.2));
  const sun = new THREE.DirectionalLight('#ffffff', 1.5);
  sun.position.set(1, -1.5, 3);
  scene.add(sun);
  animation = null;
  if (viewPanel) viewPanel.remove();
  viewPanel = element('div', { class: 'view' });
  if (view.description) viewPanel.appendChild(element('p', { class: 'description' }, view.description));
  viewPanel.appendChild(element('h2', {}, 'Layers'));
  for (const layer of view.layers) {
    const group = new THREE.Group();
    group.name = layer.name;
    for (const item of layer.items) group.add(build(item));
    if (layer.animation) {
      animation = setupAnimation(layer.animation, group);
    }
    group.visible = layer.visible !== false;
    scene.add(group);
    const row = element('label', { class: 'layer' });
    const box = element('input', { type: 'checkbox' });
    box.checked = group.visible;
    box.onchange = () => {
      group.visible = box.checked;
      // CSS2D labels ignore their parent's visibility: hide them explicitly.
      group.traverse((o) => { if (o.isCSS2DObject) o.element.style.display = box.checked ? '' : 'none'; });
      render();
    };
    row.append(box, document.createTextNode(' ' + layer.name + (layer.count !== undefined ? ' (' + layer.count + ')' : '')));
    viewPanel.appendChild(row);
    if (!group.visible) group.traverse((o) => { if (o.isCSS2DObject) o.element.style.display = 'none'; });
    if (layer.legend && layer.legend.length) {
      const legend = element('ul', { class: 'legend' });
      for (const entry of layer.legend) {
        const li = element('li');
        const swatch = element('span', { class: 'swatch' });
        swatch.style.background = entry.color;
        li.append(swatch, document.createTextNode(entry.label));
        legend.appendChild(li);
      }
      viewPanel.appendChild(legend);
    }
  }
  if (animation) {
    viewPanel.appendChild(animationControls(animation));
    animation.show(animation.t);
  }
  side.appendChild(viewPanel);
  resize();  // before the controls' first change event renders
  const cam = view.camera;
  camera.position.fromArray(cam.position);
  controls.target.fromArray(cam.target);
  controls.update();
  tablesPanel.replaceChildren();
  for (const table of doc.tables ?? []) tablesPanel.appendChild(renderTable(table));
  for (const table of view.tables ?? []) tablesPanel.appendChild(renderTable(table));
  tablesPanel.style.display = tablesPanel.childElementCount ? '' : 'none';
  resize();
  render();
}

if (doc.views.length > 1) {
  side.appendChild(element('h2', {}, 'View'));
  const select = element('select', { id: 'view-select' });
  doc.views.forEach((v, i) => select.appendChild(element('option', { value: String(i) }, v.name)));
  select.onchange = () => showView(parseInt(select.value, 10));
  side.appendChild(select);
}
controls.addEventListener('change', render);
window.addEventListener('resize', () => { resize(); render(); });

function tick(now) {
  if (animation && animation.playing) {
    const dt = (now - (animation.last ?? now)) / 1000;
    animation.last = now;
    let t = animation.t + dt;
    if (t > animation.duration) t = 0;
    animation.show(t);
    render();
  }
  requestAnimationFrame(tick);
}

// "#view=N" (from 0) or "#view=last" opens that view: links, and the browser test.
const wanted = /view=(\d+|last)/.exec(location.hash);
let first = 0;
if (wanted) first = wanted[1] === 'last' ? doc.views.length - 1 : Math.min(doc.views.length - 1, parseInt(wanted[1], 10));
const selector = document.getElementById('view-select');
if (selector) selector.value = String(first);
showView(first);
document.documentElement.dataset.view = String(first);
requestAnimationFrame(tick);
document.documentElement.dataset.ready = '1';
