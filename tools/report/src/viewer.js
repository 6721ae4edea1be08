// The viewer of quad-report's page: reads the JSON block #lq-data that the
// tool writes (tools/report/quad-report.cpp) and builds the 3D view, the
// toggles, the histograms and the stats table. three.js draws; the rest is ours.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import css from './viewer.css';

const data = JSON.parse(document.getElementById('lq-data').textContent);

// Scaled Jacobian colours: red at 0 through yellow to green at 1 (ColorBrewer
// RdYlGn); inverted quads dark purple, faces that are no quad grey.
const SJ_STOPS = [[0, 0xa50026], [0.25, 0xf46d43], [0.5, 0xfee08b], [0.75, 0xa6d96a], [1, 0x1a9850]];
const INVERTED = new THREE.Color(0x40004b);
const NOT_QUAD = new THREE.Color(0x9e9e9e);
// Irregular vertices: interior valence 3 blue, 5 magenta, any other black; on a curve or boundary orange.
const MARKERS = { 3: 0x1f4fff, 5: 0xd000d0, other: 0x000000, boundary: 0xff8c00 };

function sjColor(sj, target = new THREE.Color()) {
  if (sj === null) return target.copy(NOT_QUAD);
  if (sj <= 0) return target.copy(INVERTED);
  const x = Math.min(sj, 1), i = SJ_STOPS.findIndex(([stop]) => x <= stop);  // i >= 1: x > 0
  const [x0, c0] = SJ_STOPS[i - 1], [x1, c1] = SJ_STOPS[i];
  return target.set(c0).lerp(new THREE.Color(c1), (x - x0) / (x1 - x0));
}

// Surfaces in well-separated hues (golden-ratio steps).
function surfaceColor(id, target = new THREE.Color()) {
  if (id < 0) return target.copy(NOT_QUAD);
  return target.setHSL((id * 0.618034) % 1, 0.55, 0.6);
}

function element(tag, attributes = {}, parent = null, text = null) {
  const svg = ['svg', 'rect', 'text', 'line', 'title'].includes(tag);
  const e = svg ? document.createElementNS('http://www.w3.org/2000/svg', tag) : document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) e.setAttribute(key, value);
  if (text !== null) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}

// --- the mesh as three.js objects -------------------------------------------

const positions = data.positions;
const vertexCount = positions.length / 3;
const xyzOf = (v) => positions.slice(3 * v, 3 * v + 3);
const faces = [];
for (let i = 0; i < data.faces.length; i += data.faces[i] + 1) faces.push(data.faces.slice(i + 1, i + 1 + data.faces[i]));
// A vertex's markers go with the surface of its first face.
const vertexSurface = new Array(vertexCount).fill(null);
faces.forEach((corners, face) => corners.forEach((v) => (vertexSurface[v] ??= data.surface[face])));

// Items (triangles, edges, points) in surface order, with the run of each
// surface: one draw group per run lets a surface be hidden.
function bySurface(surfaces) {
  const order = surfaces.map((_, i) => i).sort((a, b) => surfaces[a] - surfaces[b] || a - b);
  const runs = [];
  order.forEach((item, j) => {
    const last = runs[runs.length - 1];
    if (last && last.surface === surfaces[item]) ++last.count;
    else runs.push({ surface: surfaces[item], start: j, count: 1 });
  });
  return { order, runs };
}

const HIDDEN = new THREE.MeshBasicMaterial({ visible: false });
function groupBySurface(object, runs, verticesPerItem) {
  for (const run of runs) object.geometry.addGroup(run.start * verticesPerItem, run.count * verticesPerItem, 0);
  object.material = [object.material, HIDDEN];
  object.userData.runs = runs;
  return object;
}

function buildSurface() {
  // Each face fanned into triangles, unshared, so each face has its own colour and flat normal.
  const triangles = [], faceOf = [];
  faces.forEach((v, face) => {
    for (let k = 1; k + 1 < v.length; ++k) {
      triangles.push([v[0], v[k], v[k + 1]]);
      faceOf.push(face);
    }
  });
  const { order, runs } = bySurface(faceOf.map((face) => data.surface[face]));
  const xyz = new Float32Array(order.length * 9);
  order.forEach((t, j) => triangles[t].forEach((v, k) => xyz.set(xyzOf(v), 9 * j + 3 * k)));
  const colours = (colorOf) => {
    const rgb = new Float32Array(order.length * 9), c = new THREE.Color();
    order.forEach((t, j) => {
      colorOf(faceOf[t], c);
      for (let k = 0; k < 3; ++k) rgb.set([c.r, c.g, c.b], 9 * j + 3 * k);
    });
    return new THREE.BufferAttribute(rgb, 3);
  };
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
  geometry.computeVertexNormals();
  const schemes = {
    sj: colours((face, c) => sjColor(data.sj[face], c)),
    surface: colours((face, c) => surfaceColor(data.surface[face], c)),
  };
  geometry.setAttribute('color', schemes.sj);
  // Pushed back a little so that edges, curves and markers on it stay visible.
  const material = new THREE.MeshLambertMaterial({
    vertexColors: true, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
  });
  const mesh = new THREE.Mesh(geometry, material);
  mesh.userData.schemes = schemes;
  return groupBySurface(mesh, runs, 3);
}

// The faces' sides once per surface (not the triangles' diagonals).
function buildEdges() {
  const seen = new Set(), edges = [], surfaces = [];
  faces.forEach((v, face) => {
    v.forEach((a, k) => {
      const b = v[(k + 1) % v.length], key = `${Math.min(a, b)} ${Math.max(a, b)} ${data.surface[face]}`;
      if (seen.has(key)) return;
      seen.add(key);
      edges.push([a, b]);
      surfaces.push(data.surface[face]);
    });
  });
  const { order, runs } = bySurface(surfaces);
  const xyz = new Float32Array(order.length * 6);
  order.forEach((e, j) => edges[e].forEach((v, k) => xyz.set(xyzOf(v), 6 * j + 3 * k)));
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
  const material = new THREE.LineBasicMaterial({ color: 0x202020, transparent: true, opacity: 0.35 });
  return groupBySurface(new THREE.LineSegments(geometry, material), runs, 2);
}

function buildCurves() {
  const xyz = [];
  for (const chain of data.curves)
    for (let k = 0; k + 1 < chain.length; ++k)
      xyz.push(...xyzOf(chain[k]), ...xyzOf(chain[k + 1]));
  const geometry = new LineSegmentsGeometry();
  geometry.setPositions(xyz);
  const material = new LineMaterial({ color: 0x101010, linewidth: 3 });  // pixels
  return new LineSegments2(geometry, material);
}

// A round point sprite drawn on a 2D canvas: white, tinted by the point's
// colour, in a black rim that shows on any face colour.
function discTexture() {
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = 64;
  const g = canvas.getContext('2d');
  g.beginPath();
  g.arc(32, 32, 28, 0, 2 * Math.PI);
  g.fillStyle = '#000000';
  g.fill();
  g.beginPath();
  g.arc(32, 32, 20, 0, 2 * Math.PI);
  g.fillStyle = '#ffffff';
  g.fill();
  return new THREE.CanvasTexture(canvas);
}

function buildPoints(vertices, colorOf, size) {
  const { order, runs } = bySurface(vertices.map((v) => vertexSurface[v]));
  const xyz = new Float32Array(order.length * 3), rgb = new Float32Array(order.length * 3);
  const c = new THREE.Color();
  order.forEach((i, j) => {
    xyz.set(xyzOf(vertices[i]), 3 * j);
    colorOf(i, c);
    rgb.set([c.r, c.g, c.b], 3 * j);
  });
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(rgb, 3));
  const material = new THREE.PointsMaterial({
    size, sizeAttenuation: false, vertexColors: true, map: discTexture(), alphaTest: 0.5,
  });
  // A sprite stands upright at its vertex, half behind a slanted face: drawn
  // 1% nearer the eye along its view ray, it keeps its place on screen and shows whole.
  material.onBeforeCompile = (shader) => {
    shader.vertexShader = shader.vertexShader.replace('#include <project_vertex>',
      '#include <project_vertex>\ngl_Position = projectionMatrix * vec4(mvPosition.xyz * 0.99, 1.0);');
  };
  return groupBySurface(new THREE.Points(geometry, material), runs, 1);
}

function buildIrregular() {
  const vertices = [], kinds = [];
  for (let i = 0; i < data.irregular.length; i += 3) {
    const [v, valence, interior] = data.irregular.slice(i, i + 3);
    vertices.push(v);
    kinds.push(!interior ? MARKERS.boundary : (MARKERS[valence] ?? MARKERS.other));
  }
  return buildPoints(vertices, (j, c) => c.set(kinds[j]), 10);
}

function buildLabels() {
  const vertices = [];
  for (let v = 0; v < data.labels.length; ++v) if (data.labels[v] !== '-') vertices.push(v);
  return buildPoints(vertices, (j, c) => c.set(data.labels[vertices[j]] === '1' ? 0x000000 : 0xffffff), 6);
}

// --- the page ---------------------------------------------------------------

element('style', {}, document.head, css);
const app = element('div', { id: 'lq-app' }, document.body);
const view = element('div', { id: 'lq-view' }, app);
const side = element('aside', { id: 'lq-side' }, app);
element('h1', {}, side, data.name);

const panel = element('section', { class: 'lq-controls' }, side);

// --- histograms -------------------------------------------------------------

// Bars of counts over bins, on a log scale so that the few bad quads and
// irregular vertices show beside the many good ones. series = [{name, colour,
// counts}]; ticks = [[x in bins from the left, text]].
function barChart(parent, title, bins, series, ticks, binColour = null) {
  element('h2', {}, parent, `${title}, log scale`);
  const width = 420, height = 150, left = 40, bottom = 20, top = 8;
  const svg = element('svg', { viewBox: `0 0 ${width} ${height}`, class: 'lq-chart' }, parent);
  const max = Math.max(1, ...series.flatMap((s) => s.counts));
  const scale = (count) => (Math.log10(1 + count) / Math.log10(1 + max)) * (height - bottom - top);
  const slot = (width - left - 8) / bins.length, bar = (slot - 2) / series.length;
  element('line', { x1: left, y1: height - bottom, x2: width - 8, y2: height - bottom, class: 'lq-axis' }, svg);
  for (const count of [1, 10, 100, 1000, 10000, 100000, 1000000].filter((c) => c <= max))
    element('text', { x: left - 4, y: height - bottom - scale(count) + 3, class: 'lq-count' }, svg, String(count));
  bins.forEach((bin, b) => {
    series.forEach((s, k) => {
      const h = scale(s.counts[b]);
      const rect = element('rect', {
        x: left + b * slot + 1 + k * bar, y: height - bottom - h, width: Math.max(bar - 0.5, 0.5), height: h,
        fill: binColour ? binColour(b) : s.colour,
      }, svg);
      element('title', {}, rect, `${s.name ? s.name + ', ' : ''}${bin}: ${s.counts[b]}`);
    });
  });
  for (const [x, text] of ticks) element('text', { x: left + x * slot, y: height - 6, class: 'lq-tick' }, svg, text);
  if (series.length > 1) {
    const keys = element('div', { class: 'lq-keys' }, parent);
    for (const s of series) element('span', {}, keys).append(element('i', { style: `background:${s.colour}` }), s.name);
  }
}

const charts = element('section', {}, side);
// Scaled Jacobian: the inverted quads, then 20 bins of 0.05 over (0, 1].
{
  const bins = ['sj <= 0'], counts = new Array(21).fill(0);
  for (let i = 0; i < 20; ++i) bins.push(`${(i / 20).toFixed(2)} < sj <= ${((i + 1) / 20).toFixed(2)}`);
  for (const sj of data.sj) if (sj !== null) counts[sj <= 0 ? 0 : Math.min(20, Math.ceil(sj * 20))]++;
  const colour = (b) => `#${(b === 0 ? INVERTED : sjColor((b - 0.5) / 20)).getHexString()}`;
  const ticks = [[0.5, '\u2264 0'], [6, '0.25'], [11, '0.5'], [16, '0.75'], [21, '1']];
  barChart(charts, `scaled Jacobian of ${data.stats.mesh.quads} quads`, bins, [{ name: '', counts }], ticks, colour);
}
// Valence of the interior vertices and of those on curves and boundaries.
{
  const { interior, boundary } = data.stats.valence;
  const valences = [...new Set([...Object.keys(interior), ...Object.keys(boundary)].map(Number))].sort((a, b) => a - b);
  barChart(charts, 'valence', valences.map((v) => `valence ${v}`), [
    { name: 'interior', colour: '#4a7ab5', counts: valences.map((v) => interior[v] ?? 0) },
    { name: 'on curves and boundaries', colour: '#d9a441', counts: valences.map((v) => boundary[v] ?? 0) },
  ], valences.map((v, b) => [b + 0.5, String(v)]));
}
element('h2', {}, side, 'quad-stats');
element('pre', { class: 'lq-table' }, side, data.table);

// The 3D view, its controls and legend; without WebGL the rest of the page still shows.
function buildView() {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setClearColor(0xf4f4f0);
  view.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(35, 1, 1, 10);
  scene.add(camera);
  scene.add(new THREE.AmbientLight(0xffffff, 1.2));
  const headlight = new THREE.DirectionalLight(0xffffff, 2.0);
  headlight.position.set(0.3, 0.5, 1);  // in camera space: the light follows the view
  camera.add(headlight);

  const surface = buildSurface();
  const layers = { surface, edges: buildEdges(), curves: buildCurves(), irregular: buildIrregular() };
  if (data.labels.length) {
    layers.labels = buildLabels();
    layers.labels.visible = false;
  }
  Object.values(layers).forEach((layer) => scene.add(layer));

  const controls = new OrbitControls(camera, renderer.domElement);
  function resetView() {
    const box = new THREE.Box3().setFromBufferAttribute(surface.geometry.getAttribute('position'));
    const sphere = box.getBoundingSphere(new THREE.Sphere());
    const radius = Math.max(sphere.radius, 1e-9);
    controls.target.copy(sphere.center);
    // Far enough for the bounding sphere to nearly fit the view's height (it is loose around most shapes).
    const distance = (0.9 * radius) / Math.sin((camera.fov * Math.PI) / 360);
    camera.position.copy(sphere.center).add(new THREE.Vector3(0.9, 0.6, 1.3).normalize().multiplyScalar(distance));
    camera.near = radius / 100;
    camera.far = radius * 100;
    camera.updateProjectionMatrix();
    controls.update();
  }

  function render() {
    renderer.render(scene, camera);
  }

  function resize() {
    const { clientWidth: w, clientHeight: h } = view;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    layers.curves.material.resolution.set(w, h);
    render();
  }

  // --- controls ---------------------------------------------------------------

  const surfaceIds = new Set(data.surface);
  if (surfaceIds.size > 1) {
    const row = element('div', { class: 'lq-row' }, panel);
    element('span', {}, row, 'colour by');
    for (const [scheme, text] of [['sj', 'scaled Jacobian'], ['surface', `surface (${surfaceIds.size})`]]) {
      const label = element('label', {}, row);
      const input = element('input', { type: 'radio', name: 'lq-colour', value: scheme }, label);
      input.checked = scheme === 'sj';
      input.addEventListener('change', () => {
        surface.geometry.setAttribute('color', surface.userData.schemes[scheme]);
        legend.sj.hidden = scheme !== 'sj';
        render();
      });
      label.append(' ' + text);
    }
  }
  const toggles = [
    ['edges', 'edges'],
    ['irregular', `irregular vertices (${data.irregular.length / 3})`],
    ['curves', `feature curves (${data.curves.length})`],
    ['labels', 'bipartite labels (white 0, black 1)'],
  ];
  for (const [key, text] of toggles) {
    if (!layers[key] || (key === 'curves' && !data.curves.length)) continue;
    const label = element('label', { class: 'lq-row' }, panel);
    const input = element('input', { type: 'checkbox', 'data-layer': key }, label);
    input.checked = layers[key].visible;
    input.addEventListener('change', () => {
      layers[key].visible = input.checked;
      render();
    });
    label.append(' ' + text);
  }
  // Hiding a surface hides its faces, edges and markers (not the curves, which bound several).
  function showSurface(id, visible) {
    for (const layer of Object.values(layers))
      (layer.userData.runs ?? []).forEach((run, i) => {
        if (run.surface === id) layer.geometry.groups[i].materialIndex = visible ? 0 : 1;
      });
  }
  if (surfaceIds.size > 1) {
    const box = element('details', { class: 'lq-surfaces' }, panel);
    element('summary', {}, box, `surfaces shown (${surfaceIds.size})`);
    const buttons = element('div', { class: 'lq-row' }, box);
    const list = element('div', { class: 'lq-surface-list' }, box);
    const inputs = [];
    for (const id of [...surfaceIds].sort((a, b) => a - b)) {
      const label = element('label', {}, list);
      const input = element('input', { type: 'checkbox', 'data-surface': id }, label);
      input.checked = true;
      input.addEventListener('change', () => {
        showSurface(id, input.checked);
        render();
      });
      const name = id < 0 ? 'none' : `${id}${data.surfaceNames[id] ? ` (${data.surfaceNames[id]})` : ''}`;
      label.append(element('i', { style: `background:#${surfaceColor(id).getHexString()}` }), name);
      inputs.push(input);
    }
    for (const [text, state] of [['all', true], ['none', false]]) {
      element('button', { type: 'button', 'data-surfaces': text }, buttons, text).addEventListener('click', () => {
        for (const input of inputs) {
          input.checked = state;
          showSurface(Number(input.dataset.surface), state);
        }
        render();
      });
    }
  }
  element('button', { type: 'button' }, panel, 'reset view').addEventListener('click', () => {
    resetView();
    render();
  });

  // The legend over the view.
  const legend = { box: element('div', { id: 'lq-legend' }, view) };
  legend.sj = element('div', {}, legend.box);
  const stops = [];
  for (let x = 0; x <= 1.0001; x += 0.1) stops.push(`#${sjColor(x).getHexString()} ${Math.round(x * 100)}%`);
  element('div', { class: 'lq-gradient', style: `background: linear-gradient(to right, ${stops.join(', ')})` }, legend.sj);
  const ticks = element('div', { class: 'lq-ticks' }, legend.sj);
  ['0', 'scaled Jacobian', '1'].forEach((t) => element('span', {}, ticks, t));
  const keys = element('div', { class: 'lq-keys' }, legend.box);
  for (const [colour, text] of [[INVERTED, 'inverted'], [NOT_QUAD, 'not a quad']])
    element('span', {}, keys).append(element('i', { style: `background:#${colour.getHexString()}` }), text);
  for (const [colour, text] of [[MARKERS[3], 'valence 3'], [MARKERS[5], 'valence 5'], [MARKERS.other, 'other'], [MARKERS.boundary, 'irregular on a curve']])
    element('span', {}, keys).append(element('i', { class: 'lq-dot', style: `background:#${new THREE.Color(colour).getHexString()}` }), text);

  controls.addEventListener('change', render);
  window.addEventListener('resize', resize);
  resetView();
  resize();
}

// --- start ------------------------------------------------------------------

try {
  buildView();
} catch (error) {
  element('p', { class: 'lq-error' }, view, `No 3D view: ${error.message}`);
  console.error(`quad-report: no 3D view: ${error.message}`);
}
document.body.dataset.ready = '1';  // for the tests: the first frame is drawn
