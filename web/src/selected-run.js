// The selected run: loading it (record, points and surface) when the URL names it, following a
// running one live, and showing one of its grasps (a top grasp or a generation's best) in the
// view, the timeline, the charts and the details.

import { api, followRun } from './api.js';
import { handOf } from './hand-model.js';
import { noSurface, setMessage } from './page.js';
import * as T from './transforms.js';

/** The selected run. `context`: `state` (the page state: the run's `runId`, `record`, `points`,
 * `view`, `follow`, `note`, `linked`, `stopFollowing` and `selection` are set here, `rows`
 * updated from its status), `debug` (window.__graspga: the run's fields), `view` (view.js: the
 * first 3D view), `timeline` (timeline.js), `details` (run-details.js), `comparison`
 * (compare.js), `runList` (run-list.js), `parseHash()` and `setHashGrasp(grasp)`
 * (navigation.js) and `updateControls()` (the start panel's buttons). Returns the functions
 * main.js and the other modules call. */
export function createSelectedRun({ state, debug, view, timeline, details, comparison, runList, parseHash,
  setHashGrasp, updateControls }) {
  async function selectRun(id) {
    const token = ++state.selection;
    state.stopFollowing?.();
    state.stopFollowing = null;
    timeline.stopPlaying();
    Object.assign(state, { runId: id, record: null, points: null, view: null, follow: true, note: '',
      linked: false });
    Object.assign(debug, { runId: id, rendered: false, live: false, status: null, pointCount: 0,
      contactCount: 0, poseShown: false, grasp: null, generation: null, view: null, hoveredPoint: null });
    delete view.element.dataset.rendered;
    runList.renderRunList();
    if (id === null) {
      renderRun();
      return;
    }
    let record;
    let points;
    let surface;
    try {
      [record, points, surface] = await Promise.all([api.run(id), api.points(id),
        api.surface(id).catch(noSurface)]);
    } catch (error) {
      if (token !== state.selection) return;
      renderRun();
      view.showViewMessage(error.message, 'error');
      return;
    }
    if (token !== state.selection) return;
    state.record = record;
    state.points = T.pointArrays(points);
    const hashGrasp = parseHash().grasp;
    state.view = defaultView(record, hashGrasp);
    state.follow = state.view?.kind !== 'grasp' || hashGrasp === null;
    debug.pointCount = state.points.count;
    view.hideViewMessage();
    view.showCloud(id, state.points, surface);
    view.updateSceneDebug();
    renderRun();
    comparison.renderCompareView();
    if (record.status === 'running') follow(id, token);
  }

  /** The grasp shown first: the top grasp the URL names (its listed rank), else the best one of
   * a finished run, else the newest generation's best. */
  function defaultView(record, grasp = null) {
    if (grasp !== null && grasp <= record.grasps.length) return { kind: 'grasp', rank: grasp - 1 };
    const last = record.generations.at(-1);
    if (record.status !== 'running' && record.grasps.length) return { kind: 'grasp', rank: 0 };
    return last ? { kind: 'generation', generation: last.generation } : null;
  }

  // -- live ------------------------------------------------------------------------------------
  function follow(id, token) {
    debug.live = true;
    state.stopFollowing = followRun(id, {
      onGeneration(generation) {
        if (token !== state.selection) return;
        state.record = T.withGeneration(state.record, generation);
        if (state.follow) state.view = { kind: 'generation', generation: generation.generation };
        renderProgress();
      },
      onStatus(row) {
        if (token !== state.selection) return;
        state.record = T.withRunRow(state.record, row);
        state.rows = state.rows.map((r) => (r.id === row.id ? row : r));
        runList.renderRunList();
        if (row.status === 'running') {
          details.renderInfo();
          return;
        }
        state.stopFollowing = null;
        finishLive(id, token);
      },
    });
  }

  async function finishLive(id, token) {
    let record;
    try {
      record = await api.run(id); // the result: grasps and any generation feedback missed
    } catch (error) {
      setMessage(error.message, true);
      return;
    }
    if (token !== state.selection) return;
    state.record = record;
    if (state.follow) state.view = defaultView(record);
    debug.live = false;
    renderRun();
    runList.refreshRuns();
  }

  // -- rendering one run --------------------------------------------------------------------------
  function renderRun() {
    details.renderInfo();
    details.renderGraspList();
    renderProgress();
    comparison.renderCompareOptions();
  }

  /** What changes with every generation: slider, charts, the shown grasp. */
  function renderProgress() {
    timeline.renderSlider();
    timeline.renderCharts();
    renderGrasp();
    details.renderInfo();
    updateControls();
  }

  function currentGrasp() {
    const { record, points, view: shown } = state;
    if (!record || !shown) return null;
    return shown.kind === 'grasp' ? T.graspOfRank(record, shown.rank)
      : T.graspOfGeneration(record, points, shown.generation);
  }

  function renderGrasp() {
    const grasp = currentGrasp();
    const model = state.record?.contact_model ?? {};
    const { scene } = view;
    if (scene && state.record) {
      scene.setGrasp(grasp, { halfAngleDeg: model.friction_half_angle_deg, coneEdges: model.cone_edges });
      debug.contactCount = scene.contactCount;
      debug.poseShown = scene.poseShown;
      renderHand(scene, grasp);
    }
    debug.grasp = grasp && { indices: grasp.indices, epsilon: grasp.epsilon, rank: grasp.rank,
      generation: grasp.generation, pose: grasp.pose };
    debug.view = state.view?.kind ?? null;
    debug.generation = timeline.sliderGeneration();
    view.renderCaption(grasp);
    for (const item of document.querySelectorAll('#grasp-list li')) {
      item.classList.toggle('selected', state.view?.kind === 'grasp' &&
        Number(item.dataset.rank) === state.view.rank);
    }
  }

  /** Draws the grasp's hand (none without one) at the grasp, or at the pre-grasp when
   * #show-pre-grasp is checked; the newest call wins over hands still loading. */
  let handToken = 0;
  async function renderHand(scene, grasp) {
    const token = ++handToken;
    const hand = grasp?.hand;
    if (!hand) {
      scene.setHand(null);
      Object.assign(debug, { handJoints: 0, handPreGrasp: false });
      return;
    }
    const preGrasp = document.querySelector('#show-pre-grasp')?.checked ?? false;
    const metresPerUnit = state.record?.frame?.unit === 'mm' ? 0.001 : 1;
    try {
      const { robot, joints, tipError } = await handOf(hand, { preGrasp, metresPerUnit });
      if (token !== handToken) return;
      scene.setHand(robot);
      Object.assign(debug, { handJoints: joints, handPreGrasp: preGrasp, handName: hand.hand, handTipError: tipError });
    } catch (error) {
      if (token === handToken) setMessage(`hand ${hand.hand}: ${error.message}`);
    }
  }

  /** Shows top grasp `rank` (0: the best) and keeps it in the URL. */
  function showGrasp(rank) {
    timeline.stopPlaying();
    state.view = { kind: 'grasp', rank };
    state.follow = false;
    timeline.renderSlider();
    timeline.renderCharts();
    renderGrasp();
    setHashGrasp(rank + 1);
  }

  /** Shows the top grasp the URL names (`grasp`: its listed rank) unless it is shown already. */
  function showHashGrasp(grasp) {
    if (grasp > (state.record.grasps?.length ?? 0)) return;
    if (state.view?.kind === 'grasp' && state.view.rank === grasp - 1) return;
    showGrasp(grasp - 1);
  }

  return { selectRun, renderRun, renderGrasp, currentGrasp, showGrasp, showHashGrasp };
}
