// The first 3D view (#view): made at start-up (or a message why there is none), the selected
// run's cloud and surface in it, its caption and legend, its message box, the camera link to the
// compared view, the toolbar's surface toggle, and the PNG of it.

import { $, el, setMessage, surfaceOf } from './page.js';
import { setupPicking } from './picking.js';
import { GraspScene, webglAvailable } from './scene.js';
import * as T from './transforms.js';

/** The first 3D view. `context`: `state` (the page state: `record`, `runId`, `note` and
 * `linked` are read), `debug` (window.__graspga: `webgl`, `frames`, `rendered`, `surfaceShown`,
 * `surfaceFaces`, `pointsShown`, `screenshot`) and `compareView()` (the compared run's
 * GraspScene, or null). Returns the functions main.js and selected-run.js call, `element`
 * (#view), `scene` (its GraspScene; null without WebGL 2 or before setupScene) and `runId` (the
 * run whose cloud it shows). */
export function createView({ state, debug, compareView }) {
  const element = $('#view');
  let scene = null;
  let sceneRunId = null;

  /** Makes the GraspScene and its picking (`showGrasp(rank)` and `currentGrasp()`: the selected
   * run's, for a click and the caption); without WebGL 2 the view says so, and stays off. */
  function setupScene({ showGrasp, currentGrasp }) {
    if (!webglAvailable()) {
      showViewMessage('WebGL 2 is not available in this browser, so the 3D view is off.\n' +
        'Runs, grasps and charts still work; enable hardware acceleration or use another browser ' +
        'to see the point cloud.', 'error', true);
      return;
    }
    try {
      scene = new GraspScene(element, ({ frame }) => {
        debug.frames = frame;
        if (state.record && sceneRunId === state.runId) {
          debug.rendered = true;
          element.dataset.rendered = String(state.runId);
        }
      });
      scene.controls.addEventListener('change', () => syncCamera(scene, compareView()));
      debug.webgl = true;
    } catch (error) {
      scene = null;
      showViewMessage(`The 3D view could not start: ${error.message}`, 'error', true);
      return;
    }
    setupPicking({ scene, element, state, debug, showGrasp,
      renderCaption: () => renderCaption(currentGrasp()) });
  }

  /** The 3D views there are: this one and the compared run's. */
  const views = () => [scene, compareView()].filter(Boolean);

  let syncing = false;
  /** Linked views: a camera move in one is copied to the other (whose own change event is then
   * ignored, so the two do not echo). */
  function syncCamera(from, to) {
    if (syncing || !to || !state.linked) return;
    syncing = true;
    try {
      to.copyCamera(from);
    } finally {
      syncing = false;
    }
  }

  let stickyMessage = false;
  function showViewMessage(text, kind = '', sticky = false) {
    if (stickyMessage && !sticky) return;
    stickyMessage ||= sticky;
    const box = $('#view-message');
    box.textContent = text;
    box.className = `view-message ${kind}`;
    box.hidden = false;
  }
  function hideViewMessage() {
    if (!stickyMessage) $('#view-message').hidden = true;
  }

  function updateSceneDebug() {
    debug.surfaceShown = scene?.surfaceShown ?? false;
    debug.surfaceFaces = scene?.surfaceFaces ?? 0;
    debug.pointsShown = scene?.pointsShown ?? false;
  }

  /** Draws run `id`'s cloud (`points`: T.pointArrays) and surface (its GET /surface answer). */
  function showCloud(id, points, surface) {
    if (!scene) return;
    scene.setCloud(points.positions, points.normals);
    const { arrays, message } = surfaceOf(surface);
    scene.setSurface(arrays);
    renderSurfaceToggle(arrays, message);
    sceneRunId = id;
  }

  function renderSurfaceToggle(arrays, message) {
    const toggle = $('#show-surface');
    toggle.disabled = !arrays;
    toggle.parentElement.title = arrays ? `the object's surface: ${arrays.faceCount} faces`
      : message || 'this object has no surface (a point set)';
  }

  /** The caption over the view (the run, the shown grasp, the contact model, the last click's
   * note) and the legend of its contacts and pose. */
  function renderCaption(grasp) {
    const { record } = state;
    const caption = $('#view-caption');
    const legend = $('#view-legend');
    $('#view-tools').hidden = !record || !scene;
    if (!record) {
      caption.replaceChildren();
      legend.replaceChildren();
      return;
    }
    const model = record.contact_model;
    const halfAngle = model.friction_half_angle_deg;
    const cones = Number.isInteger(model.cone_edges) ? `${model.cone_edges}-edge pyramids` : 'cones';
    const what = !grasp ? 'no grasp yet'
      : grasp.rank !== null ? `top grasp #${grasp.rank + 1}`
        : `best of generation ${grasp.generation}`;
    caption.replaceChildren(
      el('div', { textContent: `#${record.id} ${record.object.name} · ${record.search.method} · ${record.status}` }),
      el('div', { className: 'sub', textContent: `${what}${grasp ? ` · ε ${T.formatEpsilon(grasp.epsilon)}` : ''}` }),
      ...(T.formatMeasures(grasp) ? [el('div', { className: 'sub measures', textContent: T.formatMeasures(grasp) })] : []),
      el('div', { className: 'sub', textContent: `μ = tan ${halfAngle}° = ` +
        `${T.frictionCoefficient(halfAngle).toFixed(3)} · ${cones} · ${model.metric}` }),
      ...(state.note ? [el('div', { className: 'sub note', id: 'view-note', textContent: state.note })] : []));
    const contacts = (grasp?.indices ?? []).map((index, i) => el('span', {},
      el('span', { className: 'swatch', style: `background:${T.contactColor(i)}` }),
      `point ${index}`));
    const pose = grasp?.pose && scene?.poseShown ? [el('span', { className: 'pose-key',
      title: `grasp pose in ${T.frameText(record)}: position ${grasp.pose.position.map((v) => v.toFixed(3)).join(', ')}` },
    ...['x', 'y', 'z'].map((axis, k) => el('span', { className: 'axis', textContent: axis,
      style: `color:${T.AXIS_COLORS[k]}` })), ' pose')] : [];
    legend.replaceChildren(...contacts, ...pose);
  }

  /** Saves the view as drawn, at the canvas's pixel size, as graspga-run-<id>.png. */
  async function savePng() {
    if (!scene || state.runId === null) return;
    const id = state.runId;
    const canvas = scene.renderer.domElement;
    const blob = await scene.snapshot();
    if (!blob) {
      setMessage('The 3D view has no pixels to save (is it hidden?).', true);
      return;
    }
    const url = URL.createObjectURL(blob);
    const link = el('a', { href: url, download: T.exportFileName(id, 'png') });
    document.body.append(link);
    link.click();
    link.remove();
    setTimeout(() => URL.revokeObjectURL(url), 60000);
    debug.screenshot = { runId: id, bytes: blob.size, width: canvas.width, height: canvas.height };
  }

  return {
    element,
    get scene() {
      return scene;
    },
    get runId() {
      return sceneRunId;
    },
    setupScene,
    views,
    syncCamera,
    showViewMessage,
    hideViewMessage,
    updateSceneDebug,
    showCloud,
    renderCaption,
    savePng,
  };
}
