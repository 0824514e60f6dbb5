// The MCAP page (mcap.html): an MCAP file of ROS 2 messages (graspga export --format mcap, or a
// bag of the server's viz topics) drawn as Foxglove's 3D panel draws it: the latest PointCloud2
// up to the chosen time and the MarkerArrays replayed to it, with a time slider over the marker
// messages and the fitness topic's best epsilon as a chart. Opened with ?src=URL or a file.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { drawChart } from './chart.js';
import { cloudPositions, readMcap } from './mcap-file.js';
import { markerObject, replayMarkers } from './mcap-markers.js';
import { $, el } from './page.js';
import { BACKGROUND, webglAvailable } from './scene.js';

const CLOUD = 'sensor_msgs/msg/PointCloud2';
const MARKERS = 'visualization_msgs/msg/MarkerArray';
const STATS = 'graspga_interfaces/msg/GenerationStats';

/** What the page shows, for tests (web/README.md). */
const debug = { loaded: false, error: null, topics: {}, markerMessages: 0, markersShown: 0, cloudPoints: 0, rendered: false, frames: 0, time: null };
window.__mcap = debug;

let view = null;
let file = null;

function setMessage(node, text, error = false) {
  node.textContent = text;
  node.classList.toggle('error', error);
}

function createView(container) {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setClearColor(BACKGROUND, 1);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, 1, 0.001, 1000);
  camera.up.set(0, 0, 1); // ROS: z up
  const controls = new OrbitControls(camera, renderer.domElement);
  const cloud = new THREE.Group();
  const markers = new THREE.Group();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x2a2d33, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(2, -3, 4);
  scene.add(sun, cloud, markers);
  const render = () => {
    renderer.render(scene, camera);
    debug.rendered = true;
    debug.frames += 1;
  };
  controls.addEventListener('change', render);
  const resize = () => {
    const { clientWidth: width, clientHeight: height } = container;
    if (!width || !height) return;
    renderer.setSize(width, height, false);
    renderer.domElement.style.width = '100%';
    renderer.domElement.style.height = '100%';
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
    render();
  };
  new ResizeObserver(resize).observe(container);
  resize();
  return { renderer, scene, camera, controls, cloud, markers, render };
}

function clear(group) {
  for (const child of [...group.children]) {
    child.traverse((node) => node.geometry?.dispose?.());
    group.remove(child);
  }
}

/** Frames the cloud (else the markers): the object, with what is around it at the edges. */
function frameCamera() {
  const box = new THREE.Box3().setFromObject(view.cloud.children.length ? view.cloud : view.markers);
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const radius = sphere.radius || 1;
  view.controls.target.copy(sphere.center);
  view.camera.position.copy(sphere.center).add(new THREE.Vector3(1.9, -2.6, 1.7).multiplyScalar(radius));
  view.camera.near = radius / 100;
  view.camera.far = radius * 100;
  view.camera.updateProjectionMatrix();
  view.controls.update();
}

/** Shows the file as it is at log time `time` (BigInt ns). */
function showAt(time) {
  debug.time = String(time);
  const upTo = file.messages.filter((m) => m.logTime <= time);
  const cloud = upTo.filter((m) => m.type === CLOUD).at(-1);
  clear(view.cloud);
  if (cloud) {
    const positions = cloudPositions(cloud.message);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.computeBoundingSphere();
    const size = (geometry.boundingSphere?.radius || 1) / 90;
    view.cloud.add(new THREE.Points(geometry, new THREE.PointsMaterial({ color: 0xcfd8e3, size, sizeAttenuation: true })));
    debug.cloudPoints = positions.length / 3;
  }
  clear(view.markers);
  const shown = replayMarkers(upTo.filter((m) => m.type === MARKERS).map((m) => m.message));
  for (const marker of shown.values()) {
    const object = markerObject(marker);
    if (object) view.markers.add(object);
  }
  debug.markersShown = view.markers.children.length;
  if (!view.framed && (cloud || debug.markersShown)) {
    frameCamera();
    view.framed = true;
  }
  const stats = upTo.filter((m) => m.type === STATS).at(-1)?.message;
  $('#mcap-at').textContent = `${(Number(time - file.start) / 1e9).toFixed(3)} s` +
    (stats ? ` · generation ${stats.generation} · best ε ${stats.best_epsilon.toPrecision(4)}` : '') +
    ` · ${debug.markersShown} markers`;
  const curve = file.messages.filter((m) => m.type === STATS)
    .map((m) => [m.message.generation, m.message.best_epsilon]);
  drawChart($('#mcap-chart'), { title: 'best ε (fitness topic)', series: [{ color: '#4fb3ff', points: curve }],
    marker: stats ? stats.generation : null });
  view.render();
}

async function open(bytes, name) {
  debug.loaded = false;
  debug.error = null;
  try {
    const read = await readMcap(bytes);
    const times = read.messages.map((m) => m.logTime);
    file = { ...read, start: times.length ? times[0] : 0n };
    debug.topics = {};
    for (const m of read.messages) debug.topics[m.topic] = (debug.topics[m.topic] ?? 0) + 1;
    $('#mcap-topics').replaceChildren(...Object.entries(debug.topics).flatMap(([topic, count]) => [
      el('dt', { textContent: topic }),
      el('dd', { textContent: `${read.messages.find((m) => m.topic === topic).type} · ${count}` }),
    ]));
    const steps = read.messages.filter((m) => m.type === MARKERS).map((m) => m.logTime);
    debug.markerMessages = steps.length;
    const slider = $('#mcap-time');
    slider.max = String(Math.max(0, steps.length - 1));
    slider.value = slider.max;
    slider.disabled = steps.length < 2;
    slider.oninput = () => showAt(steps[Number(slider.value)]);
    setMessage($('#mcap-status'), `${name}: ${read.messages.length} messages on ${Object.keys(debug.topics).length} topics`);
    view.framed = false;
    showAt(steps.length ? steps.at(-1) : (times.at(-1) ?? 0n));
    debug.loaded = true;
  } catch (error) {
    debug.error = error.message;
    setMessage($('#mcap-status'), `${name}: ${error.message}`, true);
  }
}

function start() {
  if (!webglAvailable()) {
    setMessage($('#mcap-status'), 'this browser gives no WebGL 2 context: nothing can be drawn', true);
    return;
  }
  view = createView($('#mcap-view'));
  $('#mcap-file').addEventListener('change', async (event) => {
    const [chosen] = event.target.files;
    if (chosen) await open(new Uint8Array(await chosen.arrayBuffer()), chosen.name);
  });
  const src = new URLSearchParams(window.location.search).get('src');
  if (src) {
    fetch(src).then(async (response) => {
      if (!response.ok) throw new Error(`${response.status} ${response.statusText}: ${await response.text()}`);
      await open(new Uint8Array(await response.arrayBuffer()), src);
    }).catch((error) => {
      debug.error = error.message;
      setMessage($('#mcap-status'), `${src}: ${error.message}`, true);
    });
  }
}

start();
