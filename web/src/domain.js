// The Domain page: the servers on the DDS domain and every goal in flight, from GET /api/domain
// once a second while it is shown, with Cancel for the goals this viewer started.

import { api } from './api.js';
import { $, el } from './page.js';
import * as T from './transforms.js';

const DOMAIN_POLL_MS = 1000;

/** The Domain page. `context`: `debug` (window.__graspga: `domain`) and `navigate(changes)`
 * (changes the URL's selection; a goal's row opens its run with it). Returns `show(shown)`,
 * `refreshDomain()` and `startPolling()`. */
export function createDomainPage({ debug, navigate }) {
  const page = {
    shown: false,
    domain: null, // T.domainView of the last GET /api/domain
    domainError: null,
    domainLoading: false,
    canceling: new Set(), // goal ids a Cancel was sent for
  };

  /** Shows or hides the page over the runs; shown, it is brought up to date at once. */
  function show(shown) {
    page.shown = shown;
    $('#domain-page').hidden = !shown;
    if (shown) refreshDomain();
  }

  /** GET /api/domain, while the page is shown (one request at a time). */
  async function refreshDomain() {
    if (!page.shown || page.domainLoading) return;
    page.domainLoading = true;
    try {
      page.domain = T.domainView(await api.domain());
      page.domainError = null;
    } catch (error) {
      page.domainError = error.message;
    } finally {
      page.domainLoading = false;
    }
    renderDomain();
  }

  /** Polls GET /api/domain (refreshDomain only asks while the page is shown). */
  function startPolling() {
    setInterval(refreshDomain, DOMAIN_POLL_MS);
  }

  function setDomainMessage(text, error = false) {
    const box = $('#domain-message');
    box.textContent = text;
    box.classList.toggle('error', error);
  }

  function renderDomain() {
    const view = page.domain;
    $('#domain-status').textContent = page.domainError ? `GET /api/domain failed: ${page.domainError}`
      : view ? `DDS domain ${view.domain ?? '—'} · ${view.actionName}${view.watching ? ' · watching' : ''}` +
        `${view.message ? ` · ${view.message}` : ''}` : 'loading…';
    $('#domain-status').classList.toggle('error', Boolean(page.domainError));
    if (!view) return;
    $('#domain-server-list tbody').replaceChildren(...view.servers.map((server) => el('tr', {
      title: `server ${server.id} (pid ${server.pid})${server.accepting ? '' : ', shutting down'}` },
    ...[server.short, server.host, server.workers, server.running, server.queued,
      server.accepting ? 'yes' : 'no'].map((value) => el('td', { textContent: String(value) })))));
    $('#domain-servers-empty').hidden = view.servers.length > 0;
    renderGoalRows(view.goals);
    $('#domain-goals-empty').hidden = view.goals.length > 0;
    for (const id of page.canceling) {
      if (!view.goals.some((goal) => goal.goalId === id)) page.canceling.delete(id);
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
    if (button) button.disabled = page.canceling.has(goal.goalId) || goal.status === 'canceling';
    if (!goal.startedHere && actions.textContent !== '—') {
      actions.textContent = '—';
      actions.title = 'started elsewhere: cancel it where it was started';
    }
  }

  async function cancelGoal(goalId, button) {
    page.canceling.add(goalId);
    button.disabled = true;
    try {
      const answer = await api.cancelGoal(goalId);
      setDomainMessage(`Cancel sent to goal ${goalId.slice(0, 8)}` +
        `${Number.isInteger(answer?.run_id) ? ` (run #${answer.run_id})` : ''}.`);
    } catch (failure) {
      page.canceling.delete(goalId);
      button.disabled = false;
      setDomainMessage(failure.message, true);
    }
  }

  return { show, refreshDomain, startPolling };
}
