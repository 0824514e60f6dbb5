// Wiring: page state, the URL (#run=3&grasp=2&compare=5, #domain), polling, the live stream and
// the controls. Data shapes come from transforms.js, drawing from scene.js and chart.js. The
// uploads (upload.js), the Domain page (domain.js), the compare view (compare.js) and picking
// (picking.js) are their own modules; each is handed the state, debug fields and callbacks it
// uses where it is made below.

import { api, ApiError, exportUrl, followRun } from './api.js';
import { drawChart } from './chart.js';
import { createCompare } from './compare.js';
import { createDomainPage } from './domain.js';
import { $, el, noSurface, surfaceOf } from './page.js';
import { setupPicking } from './picking.js';
import { GraspScene, webglAvailable } from './scene.js';
import * as T from './transforms.js';
import { createUploads } from './upload.js';

const RUNS_POLL_MS = 2000;
const SERVER_POLL_MS = 5000;
const GOAL_POLL_MS = 500;
const PLAY_STEP_MS = 350;
const COLORS = { run: '#5aa9ff', compare: '#ff9f43' };
const CHARTS = [
  { id: 'chart-best', key: 'best' },
  { id: 'chart-mean', key: 'mean' },
  { id: 'chart-unique', key: 'unique', integer: true },
];

const state = {
  rows: [],
  rowsLoaded: false,
  runId: null,
  record: null,
  points: null,
  compareId: null,
  compareRecord: null,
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
  pendingGoal: null,
  playTimer: null,
  page: 'runs', // or 'domain'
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
  camera: { value: (which = 'main') => (which === 'compare' ? comparison.view : scene)?.cameraState() ?? null },
});
window.__graspga = debug;

const viewElement = $('#view');
let scene = null;
let sceneRunId = null;

// -- the page's modules ----------------------------------------------------------------------------
const uploads = createUploads({ state, debug, setMessage, formControl });
const domainPage = createDomainPage({ debug, navigate });
const comparison = createCompare({ state, debug, scene: () => scene, sceneRunId: () => sceneRunId,
  syncCamera, renderRunList, renderCharts, setMessage });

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
    scene.controls.addEventListener('change', () => syncCamera(scene, comparison.view));
    debug.webgl = true;
  } catch (error) {
    scene = null;
    showViewMessage(`The 3D view could not start: ${error.message}`, 'error', true);
    return;
  }
  setupPicking({ scene, element: viewElement, state, debug, showGrasp,
    renderCaption: () => renderCaption(currentGrasp()) });
}

const views = () => [scene, comparison.view].filter(Boolean);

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
    comparison.renderCompareOptions();
    comparison.refreshCompareIfChanged();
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
  if (compare !== state.compareId) comparison.selectCompare(compare);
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

function renderSurfaceToggle(arrays, message) {
  const toggle = $('#show-surface');
  toggle.disabled = !arrays;
  toggle.parentElement.title = arrays ? `the object's surface: ${arrays.faceCount} faces`
    : message || 'this object has no surface (a point set)';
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
  comparison.renderCompareOptions();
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
      ...(T.formatMeasures(grasp) ? [el('span', { className: 'measures', textContent: T.formatMeasures(grasp) })] : []),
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

// -- starting and canceling runs ----------------------------------------------------------------
function setMessage(text, error = false) {
  const message = $('#start-message');
  message.textContent = text;
  message.classList.toggle('error', error);
}

/** A start-form control: the control of `name` in #start-form, or null. */
function formControl(name) {
  const control = $('#start-form').elements.namedItem(name);
  return control instanceof Element ? control : null;
}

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
    fields = T.formFields(T.withUploads(schema, uploads.objects));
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
  state.schema = T.withUploads(schema, uploads.objects);
  state.formFields = fields;
  $('#start-fields').replaceChildren(...fields.map(fieldControl));
  uploads.renderObjectSelect();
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
  uploads.loadObjects(); // and what others uploaded since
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

// -- pages -------------------------------------------------------------------------------------
/** Shows the runs (3D view, timeline, charts) or, over them, the Domain page. */
function showPage(page) {
  if (state.page === page) return;
  state.page = page;
  debug.page = page;
  for (const tab of document.querySelectorAll('#tabs button')) {
    tab.setAttribute('aria-selected', String(tab.dataset.page === page));
  }
  domainPage.show(page === 'domain');
}

// -- start ------------------------------------------------------------------------------------
function main() {
  setupScene();
  setupStartForm();
  uploads.setupDropZone();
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
    if (!state.linked) comparison.view?.fit();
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
  uploads.renderUploadControls();
  applyHash();
  refreshRuns();
  uploads.loadObjects();
  loadSchema();
  refreshServer();
  setInterval(refreshRuns, RUNS_POLL_MS);
  setInterval(refreshServer, SERVER_POLL_MS);
  domainPage.startPolling();
}

main();
