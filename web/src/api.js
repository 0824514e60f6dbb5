// Data fetching: the JSON API of `graspga serve` (same origin) and its event streams.

export class ApiError extends Error {
  constructor(status, message, field) {
    super(message);
    this.status = status;
    this.field = field ?? null;
  }
}

/** -> {status, data}; a Blob body (an uploaded file) is sent as its raw bytes. An answer that
 * is not 2xx throws ApiError with the server's message: normal flow for the callers, which
 * show it. */
async function send(method, path, body) {
  const init = { method, headers: { Accept: 'application/json' } };
  if (body instanceof Blob) {
    init.headers['Content-Type'] = 'application/octet-stream';
    init.body = body; // fetch sets Content-Length from the Blob
  } else if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(path, init);
  } catch (error) {
    throw new ApiError(0, `the graspga server does not answer (${error.message})`);
  }
  const text = await response.text();
  let data = null;
  try {
    data = text ? JSON.parse(text) : null;
  } catch {
    throw new ApiError(response.status, `${method} ${path}: not JSON (HTTP ${response.status})`);
  }
  if (!response.ok) {
    throw new ApiError(response.status, data?.error ?? `${method} ${path}: HTTP ${response.status}`,
      data?.field);
  }
  return { status: response.status, data };
}

const request = async (method, path, body) => (await send(method, path, body)).data;

export const api = {
  runs: () => request('GET', '/api/runs'),
  run: (id) => request('GET', `/api/runs/${id}`),
  points: (id) => request('GET', `/api/runs/${id}/points`),
  surface: (id) => request('GET', `/api/runs/${id}/surface`),
  server: () => request('GET', '/api/server'),
  schema: () => request('GET', '/api/schema'),
  objects: () => request('GET', '/api/objects'),
  hand: (name) => request('GET', `/api/hands/${encodeURIComponent(name)}`),
  /** -> {status: 201 (new) or 200 (the same bytes were uploaded before), data: the entry}. */
  uploadObject: (file) => send('POST', `/api/objects?name=${encodeURIComponent(file.name)}`, file),
  domain: () => request('GET', '/api/domain'),
  goal: (goalId) => request('GET', `/api/goals/${encodeURIComponent(goalId)}`),
  cancelGoal: (goalId) => request('POST', `/api/goals/${encodeURIComponent(goalId)}/cancel`),
  startRun: (params) => request('POST', '/api/runs', params),
  cancelRun: (id) => request('POST', `/api/runs/${id}/cancel`),
};

/** Where a run's export in `format` (json, csv, ply, yaml) is downloaded from: the bytes
 * `graspga export --format <format>` prints. */
export const exportUrl = (id, format) => `/api/runs/${id}/export?format=${encodeURIComponent(format)}`;

/** Follows a running run: `onGeneration(generation)` and `onStatus(row)` as events arrive;
 * the stream is closed after the status that is no longer running (the server ends it then,
 * and EventSource would otherwise reconnect). Returns a function that stops following. */
export function followRun(id, { onGeneration, onStatus }) {
  const source = new EventSource(`/api/runs/${id}/events`);
  source.addEventListener('generation', (event) => onGeneration(JSON.parse(event.data)));
  source.addEventListener('status', (event) => {
    const row = JSON.parse(event.data);
    if (row.status !== 'running') source.close();
    onStatus(row);
  });
  return () => source.close();
}
