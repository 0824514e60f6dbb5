// The fitness curves: a record's per-generation chart series and the charts' axis ticks.

/** The three chart series of a record, one [generation, value] per generation. */
export function chartSeries(record) {
  const generations = record?.generations ?? [];
  return {
    best: generations.map((g) => [g.generation, g.best_epsilon]),
    mean: generations.map((g) => [g.generation, g.mean_fitness]),
    unique: generations.map((g) => [g.generation, g.unique_force_closure]),
  };
}

/** Axis ticks: about `count` round numbers covering [min, max]. */
export function niceTicks(min, max, count = 5) {
  if (!Number.isFinite(min) || !Number.isFinite(max)) return [];
  if (max === min) return [min];
  const raw = (max - min) / Math.max(1, count);
  const magnitude = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((f) => f * magnitude).find((s) => s >= raw);
  const ticks = [];
  for (let t = Math.ceil(min / step) * step; t <= max + step * 1e-9; t += step) {
    ticks.push(Math.abs(t) < step * 1e-9 ? 0 : Number(t.toPrecision(12)));
  }
  return ticks;
}
