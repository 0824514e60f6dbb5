// The run list: rows of GET /api/runs as the list shows them, filtered by a query, and the runs a
// record can be compared with.

/** One row of the run list from a /api/runs row. */
export function runSummary(row) {
  return {
    id: row.id,
    object: row.object_name,
    method: row.method,
    status: row.status,
    bestEpsilon: row.best_epsilon ?? null,
    uniqueForceClosure: row.unique_force_closure ?? null,
    created: row.created_at,
    goalId: row.goal_id ?? null,
  };
}

/** Rows whose id, object, method, status or date contain every word of the query. */
export function filterRuns(rows, query) {
  const words = String(query ?? '').toLowerCase().split(/\s+/).filter(Boolean);
  if (words.length === 0) return rows;
  return rows.filter((row) => {
    const text = [`#${row.id}`, row.object_name, row.method, row.status, row.created_at]
      .join(' ').toLowerCase();
    return words.every((word) => text.includes(word));
  });
}

/** Runs to compare against `run`: same object first, then the rest, never `run` itself. */
export function compareCandidates(rows, run) {
  const others = rows.filter((row) => row.id !== run?.id);
  const same = others.filter((row) => row.object_name === run?.object?.name);
  return [...same, ...others.filter((row) => row.object_name !== run?.object?.name)];
}
