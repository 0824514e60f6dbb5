// The run details beside the view: the selected run's info, the download links of its export
// and its top grasps (a click shows one).

import { exportUrl } from './api.js';
import { $, el } from './page.js';
import * as T from './transforms.js';

/** The run details. `context`: `state` (the page state: `record` and `runId` are read, `note`
 * is cleared by a click on a grasp), `debug` (window.__graspga: `status`), `scene()` (the first
 * 3D view's GraspScene or null: PNG needs it) and `showGrasp(rank)` (shows top grasp `rank` and
 * keeps it in the URL). Returns `renderInfo()` and `renderGraspList()`. */
export function createRunDetails({ state, debug, scene, showGrasp }) {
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
        title: `graspga export ${id} --format ${format}` })),
    ' · ', el('a', { href: T.mcapViewUrl(id), id: 'mcap-view-link', textContent: 'MCAP view',
      title: 'the MCAP export drawn as Foxglove draws it: cloud, markers, poses, fitness' })]));
    $('#save-png').disabled = id === null || !scene();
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

  return { renderInfo, renderGraspList };
}
