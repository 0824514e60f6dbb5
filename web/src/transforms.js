// Pure data transforms: API JSON (graspga.run/1 records, run rows, points) -> what the scene,
// the charts and the lists draw. No DOM and no three.js here, so node --test covers it all.

/** Contact colors, in the order of a grasp's four contacts (lists and 3D view agree). */
export const CONTACT_COLORS = ['#ff6b6b', '#ffd166', '#3ddc97', '#4cc9f0'];

/** Built-in objects and their start-form defaults; the server validates the same fields. */
export const OBJECTS = ['duck', 'ellipsoid42', 'torus'];

export const START_FIELDS = {
  object: { kind: 'choice', options: OBJECTS, default: 'duck' },
  method: { kind: 'choice', options: ['ga', 'random', 'explore'], default: 'ga' },
  points: { kind: 'int', min: 4, max: 1000000, default: 1200 },
  population: { kind: 'int', min: 2, max: 100000, default: 100 },
  generations: { kind: 'int', min: 1, max: 100000, default: 100 },
  seed: { kind: 'int', min: 0, max: Number.MAX_SAFE_INTEGER, default: 1 },
  half_angle: { kind: 'real', min: 0, max: 90, default: 10 },
  cone_edges: { kind: 'int', min: 3, max: 64, default: 8 },
  metric: { kind: 'choice', options: ['l1', 'linf'], default: 'l1' },
};

// -- run list ------------------------------------------------------------------------------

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

// -- formatting ----------------------------------------------------------------------------

export function formatEpsilon(value) {
  if (value === null || value === undefined || !Number.isFinite(value)) return '—';
  if (value === 0) return '0';
  return value.toExponential(3);
}

/** "2026-12-12 09:05" (or "12-12 09:05" when `short`) in the browser's time zone, or `zone`,
 * from an ISO 8601 timestamp. */
export function formatDate(iso, { short = false, zone } = {}) {
  if (!iso) return '';
  const date = new Date(iso);
  if (Number.isNaN(date.getTime())) return String(iso);
  const parts = new Intl.DateTimeFormat('en-CA', {
    year: 'numeric', month: '2-digit', day: '2-digit', hour: '2-digit', minute: '2-digit',
    hour12: false, timeZone: zone,
  }).formatToParts(date);
  const part = (type) => parts.find((p) => p.type === type)?.value ?? '';
  const day = `${part('month')}-${part('day')} ${part('hour')}:${part('minute')}`;
  return short ? day : `${part('year')}-${day}`;
}

// -- URL -------------------------------------------------------------------------------------

/** `#run=3&compare=5` -> {run: 3, compare: 5}; anything else is null. */
export function parseHash(hash) {
  const params = new URLSearchParams(String(hash ?? '').replace(/^#/, ''));
  const id = (name) => (/^\d+$/.test(params.get(name) ?? '') ? Number(params.get(name)) : null);
  return { run: id('run'), compare: id('compare') };
}

export function formatHash({ run, compare }) {
  const parts = [];
  if (run !== null && run !== undefined) parts.push(`run=${run}`);
  if (compare !== null && compare !== undefined) parts.push(`compare=${compare}`);
  return parts.length ? `#${parts.join('&')}` : '';
}

// -- points and geometry ------------------------------------------------------------------------

/** /api/runs/<id>/points -> Float32Arrays for BufferGeometry attributes. */
export function pointArrays(points) {
  const positions = Float32Array.from(points.positions);
  const normals = points.normals ? Float32Array.from(points.normals) : null;
  if (positions.length !== 3 * points.count || (normals && normals.length !== positions.length)) {
    throw new Error(`points: expected ${points.count} x 3 values, got ${positions.length}` +
      (normals ? ` positions and ${normals.length} normals` : ''));
  }
  return { count: points.count, positions, normals };
}

/** Center (of the bounding box) and radius of a sphere holding every point. */
export function boundingSphere(positions) {
  if (positions.length < 3) return { center: [0, 0, 0], radius: 1 };
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3) {
    for (let k = 0; k < 3; ++k) {
      min[k] = Math.min(min[k], positions[i + k]);
      max[k] = Math.max(max[k], positions[i + k]);
    }
  }
  const center = [0, 1, 2].map((k) => (min[k] + max[k]) / 2);
  let radius = 0;
  for (let i = 0; i < positions.length; i += 3) {
    radius = Math.max(radius, Math.hypot(positions[i] - center[0], positions[i + 1] - center[1],
      positions[i + 2] - center[2]));
  }
  return { center, radius: radius > 0 ? radius : 1 };
}

const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const normalize = (v) => {
  const length = Math.hypot(v[0], v[1], v[2]);
  return [v[0] / length, v[1] / length, v[2] / length];
};

/** mu = tan(half-angle). */
export function frictionCoefficient(halfAngleDeg) {
  return Math.tan((halfAngleDeg * Math.PI) / 180);
}

/** The tangent basis of docs/contact-model.md: t1 = normalize(n x a), a = e_x if |n_x| < 0.9
 * else e_y, t2 = n x t1. */
export function tangentBasis(normal) {
  const n = normalize(normal);
  const a = Math.abs(n[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  const t1 = normalize(cross(n, a));
  return { n, t1, t2: cross(n, t1) };
}

/** The m edges f_j = n + mu (cos(2 pi j/m) t1 + sin(2 pi j/m) t2) of a contact's linearized
 * friction cone; the normal component of every edge is 1. */
export function coneEdges(normal, halfAngleDeg, m) {
  const { n, t1, t2 } = tangentBasis(normal);
  const mu = frictionCoefficient(halfAngleDeg);
  return Array.from({ length: m }, (_, j) => {
    const c = Math.cos((2 * Math.PI * j) / m);
    const s = Math.sin((2 * Math.PI * j) / m);
    return [0, 1, 2].map((k) => n[k] + mu * (c * t1[k] + s * t2[k]));
  });
}

/** Segments in the smooth cone drawn when a run does not say how many edges it used. */
export const SMOOTH_CONE_SEGMENTS = 48;

/** A friction cone to draw: apex at the contact, opening inward along n to height `length`;
 * `rim[j] = p + length f_j`, as a pyramid of the run's cone edges (or smooth if unknown). */
export function frictionCone(contact, normal, halfAngleDeg, coneEdgeCount, length) {
  const pyramid = Number.isInteger(coneEdgeCount) && coneEdgeCount >= 3;
  const edges = coneEdges(normal, halfAngleDeg, pyramid ? coneEdgeCount : SMOOTH_CONE_SEGMENTS);
  return {
    apex: [...contact],
    rim: edges.map((f) => [0, 1, 2].map((k) => contact[k] + length * f[k])),
    pyramid,
  };
}

// -- grasps and generations ---------------------------------------------------------------------

/** The `rank`-th best grasp of a record, or null. */
export function graspOfRank(record, rank) {
  const grasp = record?.grasps?.[rank];
  if (!grasp) return null;
  return { indices: grasp.indices, contacts: grasp.contacts, normals: grasp.normals,
    epsilon: grasp.epsilon, rank, generation: null };
}

/** Generation g's best grasp so far, with contacts and normals looked up in the points. */
export function graspOfGeneration(record, points, g) {
  const generation = record?.generations?.find((entry) => entry.generation === g);
  if (!generation || !points) return null;
  const at = (array, i) => (array ? [array[3 * i], array[3 * i + 1], array[3 * i + 2]] : null);
  const indices = generation.best_grasp;
  if (indices.some((i) => !Number.isInteger(i) || i < 0 || i >= points.count)) return null;
  return {
    indices,
    contacts: indices.map((i) => at(points.positions, i)),
    normals: points.normals ? indices.map((i) => at(points.normals, i)) : null,
    epsilon: generation.best_epsilon,
    rank: null,
    generation: g,
  };
}

/** A record with one more (or a replaced) generation, as a live event brings it. The stored
 * record is left alone: the caller swaps it in. */
export function withGeneration(record, generation) {
  const generations = record.generations.filter((g) => g.generation !== generation.generation);
  generations.push(generation);
  generations.sort((a, b) => a.generation - b.generation);
  return { ...record, generations };
}

/** A record updated from a run row (a `status` event). */
export function withRunRow(record, row) {
  return {
    ...record,
    status: row.status,
    message: row.message,
    finished_at: row.finished_at,
    evaluations: row.evaluations ?? record.evaluations,
    unique_force_closure: row.unique_force_closure ?? record.unique_force_closure,
  };
}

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

// -- start form ------------------------------------------------------------------------------

/** Form values (strings) -> the POST /api/runs body, or {error, field} for the first bad one. */
export function startParameters(values) {
  const body = {};
  for (const [name, field] of Object.entries(START_FIELDS)) {
    const text = String(values[name] ?? '').trim();
    if (field.kind === 'choice') {
      if (!field.options.includes(text)) {
        return { error: `${name}: expected one of ${field.options.join(', ')}`, field: name };
      }
      body[name] = text;
      continue;
    }
    const value = Number(text);
    const valid = text !== '' && Number.isFinite(value) &&
      (field.kind === 'int' ? Number.isInteger(value) && value >= field.min && value <= field.max
        : value > field.min && value < field.max);
    if (!valid) {
      const range = field.kind === 'int' ? `an integer in [${field.min}, ${field.max}]`
        : `a number in (${field.min}, ${field.max})`;
      return { error: `${name}: expected ${range}`, field: name };
    }
    body[name] = value;
  }
  return { body };
}
