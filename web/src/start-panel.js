// The New run panel and the service status: the start form built from GET /api/schema (a
// control per field, checked as it is typed), starting a run and following its goal until the
// run is recorded, canceling the selected run, the planning service's badge and its servers.

import { api, ApiError } from './api.js';
import { $, el, formControl, setMessage } from './page.js';
import * as T from './transforms.js';

/** How often the service status is asked (and a failed GET /api/schema retried with it). */
export const SERVER_POLL_MS = 5000;
const GOAL_POLL_MS = 500;

/** The New run panel. `context`: `state` (the page state: `baseSchema`, `schema`,
 * `formFields`, `schemaLoading`, `pendingGoal` and `server` are set here, `record`, `runId` and
 * `rows` read), `debug` (window.__graspga: `formFields`, `serverAvailable`, `servers`),
 * `uploads` (upload.js: the uploaded objects for the object select), `refreshRuns()` (a started
 * run shows up in the list) and `navigate(changes)` (selects it once it does). Returns the
 * functions main.js and the other modules call. */
export function createStartPanel({ state, debug, uploads, refreshRuns, navigate }) {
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

  return { loadSchema, setupStartForm, checkPendingGoal, refreshServer, updateControls };
}
