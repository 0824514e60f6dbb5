// The compared run: the compare select, and a second 3D view beside the first with the run's
// cloud and best grasp, its camera linked to the first when both show the same object.

import { api } from './api.js';
import { $, el, noSurface, surfaceOf } from './page.js';
import { GraspScene } from './scene.js';
import * as T from './transforms.js';

/** The side-by-side compare view. `context`: `state` (the page state: `compareId`,
 * `compareRecord` and `linked` are set here, `rows`, `record` and `runId` read), `debug`
 * (window.__graspga: `compareRunId`, `compareView`), `scene()` and `sceneRunId()` (the first
 * view, or null, and the run it shows), `syncCamera(from, to)` (copies a camera move between
 * linked views), `renderRunList()`, `renderCharts()` and `setMessage(text, error)`. Returns the
 * functions main.js calls and `view`, the second GraspScene (null until first used). */
export function createCompare({ state, debug, scene, sceneRunId, syncCamera, renderRunList, renderCharts,
  setMessage }) {
  const element = $('#compare-view');
  let compareScene = null;
  let compareSceneRunId = null;
  let compareSelection = 0; // bumps on every compare selection so late answers for an old one are dropped
  let comparePoints = null; // T.pointArrays of the compared run
  let compareRowText = '';

  /** The second view, beside the first, for the compared run; made on first use. */
  function ensureCompareScene() {
    if (compareScene || !scene()) return compareScene;
    try {
      compareScene = new GraspScene(element, () => {
        if (state.compareRecord && compareSceneRunId === state.compareId && debug.compareView) {
          debug.compareView.rendered = true;
          element.dataset.rendered = String(state.compareId);
        }
      });
    } catch (error) {
      compareScene = null;
      showCompareMessage(`The second view could not start: ${error.message}`);
      return null;
    }
    compareScene.controls.addEventListener('change', () => syncCamera(compareScene, scene()));
    compareScene.setNormalsVisible($('#show-normals').checked);
    compareScene.setConesVisible($('#show-cones').checked);
    compareScene.setSurfaceVisible($('#show-surface').checked);
    compareScene.setPointsVisible($('#show-points').checked);
    return compareScene;
  }

  function showCompareMessage(text) {
    const box = $('#compare-message');
    box.textContent = text;
    box.hidden = !text;
  }

  /** Selects the compared run: its curves over the charts, and its cloud and best grasp in a
   * second view. `refresh`: the same run again (its row changed), keep the view's camera. */
  async function selectCompare(id, { refresh = false } = {}) {
    const token = ++compareSelection;
    const same = refresh && id === state.compareId && compareSceneRunId === id;
    state.compareId = id;
    debug.compareRunId = id;
    if (!same) {
      Object.assign(state, { compareRecord: null, linked: false });
      comparePoints = null;
      compareSceneRunId = null;
      delete element.dataset.rendered;
      debug.compareView = id === null ? null : { runId: id, rendered: false, linked: false };
      showCompareView(id !== null && scene() !== null);
    }
    renderRunList();
    renderCompareOptions();
    if (id !== null) {
      try {
        const record = await api.run(id);
        if (token === compareSelection) state.compareRecord = record;
      } catch (error) {
        if (token === compareSelection) setMessage(`compare: ${error.message}`, true);
      }
    }
    if (token !== compareSelection) return;
    renderCharts();
    if (id === null || !state.compareRecord) return;
    if (same) {
      renderCompareView();
    } else {
      loadCompareView(id, token);
    }
  }

  /** Shows or hides the second view; the first is refitted to its new width. */
  function showCompareView(shown) {
    const split = $('#views').classList.contains('split');
    if (split === shown) return;
    $('#views').classList.toggle('split', shown);
    element.hidden = !shown;
    if (shown) ensureCompareScene();
    const first = scene();
    if (first && state.record) {
      first.resize();
      first.fit();
    }
  }

  async function loadCompareView(id, token) {
    const view = ensureCompareScene();
    if (!view) return;
    showCompareMessage('loading…');
    let points;
    let surface;
    try {
      [points, surface] = await Promise.all([api.points(id), api.surface(id).catch(noSurface)]);
    } catch (error) {
      if (token === compareSelection) showCompareMessage(error.message);
      return;
    }
    if (token !== compareSelection) return;
    showCompareMessage('');
    comparePoints = T.pointArrays(points);
    view.setCloud(comparePoints.positions, comparePoints.normals);
    view.setSurface(surfaceOf(surface).arrays);
    compareSceneRunId = id;
    renderCompareView();
  }

  /** The compared run's best grasp, its caption, and whether its camera follows the first. */
  function renderCompareView() {
    const record = state.compareRecord;
    if (state.compareId === null || !record) return;
    const first = scene();
    const wasLinked = state.linked;
    const linked = T.camerasLinked(state.record, record);
    state.linked = linked && Boolean(first && compareScene) && compareSceneRunId === state.compareId &&
      sceneRunId() === state.runId && state.record !== null;
    if (debug.compareView) debug.compareView.linked = linked;
    let grasp = null;
    if (compareScene && compareSceneRunId === state.compareId) {
      const model = record.contact_model ?? {};
      const last = record.generations.at(-1)?.generation;
      grasp = T.graspOfRank(record, 0) ?? T.graspOfGeneration(record, comparePoints, last);
      compareScene.setGrasp(grasp, { halfAngleDeg: model.friction_half_angle_deg, coneEdges: model.cone_edges });
      if (state.linked && !wasLinked) compareScene.copyCamera(first);
      else if (!state.linked && wasLinked) compareScene.fit();
    }
    const what = !grasp ? 'no grasp yet' : grasp.rank !== null ? `top grasp #${grasp.rank + 1}`
      : `best of generation ${grasp.generation}`;
    $('#compare-caption').replaceChildren(
      el('div', { textContent: `#${record.id} ${record.object.name} · ${record.search.method} · ${record.status}` }),
      el('div', { className: 'sub', textContent: `${what}${grasp ? ` · ε ${T.formatEpsilon(grasp.epsilon)}` : ''}` }),
      el('div', { className: 'sub', textContent: linked ? `camera linked to #${state.record?.id}`
        : 'own camera: another object or point count' }));
  }

  /** Loads the compared run again when its row in the run list changed (it is running). */
  function refreshCompareIfChanged() {
    const row = state.rows.find((r) => r.id === state.compareId);
    const text = JSON.stringify(row ?? null);
    if (row && compareRowText && text !== compareRowText) selectCompare(state.compareId, { refresh: true });
    compareRowText = text;
  }

  /** The compare select: the runs the selected one can be compared with. */
  function renderCompareOptions() {
    const select = $('#compare-select');
    const candidates = state.record ? T.compareCandidates(state.rows, state.record) : [];
    select.replaceChildren(el('option', { value: '', textContent: 'none' }),
      ...candidates.map((row) => el('option', { value: String(row.id),
        textContent: `#${row.id} ${row.object_name} · ${row.method} · ${row.status}` })));
    select.value = state.compareId === null ? '' : String(state.compareId);
    select.disabled = !state.record;
  }

  return {
    get view() {
      return compareScene;
    },
    selectCompare,
    renderCompareView,
    refreshCompareIfChanged,
    renderCompareOptions,
  };
}
