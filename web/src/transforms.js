// Pure data transforms: API JSON (graspga.run/1 records, run rows, points) -> what the scene,
// the charts and the lists draw. No DOM and no three.js here, so node --test covers it all.

/** Contact colors, in the order of a grasp's contacts (3 to 5 of them: hand.fingers); the
 * lists and the 3D view agree. */
export const CONTACT_COLORS = ['#ff6b6b', '#ffd166', '#3ddc97', '#4cc9f0', '#c77dff'];

/** The color of contact i. */
export const contactColor = (i) => CONTACT_COLORS[i % CONTACT_COLORS.length];

/** The colors of a pose's x, y and z axes (RGB, as every robotics viewer draws frames). */
export const AXIS_COLORS = ['#ff3b30', '#34c759', '#0a84ff'];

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

/** "1 face", "1000 faces". */
const count = (n, one, many) => `${n} ${n === 1 ? one : many}`;

export function formatEpsilon(value) {
  if (value === null || value === undefined || !Number.isFinite(value)) return '—';
  if (value === 0) return '0';
  return value.toExponential(3);
}

/** The quality measures a grasp carries beyond epsilon (those its run asked for), as
 * "V 5.793e-3 · robust 3.489e-3 (p10 0)"; empty when it has none. */
export function formatMeasures(grasp) {
  const parts = [];
  if (Number.isFinite(grasp?.volume)) parts.push(`V ${formatEpsilon(grasp.volume)}`);
  if (Number.isFinite(grasp?.robust_mean)) {
    parts.push(`robust ${formatEpsilon(grasp.robust_mean)} (p10 ${formatEpsilon(grasp.robust_p10)})`);
  }
  return parts.join(' · ');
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

/** `#run=3&grasp=2&compare=5` -> {run: 3, grasp: 2, compare: 5, domain: false}: the selected
 * run, its selected top grasp as the rank the list shows (1 = the best; null: the default view),
 * the compared run, and whether the Domain page is shown (`#domain`). Anything else is null. */
export function parseHash(hash) {
  const params = new URLSearchParams(String(hash ?? '').replace(/^#/, ''));
  const id = (name) => (/^\d+$/.test(params.get(name) ?? '') ? Number(params.get(name)) : null);
  const grasp = id('grasp');
  return { run: id('run'), grasp: grasp > 0 ? grasp : null, compare: id('compare'),
    domain: params.has('domain') };
}

export function formatHash({ run, grasp, compare, domain }) {
  const parts = [];
  const given = (value) => value !== null && value !== undefined;
  if (given(run)) parts.push(`run=${run}`);
  if (given(run) && given(grasp)) parts.push(`grasp=${grasp}`);
  if (given(compare)) parts.push(`compare=${compare}`);
  if (domain) parts.push('domain');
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

/** The world size of a cloud's dots: sparse clouds get bigger ones, so 300 points still read
 * as a surface. */
export function pointSize(radius, count) {
  return radius * Math.min(0.1, Math.max(0.012, 1.4 / Math.sqrt(Math.max(count, 1))));
}

/** How far from the cursor's ray (world units) a point is still under the cursor: a bit more
 * than its dot's radius. */
export function pickThreshold(radius, count) {
  return 0.6 * pointSize(radius, count);
}

/** `value` to `digits` significant digits, without trailing zeros: 0.1235, -0.01234, 1.235e-7. */
export function significant(value, digits = 4) {
  if (!Number.isFinite(value)) return String(value);
  return String(Number(value.toPrecision(digits)));
}

/** Point `index` of T.pointArrays' answer: {index, position, normal (null without normals)},
 * or null past the end. */
export function pointInfo(points, index) {
  if (!points || !Number.isInteger(index) || index < 0 || index >= points.count) return null;
  const at = (array) => (array ? [0, 1, 2].map((k) => array[3 * index + k]) : null);
  return { index, position: at(points.positions), normal: at(points.normals) };
}

/** The hover tooltip's lines: "point 12", "position 0.1235, -0.5, 1", "normal ...". */
export function pointText(info) {
  if (!info) return [];
  const vector = (v) => v.map((x) => significant(x, 4)).join(', ');
  return [`point ${info.index}`, `position ${vector(info.position)}`,
    `normal ${info.normal ? vector(info.normal) : 'not recorded'}`];
}

/** GET /api/runs/<id>/surface -> {vertices: Float32Array, faces: Uint32Array, vertexCount,
 * faceCount} for a mesh; null for anything else (a point set, a mesh no longer on disk).
 * @throws Error for counts that do not match the arrays, or a face past the vertices. */
export function surfaceArrays(surface) {
  if (surface?.kind !== 'mesh') return null;
  const vertices = Float32Array.from(surface.vertices ?? []);
  const faces = Uint32Array.from(surface.faces ?? []);
  if (vertices.length !== 3 * surface.vertex_count || faces.length !== 3 * surface.face_count) {
    throw new Error(`surface: expected ${surface.vertex_count} vertices and ${surface.face_count} ` +
      `faces x 3 values, got ${vertices.length} and ${faces.length}`);
  }
  const last = faces.reduce((most, i) => Math.max(most, i), -1);
  if (last >= surface.vertex_count) {
    throw new Error(`surface: a face uses vertex ${last} of ${surface.vertex_count}`);
  }
  return { vertices, faces, vertexCount: surface.vertex_count, faceCount: surface.face_count };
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

/** The `rank`-th best grasp of a record, or null; `pose` is null for grasps recorded before
 * poses. */
export function graspOfRank(record, rank) {
  const grasp = record?.grasps?.[rank];
  if (!grasp) return null;
  return { indices: grasp.indices, contacts: grasp.contacts, normals: grasp.normals,
    epsilon: grasp.epsilon, pose: grasp.pose ?? null, rank, generation: null,
    volume: grasp.volume ?? null, robust_mean: grasp.robust_mean ?? null,
    robust_p10: grasp.robust_p10 ?? null };
}

/** The rank of the best top grasp of a record that uses point `index`, or null if none does
 * (the record's grasps are in rank order). */
export function bestGraspWith(record, index) {
  const rank = (record?.grasps ?? []).findIndex((grasp) => grasp.indices.includes(index));
  return rank < 0 ? null : rank;
}

/** Whether two runs' views share one camera: the same object (name and source) sampled to the
 * same number of points, so the same frame and extent. */
export function camerasLinked(a, b) {
  if (!a?.object || !b?.object) return false;
  return a.object.name === b.object.name && (a.object.source ?? null) === (b.object.source ?? null) &&
    a.object.num_points === b.object.num_points;
}

/** The axes of a pose ({position, orientation: [qx, qy, qz, qw]}) to draw as a triad: for x,
 * y and z, `from` the position `to` position + length * the rotated unit axis, with its color.
 * Empty for a missing or malformed pose. */
export function poseAxes(pose, length) {
  const position = pose?.position;
  const q = pose?.orientation;
  const finite = (v, n) => Array.isArray(v) && v.length === n && v.every(Number.isFinite);
  if (!finite(position, 3) || !finite(q, 4)) return [];
  const scale = Math.hypot(...q);
  if (!(scale > 0)) return [];
  const [x, y, z, w] = q.map((v) => v / scale);
  // The columns of the rotation matrix of the unit quaternion (x, y, z, w).
  const columns = [
    [1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)],
    [2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w)],
    [2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)],
  ];
  return columns.map((axis, k) => ({
    axis: 'xyz'[k],
    color: AXIS_COLORS[k],
    direction: axis,
    from: [...position],
    to: [0, 1, 2].map((i) => position[i] + length * axis[i]),
  }));
}

/** The hand of a record for the run info: "3 fingers · span <= 0.2 · 2 excluded half-spaces
 * · 1 excluded box · approach within 30° of (0, 0, 1)"; "4 fingers" when there are no limits. */
export function handText(record) {
  const hand = record?.hand;
  if (!hand) return '4 fingers';
  const unit = record.frame?.unit ? ` ${record.frame.unit}` : '';
  const parts = [count(hand.fingers ?? 4, 'finger', 'fingers')];
  if (hand.max_span > 0) parts.push(`span ≤ ${hand.max_span}${unit}`);
  if (hand.min_separation > 0) parts.push(`separation ≥ ${hand.min_separation}${unit}`);
  if (hand.exclude_halfspace?.length) {
    parts.push(`${count(hand.exclude_halfspace.length, 'excluded half-space', 'excluded half-spaces')}`);
  }
  if (hand.exclude_box?.length) parts.push(count(hand.exclude_box.length, 'excluded box', 'excluded boxes'));
  for (const [dx, dy, dz, deg] of hand.approach ?? []) parts.push(`approach within ${deg}° of (${dx}, ${dy}, ${dz})`);
  return parts.join(' · ');
}

/** The frame of a record for the run info: "base_link · mm"; "unknown" parts for runs
 * recorded before frames. */
export function frameText(record) {
  const frame = record?.frame ?? {};
  return `${frame.frame_id ?? 'unknown frame'} · ${frame.unit ?? 'unknown unit'}`;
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
    pose: null, // generations record the best grasp's indices only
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

// -- uploaded objects (GET /api/objects, POST /api/objects) --------------------------------------

/** How the object select names an uploaded object: "bunny (uploaded mesh, 1000 faces)",
 * "scan (uploaded points, 3000 points)". */
export function uploadLabel(entry) {
  const size = entry.kind === 'mesh' && Number.isInteger(entry.faces) ? `, ${count(entry.faces, 'face', 'faces')}`
    : entry.kind === 'points' && Number.isInteger(entry.points) ? `, ${count(entry.points, 'point', 'points')}`
      : '';
  return `${entry.name} (uploaded ${entry.kind}${size})`;
}

/** The schema with GET /api/objects' uploaded objects added to the object's choices, so the
 * start form offers them and startParameters takes them. */
export function withUploads(schema, objects) {
  const builtin = Array.isArray(schema?.objects) ? schema.objects : [];
  const uploaded = (objects?.uploaded ?? []).filter((entry) => typeof entry?.object === 'string' &&
    !builtin.includes(entry.object));
  return { ...schema, uploaded };
}

/** The extension of a file name as the server matches it: ".obj" (lower case), '' for none. */
export function fileExtension(name) {
  const last = String(name ?? '').split(/[\\/]/).pop();
  const dot = last.lastIndexOf('.');
  return dot > 0 ? last.slice(dot).toLowerCase() : '';
}

/** Why the server would refuse a file before it is sent ({name, size}: a File), from what GET
 * /api/objects says it takes (its extensions and size limit), in the server's words; null if
 * it may be sent (its readers then decide), or if the list is not known. */
export function uploadProblem(file, objects) {
  const extensions = objects?.extensions;
  if (Array.isArray(extensions) && extensions.length && !extensions.includes(fileExtension(file.name))) {
    return `${file.name}: unsupported file type; expected one of ${extensions.join(', ')}`;
  }
  const limit = objects?.max_upload_bytes;
  if (Number.isInteger(limit) && file.size > limit) {
    return `the file of ${file.size} bytes is over the upload limit of ${limit} bytes`;
  }
  return null;
}

/** What the start panel says after an upload: "Uploaded bunny.obj: a mesh of 502 vertices and
 * 1000 faces (normals: mesh faces)."; `again` when the server had the same bytes already. */
export function uploadedText(entry, again = false) {
  const shape = entry.kind === 'mesh'
    ? `a mesh of ${count(entry.vertices ?? 0, 'vertex', 'vertices')} and ${count(entry.faces ?? 0, 'face', 'faces')}`
    : `${count(entry.points ?? 0, 'point', 'points')}`;
  const normals = entry.normals_origin ? ` (normals: ${entry.normals_origin})` : '';
  return `${again ? `${entry.file_name} was uploaded before as` : `Uploaded ${entry.file_name}:`} ` +
    `${again ? `"${entry.name}", ` : ''}${shape}${normals}. Selected for the next run.`;
}

// -- domain (GET /api/domain) -----------------------------------------------------------------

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

// -- export ------------------------------------------------------------------------------------

/** The formats the run panel links to, as `graspga export --format` names them. */
export const EXPORT_FORMATS = [
  { format: 'json', label: 'JSON', extension: 'json' },
  { format: 'csv', label: 'CSV', extension: 'csv' },
  { format: 'ply', label: 'PLY', extension: 'ply' },
];

/** "graspga-run-3.png": the name a run's screenshot or export is saved as. */
export const exportFileName = (runId, extension) => `graspga-run-${runId}.${extension}`;

// -- start form (built from GET /api/schema) ----------------------------------------------------
//
// The schema is {objects: [name, ...], fields: [{name, type, default, min, max, min_open,
// max_open, choices, unit, help, arity, max_items, syntax, ...}, ...]}: exactly what POST
// /api/runs takes besides the object. Nothing here names a field, so a new row in the server's
// table is a new control. Types: choice, integer, real, text (a string of at most max_items
// characters) and tuples (a list of tuples of `arity` numbers, at most max_items of them; typed
// as the flag text `syntax`, tuples separated by ';').

const NUMBER_TEXT = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;

/** The pseudo-field for the required `object`: one of the schema's built-in objects, or of the
 * uploaded ones T.withUploads added (`labels` name them for the select). */
function objectField(schema) {
  const uploaded = schema.uploaded ?? [];
  return { name: 'object', type: 'choice', choices: [...schema.objects, ...uploaded.map((entry) => entry.object)],
    labels: [...schema.objects, ...uploaded.map(uploadLabel)], default: schema.objects[0] ?? '', unit: '',
    help: uploaded.length ? 'the object to plan on: built in, or a file uploaded here'
      : 'the built-in object to plan on', required: true };
}

function checkSchema(schema) {
  if (!schema || !Array.isArray(schema.objects) || !Array.isArray(schema.fields)) {
    throw new Error('schema: expected {"objects": [...], "fields": [...]}');
  }
  for (const field of schema.fields) {
    if (typeof field?.name !== 'string' || field.name === '') throw new Error('schema: a field has no name');
    if (field.type === 'choice' && !Array.isArray(field.choices)) {
      throw new Error(`schema: ${field.name} has no choices`);
    }
    if (field.type === 'tuples' && !(Number.isInteger(field.arity) && field.arity > 0)) {
      throw new Error(`schema: ${field.name} has no arity`);
    }
  }
}

/** object, then every schema field, in the schema's order. */
function parameterFields(schema) {
  checkSchema(schema);
  return [objectField(schema), ...schema.fields];
}

/** A field's bounds as JS numbers: a missing one is -Infinity / Infinity. Integer bounds are
 * clamped to +-Number.MAX_SAFE_INTEGER: JSON.parse rounds larger ones (the seed's maximum
 * 2^63 - 1 arrives as 9223372036854775808, which the server would reject), and integers beyond
 * it are not exact as JS numbers anyway. */
export function fieldBounds(field) {
  const bound = (value, none) => {
    if (typeof value !== 'number' || Number.isNaN(value)) return none;
    if (field.type !== 'integer') return value;
    return Math.min(Math.max(value, -Number.MAX_SAFE_INTEGER), Number.MAX_SAFE_INTEGER);
  };
  return { min: bound(field.min, -Infinity), max: bound(field.max, Infinity),
    minOpen: field.min_open === true, maxOpen: field.max_open === true };
}

/** "[2, 1000000]", "(0, 90)", "ga, random or explore" (the server's wording). */
export function rangeText(field) {
  if (field.type === 'choice') {
    const choices = field.choices ?? [];
    return choices.length < 2 ? choices.join('')
      : `${choices.slice(0, -1).join(', ')} or ${choices.at(-1)}`;
  }
  const { min, max, minOpen, maxOpen } = fieldBounds(field);
  const number = (value) => (Number.isFinite(value) ? String(value) : value < 0 ? '-∞' : '∞');
  return `${minOpen || min === -Infinity ? '(' : '['}${number(min)}, ${number(max)}` +
    `${maxOpen || max === Infinity ? ')' : ']'}`;
}

/** "at most 64 tuples", "at most 1 tuple", "any number of tuples". */
function tupleCountText(field) {
  const most = field.max_items;
  return Number.isInteger(most) && most > 0 ? `at most ${most} tuple${most === 1 ? '' : 's'}`
    : 'any number of tuples';
}

/** The syntax of one tuple: the schema's, else "X1,...,Xn". */
const tupleSyntax = (field) => field.syntax ||
  Array.from({ length: field.arity }, (_, k) => `X${k + 1}`).join(',');

/** What a field takes, for messages: "an integer in [2, 1000000]", "a number in (0, 90) deg". */
function expectedText(field) {
  const unit = field.unit ? ` ${field.unit}` : '';
  if (field.type === 'choice') return `one of ${rangeText(field)}`;
  if (field.type === 'integer') return `an integer in ${rangeText(field)}${unit}`;
  if (field.type === 'real') return `a number in ${rangeText(field)}${unit}`;
  if (field.type === 'text') {
    return Number.isInteger(field.max_items) && field.max_items > 0
      ? `1 to ${field.max_items} characters` : 'some text';
  }
  if (field.type === 'tuples') {
    return `tuples ${tupleSyntax(field)} separated by ';' (${tupleCountText(field)}; empty: none)`;
  }
  return `a ${field.type ?? 'value'}`;
}

/** A tuples value as the form shows it: "0,0,-1,0.1;1,0,0,0.5" ('' for none). */
export function tuplesText(tuples) {
  return Array.isArray(tuples) ? tuples.map((tuple) => tuple.join(',')).join(';') : '';
}

/** Form text -> {value: [[numbers], ...]} or {error} for a tuples field: tuples separated by
 * ';', numbers by ',' (spaces anywhere); empty text is no tuple. */
export function parseTuples(field, text) {
  const parts = String(text ?? '').split(';').map((part) => part.trim()).filter(Boolean);
  const syntax = tupleSyntax(field);
  const value = [];
  for (const [k, part] of parts.entries()) {
    const cells = part.split(',').map((cell) => cell.trim());
    const where = parts.length > 1 ? `tuple ${k + 1} ('${part}')` : `'${part}'`;
    if (cells.length !== field.arity) {
      return { error: `${field.name}: ${where} has ${cells.length} number${cells.length === 1 ? '' : 's'}, ` +
        `expected ${field.arity} (${syntax}); separate tuples with ';'` };
    }
    const bad = cells.find((cell) => !NUMBER_TEXT.test(cell) || !Number.isFinite(Number(cell)));
    if (bad !== undefined) {
      return { error: `${field.name}: ${where}: '${bad}' is not a number (expected ${syntax})` };
    }
    value.push(cells.map(Number));
  }
  if (Number.isInteger(field.max_items) && field.max_items > 0 && value.length > field.max_items) {
    return { error: `${field.name}: ${value.length} tuples given, ${tupleCountText(field)}` };
  }
  return { value };
}

/** A readable label from a field's name: "friction_half_angle_deg" with unit "deg" ->
 * "Friction half angle (deg)", "time_limit_s" -> "Time limit (s)", "top_k" -> "Top k". */
export function fieldLabel(name, unit = '') {
  let words = String(name).split(/[_\s]+/).filter(Boolean);
  if (unit && words.length > 1 && words.at(-1) === unit) words = words.slice(0, -1);
  const text = words.join(' ');
  const label = text.charAt(0).toUpperCase() + text.slice(1);
  return unit ? `${label} (${unit})` : label;
}

/** The start form's controls from /api/schema: the object, then one per field, in order.
 * kind is 'select' (options: the values, labels: what the select shows for each), 'number' (step '1' or 'any', min / max for the input,
 * null when unbounded), 'text' (a text field, maxLength its max_items, or a type this page does
 * not know: sent as typed) or 'tuples' (a text input of tuples separated by ';', placeholder the
 * tuple syntax); `default` is the control's initial value as text; `title` is help, range, unit
 * and default.
 * @throws Error for a schema without objects or fields. */
export function formFields(schema) {
  return parameterFields(schema).map((field) => {
    const initial = field.type === 'tuples' ? tuplesText(field.default)
      : field.default === null || field.default === undefined ? '' : String(field.default);
    const defaultText = field.required || initial === '' ? ''
      : `; default ${initial}${field.unit ? ` ${field.unit}` : ''}`;
    const control = {
      name: field.name,
      label: fieldLabel(field.name, field.unit),
      kind: 'text',
      options: null,
      step: null,
      min: null,
      max: null,
      default: initial,
      title: [field.help, expectedText(field) + defaultText].filter(Boolean).join('\n'),
    };
    if (field.type === 'choice') {
      Object.assign(control, { kind: 'select', options: [...field.choices],
        labels: (field.labels ?? field.choices).map(String) });
    } else if (field.type === 'integer' || field.type === 'real') {
      const { min, max } = fieldBounds(field);
      Object.assign(control, { kind: 'number', step: field.type === 'integer' ? '1' : 'any',
        min: Number.isFinite(min) ? min : null, max: Number.isFinite(max) ? max : null });
    } else if (field.type === 'text' && Number.isInteger(field.max_items) && field.max_items > 0) {
      control.maxLength = field.max_items;
    } else if (field.type === 'tuples') {
      const syntax = tupleSyntax(field);
      Object.assign(control, { kind: 'tuples',
        placeholder: field.max_items === 1 ? syntax : `${syntax}; ${syntax}; …` });
    }
    return control;
  });
}

/** One form string as the field's value ({value}), or {error} if the field does not take it. */
function fieldValue(field, text) {
  const refused = { error: `${field.name}: expected ${expectedText(field)}` };
  if (field.type === 'tuples') return parseTuples(field, text);
  if (field.type === 'text') {
    const most = Number.isInteger(field.max_items) && field.max_items > 0 ? field.max_items : Infinity;
    return text !== '' && text.length <= most ? { value: text } : refused;
  }
  if (field.type === 'choice') {
    const lower = text.toLowerCase();
    return field.choices.some((choice) => String(choice).toLowerCase() === lower) ? { value: text } : refused;
  }
  if (field.type !== 'integer' && field.type !== 'real') return { value: text };
  if (!NUMBER_TEXT.test(text)) return refused;
  const value = Number(text);
  if (!Number.isFinite(value) || (field.type === 'integer' && !Number.isSafeInteger(value))) return refused;
  const { min, max, minOpen, maxOpen } = fieldBounds(field);
  const inside = (minOpen ? value > min : value >= min) && (maxOpen ? value < max : value <= max);
  return inside ? { value } : refused;
}

/** Whether a field's form text is good: null, or the message startParameters would give. */
export function fieldError(name, text, schema) {
  const field = parameterFields(schema).find((entry) => entry.name === name);
  if (!field) return null;
  const trimmed = String(text ?? '').trim();
  if (!KNOWN_TYPES.includes(field.type) && trimmed === '') return null;
  return fieldValue(field, trimmed).error ?? null;
}

/** The types this page checks; a field of another type is sent as typed (empty: left out). */
const KNOWN_TYPES = ['choice', 'integer', 'real', 'text', 'tuples'];

/** Form values (strings by field name) -> the POST /api/runs body, or {error, field} for the
 * first bad one (in schema order). Numbers become numbers, choices stay as given (the server
 * matches them ignoring case), tuples become lists of lists of numbers ([] for empty text). A
 * field missing from `values` (undefined) is left out, so the server's default applies, except
 * the object; an empty string is an error for objects, choices, numbers and text. Names that
 * are not in the schema are not sent. */
export function startParameters(values, schema) {
  const body = {};
  for (const field of parameterFields(schema)) {
    const raw = values?.[field.name];
    if ((raw === undefined || raw === null) && !field.required) continue;
    const text = String(raw ?? '').trim();
    if (!KNOWN_TYPES.includes(field.type) && text === '') continue;
    const { value, error } = fieldValue(field, text);
    if (error) return { error, field: field.name };
    body[field.name] = value;
  }
  return { body };
}
