// The run list: GET /api/runs, polled; its rows as filtered by #run-filter; a click on a row
// selects that run (the compared one stops being compared).

import { api } from './api.js';
import { $, el } from './page.js';
import * as T from './transforms.js';

/** The run list. `context`: `state` (the page state: `rows` and `rowsLoaded` are set here,
 * `runId` and `compareId` read), `debug` (window.__graspga: `runCount`), `comparison` (compare.js:
 * its select and the compared run follow the rows), `checkPendingGoal()` (a run started here may
 * be among the rows), `navigate(changes, replace)` and `parseHash()` (navigation.js) and
 * `showViewMessage(text)` (the 3D view's hint while no run is selected). Returns `refreshRuns()`
 * and `renderRunList()`. */
export function createRunList({ state, debug, comparison, checkPendingGoal, navigate, parseHash,
  showViewMessage }) {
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

  return { refreshRuns, renderRunList };
}
