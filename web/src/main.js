// Page start-up: the page state, window.__graspga, the page's modules made and wired together,
// the URL selecting what they show (#run=3&grasp=2&compare=5, #domain), the controls' events and
// the polling. The modules: the run list (run-list.js), the URL (navigation.js), the selected run
// (selected-run.js) in the 3D view (view.js), the timeline and charts (timeline.js) and the run
// details (run-details.js), the New run panel and service status (start-panel.js), uploads
// (upload.js), the Domain page (domain.js), the compare view (compare.js) and picking
// (picking.js, made by view.js); each is handed the state, debug fields and callbacks it uses
// where it is made below. Data shapes come from transforms.js, drawing from scene.js and chart.js.

import { createCompare } from './compare.js';
import { createDomainPage } from './domain.js';
import { createNavigation } from './navigation.js';
import { $, formControl, setMessage } from './page.js';
import { createRunDetails } from './run-details.js';
import { createRunList } from './run-list.js';
import { createSelectedRun } from './selected-run.js';
import { createStartPanel, SERVER_POLL_MS } from './start-panel.js';
import { createTimeline } from './timeline.js';
import { createUploads } from './upload.js';
import { createView } from './view.js';

const RUNS_POLL_MS = 2000;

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
  screenOf: { value: (index) => view.scene?.screenOf(index) ?? null },
  pickAt: { value: (x, y) => view.scene?.pick(x, y) ?? null },
  camera: { value: (which = 'main') => (which === 'compare' ? comparison.view : view.scene)?.cameraState() ?? null },
});
window.__graspga = debug;

// -- the page's modules ----------------------------------------------------------------------------
// Made in an order where each gets the modules it uses; a callback into a module made later is
// an arrow function, called only once everything is made.
const { parseHash, navigate, setHashGrasp } = createNavigation({ applyHash });
const uploads = createUploads({ state, debug, setMessage, formControl });
const domainPage = createDomainPage({ debug, navigate });
const view = createView({ state, debug, compareView: () => comparison.view });
const timeline = createTimeline({ state, debug, renderGrasp: () => selectedRun.renderGrasp(), setHashGrasp });
const details = createRunDetails({ state, debug, scene: () => view.scene,
  showGrasp: (rank) => selectedRun.showGrasp(rank) });
const comparison = createCompare({ state, debug, scene: () => view.scene, sceneRunId: () => view.runId,
  syncCamera: view.syncCamera, renderRunList: () => runList.renderRunList(), renderCharts: timeline.renderCharts,
  setMessage });
const runList = createRunList({ state, debug, comparison, checkPendingGoal: () => startPanel.checkPendingGoal(),
  navigate, parseHash, showViewMessage: view.showViewMessage });
const startPanel = createStartPanel({ state, debug, uploads, refreshRuns: runList.refreshRuns, navigate });
const selectedRun = createSelectedRun({ state, debug, view, timeline, details, comparison, runList, parseHash,
  setHashGrasp, updateControls: startPanel.updateControls });

// -- URL -> selection ----------------------------------------------------------------------------
function applyHash() {
  const { run, grasp, compare, domain } = parseHash();
  showPage(domain ? 'domain' : 'runs');
  if (run !== state.runId) selectedRun.selectRun(run);
  else if (state.record && grasp !== null) selectedRun.showHashGrasp(grasp);
  if (compare !== state.compareId) comparison.selectCompare(compare);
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
  view.setupScene({ showGrasp: selectedRun.showGrasp, currentGrasp: selectedRun.currentGrasp });
  startPanel.setupStartForm();
  uploads.setupDropZone();
  $('#run-filter').addEventListener('input', runList.renderRunList);
  $('#show-normals').addEventListener('change', (e) => view.views().forEach((v) => v.setNormalsVisible(e.target.checked)));
  $('#show-cones').addEventListener('change', (e) => view.views().forEach((v) => v.setConesVisible(e.target.checked)));
  $('#show-pre-grasp').addEventListener('change', () => selectedRun.renderGrasp());
  $('#show-surface').addEventListener('change', (e) => {
    view.views().forEach((v) => v.setSurfaceVisible(e.target.checked));
    view.updateSceneDebug();
  });
  $('#show-points').addEventListener('change', (e) => {
    view.views().forEach((v) => v.setPointsVisible(e.target.checked));
    view.updateSceneDebug();
  });
  $('#fit-view').addEventListener('click', () => {
    view.scene?.fit();
    if (!state.linked) comparison.view?.fit();
  });
  $('#save-png').addEventListener('click', view.savePng);
  $('#generation-slider').addEventListener('input', (e) => {
    timeline.stopPlaying();
    timeline.showGeneration(Number(e.target.value));
  });
  $('#play').addEventListener('click', timeline.togglePlay);
  $('#compare-select').addEventListener('change', (e) => navigate({
    compare: e.target.value === '' ? null : Number(e.target.value) }));
  for (const tab of document.querySelectorAll('#tabs button')) {
    tab.addEventListener('click', () => navigate({ domain: tab.dataset.page === 'domain' }));
  }
  window.addEventListener('hashchange', applyHash);
  new ResizeObserver(() => timeline.renderCharts()).observe($('#charts'));
  selectedRun.renderRun();
  uploads.renderUploadControls();
  applyHash();
  runList.refreshRuns();
  uploads.loadObjects();
  startPanel.loadSchema();
  startPanel.refreshServer();
  setInterval(runList.refreshRuns, RUNS_POLL_MS);
  setInterval(startPanel.refreshServer, SERVER_POLL_MS);
  domainPage.startPolling();
}

main();
