// Wiring: page state, the URL (#run=3&grasp=2&compare=5, #domain), polling, the live stream and
// the controls. Data shapes come from transforms.js, drawing from scene.js and chart.js.

import { api, ApiError, exportUrl, followRun } from './api.js';
import { drawChart } from './chart.js';
import { GraspScene, webglAvailable } from './scene.js';
import * as T from './transforms.js';

const RUNS_POLL_MS = 2000;
const SERVER_POLL_MS = 5000;
const GOAL_POLL_MS = 500;
const DOMAIN_POLL_MS = 1000;
const PLAY_STEP_MS = 350;
const CLICK_SLOP_PX = 5; // a press that moves further is an orbit, not a click
const COLORS = { run: '#5aa9ff', compare: '#ff9f43' };
const CHARTS = [
  { id: 'chart-best', key: 'best' },
  { id: 'chart-mean', key: 'mean' },
  { id: 'chart-unique', key: 'unique', integer: true },
];

const $ = (selector) => document.querySelector(selector);
const el = (tag, props = {}, ...children) => {
  const node = Object.assign(document.createElement(tag), props);
  node.append(...children);
  return node;
};

const state = {
  rows: [],
  rowsLoaded: false,
  runId: null,
  record: null,
  points: null,
  compareId: null,
  compareRecord: null,
  comparePoints: null,
  compareSelection: 0, // as `selection`, for the compared run
  linked: false, // the two views share one camera
  view: null, // {kind: 'grasp', rank} | {kind: 'generation', generation}
  follow: true, // the slider follows the newest generation
  note: '', // what the last click on the cloud found, under the caption
  stopFollowing: null,
  selection: 0, // bumps on every selection so late answers for an old one are dropped
  server: null,
  baseSchema: null, // GET /api/schema once it answered
  schema: null, // baseSchema with the uploaded objects (T.withUploads); the start form is built from it
  formFields: [], // T.formFields(schema): the start form's controls
  schemaLoading: false,
  objects: null, // GET /api/objects: built-in and uploaded objects, upload limits
  objectsText: '',
  objectsOff: false, // the server has no /api/objects: no uploads, not asked again
  objectsLoading: false,
  uploadedObject: null, // the object of the last upload, selected in the form once it is built
  pendingGoal: null,
  playTimer: null,
  page: 'runs', // or 'domain'
  domain: null, // T.domainView of the last GET /api/domain
  domainError: null,
  domainLoading: false,
  canceling: new Set(), // goal ids a Cancel was sent for
};

/** Scene state for tests and the curious (see web/README.md). */
const debug = {
  webgl: false, rendered: false, frames: 0, runId: null, status: null, live: false,
  pointCount: 0, contactCount: 0, poseShown: false, generation: null, view: null, grasp: null,
  surfaceShown: false, surfaceFaces: 0, pointsShown: false, hoveredPoint: null,
  chartPoints: 0, compareRunId: null, compareChartPoints: 0, compareView: null, runCount: 0,
  serverAvailable: null, servers: 0,
  formFields: null, // names of the start form's controls once built from /api/schema
  objectOptions: null, // the object select's values
  upload: null, // the last upload: {status: 'uploading' | 'done' | 'refused' | 'error', message, object}
  page: 'runs', domain: null, screenshot: null,
};
// Helpers for tests, not enumerable so that `{...window.__graspga}` stays plain data.
Object.defineProperties(debug, {
  screenOf: { value: (index) => scene?.screenOf(index) ?? null },
  pickAt: { value: (x, y) => scene?.pick(x, y) ?? null },
  camera: { value: (which = 'main') => (which === 'compare' ? compareScene : scene)?.cameraState() ?? null },
});
window.__graspga = debug;

const viewElement = $('#view');
const compareElement = $('#compare-view');
let scene = null;
let sceneRunId = null;
let compareScene = null;
let compareSceneRunId = null;

// -- 3D views ---------------------------------------------------------------------------------
function setupScene() {
  if (!webglAvailable()) {
    showViewMessage('WebGL 2 is not available in this browser, so the 3D view is off.\n' +
      'Runs, grasps and charts still work; enable hardware acceleration or use another browser ' +
      'to see the point cloud.', 'error', true);
    return;
  }
  try {
    scene = new GraspScene(viewElement, ({ frame }) => {
      debug.frames = frame;
      if (state.record && sceneRunId === state.runId) {
        debug.rendered = true;
        viewElement.dataset.rendered = String(state.runId);
      }
    });
    scene.controls.addEventListener('change', () => syncCamera(scene, compareScene));
    debug.webgl = true;
  } catch (error) {
    scene = null;
    showViewMessage(`The 3D view could not start: ${error.message}`, 'error', true);
    return;
  }
  setupPicking();
}

/** The second view, beside the first, for the compared run; made on first use. */
function ensureCompareScene() {
  if (compareScene || !scene) return compareScene;
  try {
    compareScene = new GraspScene(compareElement, () => {
      if (state.compareRecord && compareSceneRunId === state.compareId && debug.compareView) {
        debug.compareView.rendered = true;
        compareElement.dataset.rendered = String(state.compareId);
      }
    });
  } catch (error) {
    compareScene = null;
    showCompareMessage(`The second view could not start: ${error.message}`);
    return null;
  }
  compareScene.controls.addEventListener('change', () => syncCamera(compareScene, scene));
  compareScene.setNormalsVisible($('#show-normals').checked);
  compareScene.setConesVisible($('#show-cones').checked);
  compareScene.setSurfaceVisible($('#show-surface').checked);
  compareScene.setPointsVisible($('#show-points').checked);
  return compareScene;
}

const views = () => [scene, compareScene].filter(Boolean);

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
function showCompareMessage(text) {
  const box = $('#compare-message');
  box.textContent = text;
  box.hidden = !text;
}

function updateSceneDebug() {
  debug.surfaceShown = scene?.surfaceShown ?? false;
  debug.surfaceFaces = scene?.surfaceFaces ?? 0;
  debug.pointsShown = scene?.pointsShown ?? false;
}

/** A surface answer as arrays to draw, or null (a point set, none on disk, or a bad answer,
 * which the surface toggle's tooltip then tells). */
function surfaceOf(surface) {
  try {
    return { arrays: T.surfaceArrays(surface), message: surface?.message ?? '' };
  } catch (error) {
    return { arrays: null, message: error.message };
  }
}
const noSurface = (error) => ({ kind: 'unavailable', message: `no surface: ${error.message}` });

// -- run list ---------------------------------------------------------------------------------
async function refreshRuns() {
  let rows;
  try {
    rows = await api.runs();
  } catch (error) {
    $('#run-count').textContent = `(${error.message})`;
    return;
  }
  const changed = !state.rowsLoaded || JSON.stringify(rows) !== JSON.stringify(state.rows);
  state.rows = rows;
  state.rowsLoaded = true;
  if (changed) {
    renderRunList();
    renderCompareOptions();
    refreshCompareIfChanged();
  }
  checkPendingGoal();
  if (state.runId === null && !parseHash().run && rows.length) {
    navigate({ run: rows[0].id }, true);
  } else if (state.runId === null) {
    showViewMessage(rows.length ? 'Select a run from the list.'
      : 'No runs yet: see the hint on the left to make some.');
  }
}

function renderRunList() {
  const filter = $('#run-filter').value;
  const rows = T.filterRuns(state.rows, filter);
  const body = $('#run-list tbody');
  body.replaceChildren(...rows.map((row) => {
    const run = T.runSummary(row);
    const tr = el('tr', { className: [run.id === state.runId ? 'selected' : '',
      run.id === state.compareId ? 'compared' : ''].join(' ').trim() },
    el('td', { className: 'num', textContent: run.id }),
    el('td', { textContent: run.object }),
    el('td', { textContent: run.method }),
    el('td', {}, el('span', { className: `status ${run.status}`, textContent: run.status })),
    el('td', { className: 'num', textContent: T.formatEpsilon(run.bestEpsilon) }),
    el('td', { className: 'num', textContent: run.uniqueForceClosure ?? '—' }),
    el('td', { textContent: T.formatDate(run.created, { short: true }), title: T.formatDate(run.created) }));
    tr.dataset.runId = String(run.id);
    tr.addEventListener('click', () => navigate({ run: run.id, compare: state.compareId === run.id
      ? null : state.compareId, domain: false }));
    return tr;
  }));
  $('#run-count').textContent = state.rows.length === rows.length ? `(${rows.length})`
    : `(${rows.length} of ${state.rows.length})`;
  $('#empty-hint').hidden = state.rows.length > 0;
  $('#run-list').hidden = state.rows.length === 0;
  debug.runCount = rows.length;
}

// -- URL -> selection ----------------------------------------------------------------------------
const parseHash = () => T.parseHash(window.location.hash);

/** Changes the URL's selection (the keys of `changes`; another run drops the grasp), which then
 * selects it (hashchange -> applyHash). */
function navigate(changes, replace = false) {
  const current = parseHash();
  const next = { ...current, ...changes };
  if (next.run !== current.run && !('grasp' in changes)) next.grasp = null;
  const hash = T.formatHash(next);
  if (hash === window.location.hash) return;
  if (replace) {
    window.history.replaceState(null, '', hash || window.location.pathname);
    applyHash();
  } else {
    window.location.hash = hash; // -> hashchange -> applyHash
  }
}

/** Keeps the shown top grasp in the URL (its rank as listed, null for none) without a history
 * entry per click: the selection is already shown. */
function setHashGrasp(grasp) {
  const hash = T.formatHash({ ...parseHash(), grasp });
  if (hash !== window.location.hash) window.history.replaceState(null, '', hash || window.location.pathname);
}

function applyHash() {
  const { run, grasp, compare, domain } = parseHash();
  showPage(domain ? 'domain' : 'runs');
  if (run !== state.runId) selectRun(run);
  else if (state.record && grasp !== null) showHashGrasp(grasp);
  if (compare !== state.compareId) selectCompare(compare);
}

function showHashGrasp(grasp) {
  if (grasp > (state.record.grasps?.length ?? 0)) return;
  if (state.view?.kind === 'grasp' && state.view.rank === grasp - 1) return;
  showGrasp(grasp - 1);
}

async function selectRun(id) {
  const token = ++state.selection;
  state.stopFollowing?.();
  state.stopFollowing = null;
  stopPlaying();
  Object.assign(state, { runId: id, record: null, points: null, view: null, follow: true, note: '',
    linked: false });
  Object.assign(debug, { runId: id, rendered: false, live: false, status: null, pointCount: 0,
    contactCount: 0, poseShown: false, grasp: null, generation: null, view: null, hoveredPoint: null });
  delete viewElement.dataset.rendered;
  renderRunList();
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
    showViewMessage(error.message, 'error');
    return;
  }
  if (token !== state.selection) return;
  state.record = record;
  state.points = T.pointArrays(points);
  const hashGrasp = parseHash().grasp;
  state.view = defaultView(record, hashGrasp);
  state.follow = state.view?.kind !== 'grasp' || hashGrasp === null;
  debug.pointCount = state.points.count;
  hideViewMessage();
  if (scene) {
    scene.setCloud(state.points.positions, state.points.normals);
    const { arrays, message } = surfaceOf(surface);
    scene.setSurface(arrays);
    renderSurfaceToggle(arrays, message);
    sceneRunId = id;
  }
  updateSceneDebug();
  renderRun();
  renderCompareView();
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

function renderSurfaceToggle(arrays, message) {
  const toggle = $('#show-surface');
  toggle.disabled = !arrays;
  toggle.parentElement.title = arrays ? `the object's surface: ${arrays.faceCount} faces`
    : message || 'this object has no surface (a point set)';
}

// -- compared run --------------------------------------------------------------------------------
/** Selects the compared run: its curves over the charts, and its cloud and best grasp in a
 * second view. `refresh`: the same run again (its row changed), keep the view's camera. */
async function selectCompare(id, { refresh = false } = {}) {
  const token = ++state.compareSelection;
  const same = refresh && id === state.compareId && compareSceneRunId === id;
  state.compareId = id;
  debug.compareRunId = id;
  if (!same) {
    Object.assign(state, { compareRecord: null, comparePoints: null, linked: false });
    compareSceneRunId = null;
    delete compareElement.dataset.rendered;
    debug.compareView = id === null ? null : { runId: id, rendered: false, linked: false };
    showCompareView(id !== null && scene !== null);
  }
  renderRunList();
  renderCompareOptions();
  if (id !== null) {
    try {
      const record = await api.run(id);
      if (token === state.compareSelection) state.compareRecord = record;
    } catch (error) {
      if (token === state.compareSelection) setMessage(`compare: ${error.message}`, true);
    }
  }
  if (token !== state.compareSelection) return;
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
  compareElement.hidden = !shown;
  if (shown) ensureCompareScene();
  if (scene && state.record) {
    scene.resize();
    scene.fit();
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
    if (token === state.compareSelection) showCompareMessage(error.message);
    return;
  }
  if (token !== state.compareSelection) return;
  showCompareMessage('');
  state.comparePoints = T.pointArrays(points);
  view.setCloud(state.comparePoints.positions, state.comparePoints.normals);
  view.setSurface(surfaceOf(surface).arrays);
  compareSceneRunId = id;
  renderCompareView();
}

/** The compared run's best grasp, its caption, and whether its camera follows the first. */
function renderCompareView() {
  const record = state.compareRecord;
  if (state.compareId === null || !record) return;
  const wasLinked = state.linked;
  const linked = T.camerasLinked(state.record, record);
  state.linked = linked && Boolean(scene && compareScene) && compareSceneRunId === state.compareId &&
    sceneRunId === state.runId && state.record !== null;
  if (debug.compareView) debug.compareView.linked = linked;
  let grasp = null;
  if (compareScene && compareSceneRunId === state.compareId) {
    const model = record.contact_model ?? {};
    const last = record.generations.at(-1)?.generation;
    grasp = T.graspOfRank(record, 0) ?? T.graspOfGeneration(record, state.comparePoints, last);
    compareScene.setGrasp(grasp, { halfAngleDeg: model.friction_half_angle_deg, coneEdges: model.cone_edges });
    if (state.linked && !wasLinked) compareScene.copyCamera(scene);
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

let compareRowText = '';
function refreshCompareIfChanged() {
  const row = state.rows.find((r) => r.id === state.compareId);
  const text = JSON.stringify(row ?? null);
  if (row && compareRowText && text !== compareRowText) selectCompare(state.compareId, { refresh: true });
  compareRowText = text;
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
      renderRunList();
      if (row.status === 'running') {
        renderInfo();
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
  refreshRuns();
}

// -- rendering one run ----------------------------------------------------------------------------
function renderRun() {
  renderInfo();
  renderGraspList();
  renderProgress();
  renderCompareOptions();
}

/** What changes with every generation: slider, charts, the shown grasp. */
function renderProgress() {
  renderSlider();
  renderCharts();
  renderGrasp();
  renderInfo();
  updateControls();
}

function currentGrasp() {
  const { record, points, view } = state;
  if (!record || !view) return null;
  return view.kind === 'grasp' ? T.graspOfRank(record, view.rank)
    : T.graspOfGeneration(record, points, view.generation);
}

function sliderGeneration() {
  const generations = state.record?.generations ?? [];
  if (state.view?.kind === 'generation') return state.view.generation;
  return generations.at(-1)?.generation ?? null;
}

function renderGrasp() {
  const grasp = currentGrasp();
  const model = state.record?.contact_model ?? {};
  if (scene && state.record) {
    scene.setGrasp(grasp, { halfAngleDeg: model.friction_half_angle_deg, coneEdges: model.cone_edges });
    debug.contactCount = scene.contactCount;
    debug.poseShown = scene.poseShown;
  }
  debug.grasp = grasp && { indices: grasp.indices, epsilon: grasp.epsilon, rank: grasp.rank,
    generation: grasp.generation, pose: grasp.pose };
  debug.view = state.view?.kind ?? null;
  debug.generation = sliderGeneration();
  renderCaption(grasp);
  for (const item of document.querySelectorAll('#grasp-list li')) {
    item.classList.toggle('selected', state.view?.kind === 'grasp' &&
      Number(item.dataset.rank) === state.view.rank);
  }
}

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

function renderInfo() {
  const { record } = state;
  const info = $('#run-info');
  renderExportLinks();
  if (!record) {
    info.replaceChildren(el('dt', { textContent: '—' }), el('dd', { textContent: 'select a run' }));
    debug.status = null;
    return;
  }
  const model = record.contact_model;
  const search = record.search;
  const entries = [
    ['Object', `${record.object.name}${record.object.source ? ` (${record.object.source})` : ''}`],
    ['Points', record.object.num_points],
    ['Method', `${search.method} · seed ${search.seed ?? '—'}`],
    ['Search', `${search.population ?? '—'} × ${search.generations ?? '—'} generations`],
    ['Friction', `${model.friction_half_angle_deg}° (μ ${T.frictionCoefficient(model.friction_half_angle_deg).toFixed(3)}), ${model.cone_edges ?? '—'} edges`],
    ['Metric', model.metric ?? '—'],
    ['Hand', T.handText(record)],
    ['Frame', T.frameText(record)],
    ['Status', record.message ? `${record.status}: ${record.message}` : record.status],
    ['Evaluations', record.evaluations],
    ['Unique FC', record.unique_force_closure],
    ['Best ε', T.formatEpsilon(record.grasps[0]?.epsilon ?? record.generations.at(-1)?.best_epsilon)],
    ['Elapsed', record.elapsed_s === null || record.elapsed_s === undefined ? '—' : `${record.elapsed_s.toFixed(2)} s`],
    ['Created', T.formatDate(record.created_at)],
  ];
  if (record.goal_id) entries.push(['Goal', record.goal_id]);
  info.replaceChildren(...entries.flatMap(([term, value]) => [
    el('dt', { textContent: term }), el('dd', { textContent: String(value ?? '—') })]));
  debug.status = record.status;
}

/** Download links for the selected run's export, as `graspga export` writes it. */
let exportRunId;
function renderExportLinks() {
  const id = state.record ? state.runId : null;
  if (id === exportRunId) return;
  exportRunId = id;
  const box = $('#export-links');
  box.hidden = id === null;
  box.replaceChildren(...(id === null ? [] : ['Export ', ...T.EXPORT_FORMATS.map(({ format, label, extension }) =>
    el('a', { href: exportUrl(id, format), download: T.exportFileName(id, extension), textContent: label,
      title: `graspga export ${id} --format ${format}` }))]));
  $('#save-png').disabled = id === null || !scene;
}

function renderGraspList() {
  const grasps = state.record?.grasps ?? [];
  const list = $('#grasp-list');
  if (!state.record) {
    list.replaceChildren();
    return;
  }
  if (!grasps.length) {
    const { status } = state.record;
    list.replaceChildren(el('li', { className: 'muted', textContent: status === 'running'
      ? 'grasps arrive with the result'
      : status === 'succeeded' ? 'no force-closure grasp found' : `no grasps recorded (${status})` }));
    return;
  }
  list.replaceChildren(...grasps.map((grasp, rank) => {
    const item = el('li', {},
      el('span', { textContent: `${rank + 1}. ε ${T.formatEpsilon(grasp.epsilon)}` }),
      el('span', { className: 'indices', textContent: grasp.indices.join(' ') }));
    item.dataset.rank = String(rank);
    item.addEventListener('click', () => {
      state.note = '';
      showGrasp(rank);
    });
    return item;
  }));
}

/** Shows top grasp `rank` (0: the best) and keeps it in the URL. */
function showGrasp(rank) {
  stopPlaying();
  state.view = { kind: 'grasp', rank };
  state.follow = false;
  renderSlider();
  renderCharts();
  renderGrasp();
  setHashGrasp(rank + 1);
}

function renderSlider() {
  const slider = $('#generation-slider');
  const generations = state.record?.generations ?? [];
  const g = sliderGeneration();
  slider.disabled = generations.length < 2;
  $('#play').disabled = generations.length < 2;
  slider.max = String(generations.at(-1)?.generation ?? 0);
  slider.value = String(g ?? 0);
  const entry = generations.find((x) => x.generation === g);
  $('#generation-label').textContent = entry
    ? `generation ${g} / ${state.record.search.generations ?? generations.at(-1).generation} · ` +
      `best ε ${T.formatEpsilon(entry.best_epsilon)}`
    : '—';
}

function renderCharts() {
  const primary = T.chartSeries(state.record);
  const other = state.compareRecord && state.compareId !== state.runId
    ? T.chartSeries(state.compareRecord) : null;
  const marker = sliderGeneration();
  let drawn = 0;
  for (const chart of CHARTS) {
    const canvas = document.getElementById(chart.id);
    const series = [{ color: COLORS.run, points: primary[chart.key] }];
    if (other) series.push({ color: COLORS.compare, dashed: true, points: other[chart.key] });
    const count = drawChart(canvas, { title: canvas.dataset.title, series, marker,
      integer: chart.integer });
    if (chart.key === 'best') drawn = count;
  }
  debug.chartPoints = state.record ? drawn : 0;
  debug.compareChartPoints = other ? other.best.length : 0;
  const label = (record) => `#${record.id} ${record.object.name} · ${record.search.method}`;
  const entries = [];
  if (state.record) entries.push([COLORS.run, false, label(state.record)]);
  if (other) entries.push([COLORS.compare, true, label(state.compareRecord)]);
  $('#chart-legend').replaceChildren(...entries.map(([color, dashed, text]) => el('span', {},
    el('span', { className: `legend-line${dashed ? ' dashed' : ''}`, style: `border-color:${color}` }),
    text)));
}

function renderCompareOptions() {
  const select = $('#compare-select');
  const candidates = state.record ? T.compareCandidates(state.rows, state.record) : [];
  select.replaceChildren(el('option', { value: '', textContent: 'none' }),
    ...candidates.map((row) => el('option', { value: String(row.id),
      textContent: `#${row.id} ${row.object_name} · ${row.method} · ${row.status}` })));
  select.value = state.compareId === null ? '' : String(state.compareId);
  select.disabled = !state.record;
}

// -- hovering and clicking the cloud ---------------------------------------------------------------
function setupPicking() {
  const canvas = scene.renderer.domElement;
  let press = null;
  let pending = null;
  canvas.addEventListener('pointerdown', (event) => {
    press = { x: event.clientX, y: event.clientY, button: event.button };
    hover(null);
  });
  canvas.addEventListener('pointerup', (event) => {
    const click = press && press.button === 0 &&
      Math.hypot(event.clientX - press.x, event.clientY - press.y) < CLICK_SLOP_PX;
    press = null;
    if (click) pickAt(event.clientX, event.clientY);
  });
  canvas.addEventListener('pointermove', (event) => {
    if (event.buttons) return; // orbiting: no picking per move
    const waiting = pending !== null;
    pending = { x: event.clientX, y: event.clientY };
    if (waiting) return;
    requestAnimationFrame(() => {
      const { x, y } = pending;
      pending = null;
      hover({ x, y });
    });
  });
  canvas.addEventListener('pointerleave', () => {
    pending = null;
    hover(null);
  });
}

/** The point under the cursor (`at`: client coordinates, null: none): marked, and its index,
 * position and normal in a tooltip beside the cursor. */
function hover(at) {
  const hit = at && state.points && scene ? scene.pick(at.x, at.y) : null;
  const index = hit?.index ?? null;
  debug.hoveredPoint = index;
  scene?.setHover(index);
  const tip = $('#point-tooltip');
  if (index === null) {
    tip.hidden = true;
    viewElement.classList.remove('picking');
    return;
  }
  viewElement.classList.add('picking');
  const lines = T.pointText(T.pointInfo(state.points, index));
  const rank = T.bestGraspWith(state.record, index);
  lines.push(hit.contact ? 'a contact of the shown grasp' : '',
    rank === null ? 'no top grasp uses it' : `click: top grasp #${rank + 1}, the best one using it`);
  tip.replaceChildren(...lines.filter(Boolean).map((line, i) => el('div', { className: i ? 'sub' : '',
    textContent: line })));
  tip.hidden = false;
  const box = viewElement.getBoundingClientRect();
  const left = Math.min(at.x - box.left + 14, box.width - tip.offsetWidth - 6);
  const top = Math.min(at.y - box.top + 14, box.height - tip.offsetHeight - 6);
  tip.style.left = `${Math.max(0, left)}px`;
  tip.style.top = `${Math.max(0, top)}px`;
}

/** A click on the cloud: the best top grasp using the contact or point under the cursor. */
function pickAt(x, y) {
  if (!state.record || !scene) return;
  const hit = scene.pick(x, y);
  if (!hit) return;
  const rank = T.bestGraspWith(state.record, hit.index);
  if (rank === null) {
    state.note = state.record.grasps.length ? `no top grasp uses point ${hit.index}`
      : `point ${hit.index}: this run has no top grasps ${state.record.status === 'running' ? 'yet' : ''}`.trim();
    renderCaption(currentGrasp());
    return;
  }
  state.note = `point ${hit.index}: top grasp #${rank + 1} is the best one using it`;
  showGrasp(rank);
  hover({ x, y });
}

// -- generation replay ---------------------------------------------------------------------------
function showGeneration(generation) {
  const last = state.record?.generations.at(-1)?.generation;
  state.view = { kind: 'generation', generation };
  state.follow = generation === last;
  state.note = '';
  renderSlider();
  renderCharts();
  renderGrasp();
  setHashGrasp(null);
}

function stopPlaying() {
  clearInterval(state.playTimer);
  state.playTimer = null;
  $('#play').textContent = '▶';
}

function togglePlay() {
  if (state.playTimer) {
    stopPlaying();
    return;
  }
  const generations = state.record?.generations ?? [];
  if (generations.length < 2) return;
  let g = sliderGeneration();
  if (g >= generations.at(-1).generation) g = generations[0].generation - 1;
  $('#play').textContent = '❚❚';
  state.playTimer = setInterval(() => {
    const next = state.record.generations.find((entry) => entry.generation > g);
    if (!next) {
      stopPlaying();
      return;
    }
    g = next.generation;
    showGeneration(g);
  }, PLAY_STEP_MS);
}

// -- PNG of the view ----------------------------------------------------------------------------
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

// -- uploading objects ---------------------------------------------------------------------------
/** GET /api/objects: the built-in and uploaded objects for the object select, and what an
 * upload may be. A server without it gets no uploads (and is not asked again). */
async function loadObjects() {
  if (state.objectsOff || state.objectsLoading) return;
  state.objectsLoading = true;
  let objects;
  try {
    objects = await api.objects();
  } catch (error) {
    if (error instanceof ApiError && (error.status === 404 || error.status === 405)) {
      state.objectsOff = true;
      renderUploadControls(`This server takes no uploads (${error.message}).`);
    }
    return;
  } finally {
    state.objectsLoading = false;
  }
  setObjects(objects);
}

function setObjects(objects) {
  const text = JSON.stringify(objects);
  if (text === state.objectsText) return;
  state.objectsText = text;
  state.objects = objects;
  applyUploads();
  renderUploadControls();
}

/** The uploaded objects as choices of the start form's object (its other controls are kept). */
function applyUploads() {
  if (!state.baseSchema) return;
  state.schema = T.withUploads(state.baseSchema, state.objects);
  state.formFields = T.formFields(state.schema);
  renderObjectSelect();
}

function renderObjectSelect(value = null) {
  const select = formControl('object');
  const field = state.formFields.find((entry) => entry.name === 'object');
  if (!select || !field) return;
  const keep = value ?? state.uploadedObject ?? select.value;
  state.uploadedObject = null;
  select.replaceChildren(...field.options.map((option, i) => el('option', { value: option,
    textContent: field.labels[i] })));
  select.value = field.options.includes(keep) ? keep : field.default;
  select.title = field.title;
  debug.objectOptions = [...field.options];
}

function renderUploadControls(off = '') {
  const extensions = state.objects?.extensions;
  const input = $('#upload-input');
  if (Array.isArray(extensions) && extensions.length) input.accept = extensions.join(',');
  const button = $('#upload-button');
  button.disabled = Boolean(off);
  const limit = state.objects?.max_upload_bytes;
  button.title = off || `a mesh or point file${Array.isArray(extensions) ? ` (${extensions.join(' ')})` : ''}` +
    `${Number.isInteger(limit) ? `, at most ${formatBytes(limit)}` : ''}; or drop it on the view`;
  $('#upload-hint').textContent = off || 'or drop a mesh or point file on the view';
}

const formatBytes = (bytes) => (bytes >= 1 << 20 ? `${(bytes / (1 << 20)).toFixed(1)} MiB`
  : bytes >= 1024 ? `${(bytes / 1024).toFixed(1)} KiB` : `${bytes} bytes`);

function reportUpload(status, message, object = null) {
  debug.upload = { status, message, object };
  setMessage(message, status === 'refused' || status === 'error');
}

/** Sends a file to POST /api/objects; once stored it is an object of the form, selected. A file
 * the server would refuse by its type or size is not sent; one its readers refuse gets their
 * message. */
async function uploadFile(file) {
  if (state.objectsOff) return;
  const problem = T.uploadProblem(file, state.objects);
  if (problem) {
    reportUpload('refused', problem);
    return;
  }
  reportUpload('uploading', `Uploading ${file.name} (${formatBytes(file.size)})…`);
  let answer;
  try {
    answer = await api.uploadObject(file);
  } catch (failure) {
    reportUpload('error', failure.message);
    return;
  }
  const entry = answer.data;
  const uploaded = [entry, ...(state.objects?.uploaded ?? []).filter((other) => other.object !== entry.object)];
  state.uploadedObject = entry.object;
  setObjects({ ...(state.objects ?? { builtin: [] }), uploaded });
  renderObjectSelect(entry.object);
  reportUpload('done', T.uploadedText(entry, answer.status === 200), entry.object);
  loadObjects(); // the server's own list, with what others uploaded
}

async function uploadFiles(files) {
  for (const file of files) await uploadFile(file);
}

/** Files dragged anywhere over the page can be dropped on it (the view shows where). */
function setupDropZone() {
  const zone = $('#drop-zone');
  const hasFiles = (event) => [...(event.dataTransfer?.types ?? [])].includes('Files');
  let depth = 0;
  window.addEventListener('dragenter', (event) => {
    if (!hasFiles(event) || state.objectsOff) return;
    depth += 1;
    zone.hidden = false;
  });
  window.addEventListener('dragleave', (event) => {
    if (!hasFiles(event)) return;
    depth = Math.max(0, depth - 1);
    if (depth === 0) zone.hidden = true;
  });
  window.addEventListener('dragover', (event) => {
    if (!hasFiles(event)) return;
    event.preventDefault(); // a drop here, not the browser opening the file
    event.dataTransfer.dropEffect = state.objectsOff ? 'none' : 'copy';
  });
  window.addEventListener('drop', (event) => {
    if (!hasFiles(event)) return;
    event.preventDefault();
    depth = 0;
    zone.hidden = true;
    uploadFiles([...event.dataTransfer.files]);
  });
  $('#upload-button').addEventListener('click', () => $('#upload-input').click());
  $('#upload-input').addEventListener('change', (event) => {
    const files = [...event.target.files];
    event.target.value = ''; // the same file again is a new change
    uploadFiles(files);
  });
}

// -- starting and canceling runs ----------------------------------------------------------------
function setMessage(text, error = false) {
  const message = $('#start-message');
  message.textContent = text;
  message.classList.toggle('error', error);
}

/** A start-form control: the control of `name` in #start-form, or null. */
const formControl = (name) => {
  const control = $('#start-form').elements.namedItem(name);
  return control instanceof Element ? control : null;
};

/** One labelled control from a T.formFields entry. A text or tuples control is checked as it
 * is typed: a bad value is marked and its message shown, before any Start. */
function fieldControl(field) {
  const control = field.kind === 'select'
    ? el('select', { name: field.name }, ...field.options.map((value, i) => el('option', { value,
      textContent: field.labels[i] })))
    : el('input', { name: field.name, type: field.kind === 'number' ? 'number' : 'text' });
  if (field.kind === 'number') {
    control.step = field.step;
    if (field.min !== null) control.min = String(field.min);
    if (field.max !== null) control.max = String(field.max);
  }
  if (field.kind === 'tuples') {
    Object.assign(control, { placeholder: field.placeholder, spellcheck: false, autocomplete: 'off' });
  }
  if (field.maxLength) control.maxLength = field.maxLength;
  control.value = field.default;
  if (field.kind === 'tuples' || field.kind === 'text') {
    control.addEventListener('input', () => {
      const error = T.fieldError(field.name, control.value, state.schema);
      control.classList.toggle('invalid', error !== null);
      control.setAttribute('aria-invalid', String(error !== null));
      if (error) setMessage(error, true);
      else if ($('#start-message').classList.contains('error')) setMessage('');
    });
  }
  return el('label', { title: field.title, className: field.kind === 'tuples' ? 'wide' : '' },
    `${field.label} `, control);
}

/** Builds the start form from GET /api/schema; until that answers (it is retried with the
 * service status) the panel says why there is no form, and the rest of the page works. */
async function loadSchema() {
  if (state.baseSchema || state.schemaLoading) return;
  state.schemaLoading = true;
  let schema;
  let fields;
  try {
    schema = await api.schema();
    fields = T.formFields(T.withUploads(schema, state.objects));
  } catch (error) {
    const reason = error.message.replace(/^GET \/api\/schema: /, '');
    $('#start-fields').replaceChildren(el('p', { className: 'message error',
      textContent: `No run form: GET /api/schema failed (${reason}).\n` +
        `Recorded runs can still be viewed; retrying every ${SERVER_POLL_MS / 1000} s.` }));
    return;
  } finally {
    state.schemaLoading = false;
  }
  state.baseSchema = schema;
  state.schema = T.withUploads(schema, state.objects);
  state.formFields = fields;
  $('#start-fields').replaceChildren(...fields.map(fieldControl));
  renderObjectSelect();
  debug.formFields = fields.map((field) => field.name);
  updateControls();
}

function setupStartForm() {
  const form = $('#start-form');
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    if (!state.schema) return;
    const values = Object.fromEntries(state.formFields.map(({ name }) => [name,
      formControl(name)?.value]));
    const { body, error, field } = T.startParameters(values, state.schema);
    if (error) {
      setMessage(error, true);
      formControl(field)?.focus();
      return;
    }
    const object = formControl('object');
    const objectName = object?.selectedOptions?.[0]?.textContent ?? body.object;
    $('#start-button').disabled = true;
    try {
      const { goal_id: goalId } = await api.startRun(body);
      state.pendingGoal = goalId;
      setMessage(`Starting ${body.method ?? 'a run'} on ${objectName} (goal ${goalId.slice(0, 8)})…`);
      pollGoal(goalId);
    } catch (failure) {
      setMessage(failure.message, true);
      if (failure instanceof ApiError && failure.field) formControl(failure.field)?.focus();
    }
    updateControls();
  });
  $('#cancel-button').addEventListener('click', async () => {
    const id = state.runId;
    $('#cancel-button').disabled = true;
    try {
      await api.cancelRun(id);
      setMessage(`Cancel sent to run #${id}.`);
    } catch (failure) {
      setMessage(failure.message, true);
      updateControls();
    }
  });
}

/** A run started here shows up in /api/runs once its planner records it; if the planner exits
 * first, say why. */
async function pollGoal(goalId) {
  while (state.pendingGoal === goalId) {
    await new Promise((resolve) => setTimeout(resolve, GOAL_POLL_MS));
    let goal;
    try {
      goal = await api.goal(goalId);
    } catch (error) {
      setMessage(error.message, true);
      break;
    }
    if (goal.run_id !== null) {
      await refreshRuns();
    } else if (!goal.running) {
      setMessage(`The planner exited with status ${goal.returncode} before recording the run.` +
        `${goal.stderr ? `\n${goal.stderr}` : ''}`, true);
      break;
    }
  }
  if (state.pendingGoal === goalId) state.pendingGoal = null;
  updateControls();
}

function checkPendingGoal() {
  if (!state.pendingGoal) return;
  const row = state.rows.find((r) => r.goal_id === state.pendingGoal);
  if (!row) return;
  state.pendingGoal = null;
  setMessage(`Started run #${row.id}.`);
  navigate({ run: row.id });
  updateControls();
}

async function refreshServer() {
  try {
    state.server = await api.server();
  } catch (error) {
    state.server = { available: false, message: error.message };
  }
  const { available, domain, action_name: action, message } = state.server;
  const badge = $('#server-status');
  const count = state.server.servers?.length ?? 0;
  badge.textContent = available
    ? `planning service: domain ${domain}${count > 1 ? `, ${count} servers` : ''}` : 'no planning service';
  badge.className = `badge ${available ? 'ok' : 'off'}`;
  badge.title = available ? `${action} on DDS domain ${domain}` : message;
  $('#service-message').textContent = available ? ''
    : `Starting runs needs a grasp-planning service: ${message}`;
  debug.serverAvailable = available;
  renderServers(available ? state.server.servers ?? [] : []);
  updateControls();
  loadSchema(); // again, if it failed before
  loadObjects(); // and what others uploaded since
}

/** The servers on the domain, as they advertise themselves: id, host, workers, running, queue. */
function renderServers(servers) {
  $('#servers-panel').hidden = servers.length === 0;
  $('#server-count').textContent = servers.length ? `(${servers.length})` : '';
  const body = $('#server-list tbody');
  body.replaceChildren(...servers.map((s) => {
    const row = document.createElement('tr');
    const cells = [s.id.slice(0, 13), s.host, s.workers, s.running.length, `${s.queued.length}/${s.max_queued}`];
    for (const value of cells) {
      const cell = document.createElement('td');
      cell.textContent = String(value);
      row.append(cell);
    }
    row.title = `server ${s.id} (pid ${s.pid})${s.accepting ? '' : ', shutting down'}`;
    return row;
  }));
  debug.servers = servers.length;
}

function updateControls() {
  const available = state.server?.available === true;
  $('#start-button').disabled = !available || state.schema === null || state.pendingGoal !== null;
  for (const control of $('#start-form').elements) {
    if (control.id !== 'cancel-button' && control.id !== 'start-button') control.disabled = !available;
  }
  $('#cancel-button').disabled = state.record?.status !== 'running';
}

// -- the Domain page ---------------------------------------------------------------------------
/** Shows the runs (3D view, timeline, charts) or, over them, the Domain page. */
function showPage(page) {
  if (state.page === page) return;
  state.page = page;
  debug.page = page;
  $('#domain-page').hidden = page !== 'domain';
  for (const tab of document.querySelectorAll('#tabs button')) {
    tab.setAttribute('aria-selected', String(tab.dataset.page === page));
  }
  if (page === 'domain') refreshDomain();
}

async function refreshDomain() {
  if (state.page !== 'domain' || state.domainLoading) return;
  state.domainLoading = true;
  try {
    state.domain = T.domainView(await api.domain());
    state.domainError = null;
  } catch (error) {
    state.domainError = error.message;
  } finally {
    state.domainLoading = false;
  }
  renderDomain();
}

function setDomainMessage(text, error = false) {
  const box = $('#domain-message');
  box.textContent = text;
  box.classList.toggle('error', error);
}

function renderDomain() {
  const view = state.domain;
  $('#domain-status').textContent = state.domainError ? `GET /api/domain failed: ${state.domainError}`
    : view ? `DDS domain ${view.domain ?? '—'} · ${view.actionName}${view.watching ? ' · watching' : ''}` +
      `${view.message ? ` · ${view.message}` : ''}` : 'loading…';
  $('#domain-status').classList.toggle('error', Boolean(state.domainError));
  if (!view) return;
  $('#domain-server-list tbody').replaceChildren(...view.servers.map((server) => el('tr', {
    title: `server ${server.id} (pid ${server.pid})${server.accepting ? '' : ', shutting down'}` },
  ...[server.short, server.host, server.workers, server.running, server.queued,
    server.accepting ? 'yes' : 'no'].map((value) => el('td', { textContent: String(value) })))));
  $('#domain-servers-empty').hidden = view.servers.length > 0;
  renderGoalRows(view.goals);
  $('#domain-goals-empty').hidden = view.goals.length > 0;
  for (const id of state.canceling) {
    if (!view.goals.some((goal) => goal.goalId === id)) state.canceling.delete(id);
  }
  debug.domain = { servers: view.servers.map((server) => server.id),
    goals: view.goals.map(({ goalId, status, generation, generations, startedHere, runId, server }) =>
      ({ goalId, status, generation, generations, startedHere, runId, server })) };
}

/** The goal rows, updated in place (a row per goal id), so a Cancel button under the pointer
 * stays the same button across polls. */
function renderGoalRows(goals) {
  const body = $('#domain-goal-list tbody');
  const rows = new Map([...body.children].map((row) => [row.dataset.goalId, row]));
  const ordered = goals.map((goal) => {
    const row = rows.get(goal.goalId) ?? goalRow(goal);
    rows.delete(goal.goalId);
    updateGoalRow(row, goal);
    return row;
  });
  for (const row of rows.values()) row.remove();
  body.replaceChildren(...ordered);
}

function goalRow(goal) {
  const cell = (name) => el('td', { className: name });
  const row = el('tr', {}, cell('goal'), cell('num run'), cell('object'), cell('method'), cell('state'),
    el('td', { className: 'progress' }, el('div', { className: 'bar' }, el('span')), el('span', { className: 'text' })),
    cell('num epsilon'), cell('num unique'), cell('server'), cell('actions'));
  row.dataset.goalId = goal.goalId;
  row.addEventListener('click', (event) => {
    const runId = row.dataset.runId ? Number(row.dataset.runId) : null;
    if (event.target.closest('button') || runId === null) return;
    navigate({ run: runId, domain: false });
  });
  return row;
}

function updateGoalRow(row, goal) {
  const set = (name, text) => {
    const cell = row.querySelector(`td.${name}`);
    if (cell.textContent !== String(text)) cell.textContent = String(text);
  };
  set('goal', goal.short);
  set('run', goal.runId === null ? '—' : `#${goal.runId}`);
  set('object', goal.object);
  set('method', goal.method);
  const status = row.querySelector('td.state');
  if (status.textContent !== goal.status) {
    status.replaceChildren(el('span', { className: `status ${goal.status}`, textContent: goal.status }));
  }
  row.querySelector('.bar span').style.width = `${Math.round(100 * (goal.progress ?? 0))}%`;
  row.querySelector('.progress .text').textContent = goal.progressText;
  set('epsilon', goal.bestEpsilon);
  set('unique', goal.unique);
  set('server', goal.server);
  row.title = `goal ${goal.goalId}${goal.startedHere ? ', started by this viewer' : ''}` +
    `${goal.runId !== null ? ` · run #${goal.runId}: click to open it` : ''}`;
  row.classList.toggle('openable', goal.runId !== null);
  if (goal.runId !== null) row.dataset.runId = String(goal.runId);
  else delete row.dataset.runId;
  const actions = row.querySelector('td.actions');
  let button = actions.querySelector('button');
  if (goal.startedHere && !button) {
    button = el('button', { type: 'button', className: 'cancel-goal', textContent: 'Cancel' });
    button.addEventListener('click', () => cancelGoal(goal.goalId, button));
    actions.replaceChildren(button);
    actions.title = '';
  } else if (!goal.startedHere && button) {
    button.remove();
    button = null;
  }
  if (button) button.disabled = state.canceling.has(goal.goalId) || goal.status === 'canceling';
  if (!goal.startedHere && actions.textContent !== '—') {
    actions.textContent = '—';
    actions.title = 'started elsewhere: cancel it where it was started';
  }
}

async function cancelGoal(goalId, button) {
  state.canceling.add(goalId);
  button.disabled = true;
  try {
    const answer = await api.cancelGoal(goalId);
    setDomainMessage(`Cancel sent to goal ${goalId.slice(0, 8)}` +
      `${Number.isInteger(answer?.run_id) ? ` (run #${answer.run_id})` : ''}.`);
  } catch (failure) {
    state.canceling.delete(goalId);
    button.disabled = false;
    setDomainMessage(failure.message, true);
  }
}

// -- start ------------------------------------------------------------------------------------
function main() {
  setupScene();
  setupStartForm();
  setupDropZone();
  $('#run-filter').addEventListener('input', renderRunList);
  $('#show-normals').addEventListener('change', (e) => views().forEach((view) => view.setNormalsVisible(e.target.checked)));
  $('#show-cones').addEventListener('change', (e) => views().forEach((view) => view.setConesVisible(e.target.checked)));
  $('#show-surface').addEventListener('change', (e) => {
    views().forEach((view) => view.setSurfaceVisible(e.target.checked));
    updateSceneDebug();
  });
  $('#show-points').addEventListener('change', (e) => {
    views().forEach((view) => view.setPointsVisible(e.target.checked));
    updateSceneDebug();
  });
  $('#fit-view').addEventListener('click', () => {
    scene?.fit();
    if (!state.linked) compareScene?.fit();
  });
  $('#save-png').addEventListener('click', savePng);
  $('#generation-slider').addEventListener('input', (e) => {
    stopPlaying();
    showGeneration(Number(e.target.value));
  });
  $('#play').addEventListener('click', togglePlay);
  $('#compare-select').addEventListener('change', (e) => navigate({
    compare: e.target.value === '' ? null : Number(e.target.value) }));
  for (const tab of document.querySelectorAll('#tabs button')) {
    tab.addEventListener('click', () => navigate({ domain: tab.dataset.page === 'domain' }));
  }
  window.addEventListener('hashchange', applyHash);
  new ResizeObserver(() => renderCharts()).observe($('#charts'));
  renderRun();
  renderUploadControls();
  applyHash();
  refreshRuns();
  loadObjects();
  loadSchema();
  refreshServer();
  setInterval(refreshRuns, RUNS_POLL_MS);
  setInterval(refreshServer, SERVER_POLL_MS);
  setInterval(refreshDomain, DOMAIN_POLL_MS);
}

main();
