// The Domain page's rows from GET /api/domain: its servers and the goals in flight.

import { formatEpsilon } from './format.js';

/** GET /api/domain -> what the Domain page draws: the servers, and each goal in flight with
 * its progress (generation / generations as a fraction, null before the first: generation null
 * or -1), best epsilon,
 * unique count, the server running it and whether this viewer may cancel it (started here). */
export function domainView(answer) {
  const servers = (answer?.servers ?? []).map((server) => ({
    id: server.id,
    short: String(server.id).slice(0, 13),
    host: server.host,
    pid: server.pid,
    workers: server.workers,
    running: server.running?.length ?? 0,
    queued: `${server.queued?.length ?? 0}/${server.max_queued ?? '—'}`,
    accepting: server.accepting !== false,
  }));
  const byId = new Map(servers.map((server) => [server.id, server]));
  const goals = (answer?.goals ?? []).map((goal) => {
    const server = byId.get(goal.server);
    const known = Number.isInteger(goal.generation) && goal.generation >= 0; // -1: none yet
    const total = Number.isInteger(goal.generations) && goal.generations > 0 ? goal.generations : null;
    return {
      goalId: goal.goal_id,
      short: String(goal.goal_id).slice(0, 8),
      object: goal.object ?? '—',
      method: goal.method ?? '—',
      status: goal.status ?? '—',
      generation: known ? goal.generation : null,
      generations: total,
      progress: known && total ? Math.min(1, Math.max(0, goal.generation / total)) : null,
      progressText: known ? `${goal.generation} / ${total ?? '?'}` : '—',
      bestEpsilon: formatEpsilon(goal.best_epsilon),
      unique: goal.unique ?? '—',
      server: server ? `${server.host} · ${server.short}` : goal.server ? String(goal.server) : '—',
      startedHere: goal.started_here === true,
      runId: Number.isInteger(goal.run_id) ? goal.run_id : null,
    };
  });
  return { domain: answer?.domain ?? null, actionName: answer?.action_name ?? '',
    watching: answer?.watching === true, message: answer?.message ?? '', servers, goals };
}
