// Data fetching: the JSON API of `graspga serve` (same origin) and its event streams.

export class ApiError extends Error {
  constructor(status, message, field) {
    super(message);
    this.status = status;
    this.field = field ?? null;
  }
}

async function request(method, path, body) {
  const init = { method, headers: { Accept: 'application/json' } };
  if (body !== undefined) {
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
  return data;
}

export const api = {
  runs: () => request('GET', '/api/runs'),
  run: (id) => request('GET', `/api/runs/${id}`),
  points: (id) => request('GET', `/api/runs/${id}/points`),
  server: () => request('GET', '/api/server'),
  schema: () => request('GET', '/api/schema'),
  goal: (goalId) => request('GET', `/api/goals/${encodeURIComponent(goalId)}`),
  startRun: (params) => request('POST', '/api/runs', params),
  cancelRun: (id) => request('POST', `/api/runs/${id}/cancel`),
};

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
