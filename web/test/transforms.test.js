// The page's data contract: transforms.js on what `graspga serve` really answers
// (fixtures/api-duck-ga.json, captured by fixtures/capture.py from a real graspga-offline run;
// fixtures/api-schema.json, its GET /api/schema), and the friction-cone convention of
// docs/contact-model.md.
//
//   node --test test/transforms.test.js

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { describe, test } from 'node:test';
import * as T from '../src/transforms.js';

const fixture = JSON.parse(readFileSync(new URL('./fixtures/api-duck-ga.json', import.meta.url)));
const { record, points } = fixture;
// GET /api/schema as the server answers it (written from core/plan_parameters.cc's table).
const schema = JSON.parse(readFileSync(new URL('./fixtures/api-schema.json', import.meta.url)));

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const norm = (a) => Math.hypot(...a);
const close = (actual, expected, tolerance = 1e-12) => {
  assert.ok(Math.abs(actual - expected) <= tolerance, `${actual} != ${expected}`);
};
const closeVector = (actual, expected, tolerance = 1e-12) => {
  actual.forEach((value, k) => close(value, expected[k], tolerance));
};

/** A seeded generator (mulberry32) for the property tests. */
function random(seed) {
  let a = seed;
  return () => {
    a = (a + 0x6d2b79f5) | 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
function randomUnit(next) {
  for (;;) {
    const v = [2 * next() - 1, 2 * next() - 1, 2 * next() - 1];
    if (norm(v) > 0.1 && norm(v) <= 1) return v.map((x) => x / norm(v));
  }
}

describe('friction cones (docs/contact-model.md)', () => {
  const mu = Math.tan((10 * Math.PI) / 180);

  test('mu is tan(half-angle): 0.17633 for the default 10 degrees', () => {
    close(T.frictionCoefficient(10), 0.17632698070846498, 1e-15);
  });

  test('the tangent basis uses e_x unless |n_x| >= 0.9, then e_y', () => {
    const z = T.tangentBasis([0, 0, 1]);
    closeVector(z.t1, [0, 1, 0]); // normalize(e_z x e_x)
    closeVector(z.t2, [-1, 0, 0]); // e_z x t1
    const x = T.tangentBasis([1, 0, 0]);
    closeVector(x.t1, [0, 0, 1]); // normalize(e_x x e_y)
    closeVector(x.t2, [0, -1, 0]);
    const edge = T.tangentBasis([0.9, Math.sqrt(1 - 0.81), 0]); // |n_x| = 0.9 -> e_y
    closeVector(edge.t1, [0, 0, 1]);
  });

  test('edge j is n + mu (cos(2 pi j/m) t1 + sin(2 pi j/m) t2)', () => {
    const edges = T.coneEdges([0, 0, 1], 10, 8);
    assert.equal(edges.length, 8);
    closeVector(edges[0], [0, mu, 1]);
    closeVector(edges[2], [-mu, 0, 1]);
    closeVector(edges[4], [0, -mu, 1]);
    closeVector(edges[1], [-mu * Math.SQRT1_2, mu * Math.SQRT1_2, 1]);
  });

  test('on random normals: unit normal component, tangential length mu, orthonormal basis', () => {
    const next = random(7);
    for (let i = 0; i < 500; ++i) {
      const n = randomUnit(next);
      const halfAngle = 1 + 60 * next();
      const m = 3 + Math.floor(next() * 30);
      const { t1, t2 } = T.tangentBasis(n);
      close(norm(t1), 1, 1e-12);
      close(norm(t2), 1, 1e-12);
      close(dot(n, t1), 0, 1e-12);
      close(dot(n, t2), 0, 1e-12);
      close(dot(t1, t2), 0, 1e-12);
      for (const f of T.coneEdges(n, halfAngle, m)) {
        close(dot(f, n), 1, 1e-12);
        close(norm(sub(f, n)), T.frictionCoefficient(halfAngle), 1e-12);
      }
    }
  });

  test('the edges of m are those of 2m with even index', () => {
    const n = randomUnit(random(3));
    const m4 = T.coneEdges(n, 10, 4);
    const m8 = T.coneEdges(n, 10, 8);
    m4.forEach((f, j) => closeVector(f, m8[2 * j], 1e-15));
  });

  test('a drawn cone opens from the contact inward along n, to height `length`', () => {
    const contact = record.grasps[0].contacts[0];
    const normal = record.grasps[0].normals[0];
    const cone = T.frictionCone(contact, normal, record.contact_model.friction_half_angle_deg,
      record.contact_model.cone_edges, 0.25);
    assert.equal(cone.pyramid, true);
    assert.deepEqual(cone.apex, contact);
    assert.equal(cone.rim.length, record.contact_model.cone_edges);
    for (const point of cone.rim) {
      const offset = sub(point, contact);
      close(dot(offset, normal), 0.25, 1e-12);
      close(norm(sub(offset, normal.map((x) => x * 0.25))), 0.25 * mu, 1e-12);
    }
  });

  test('without a cone edge count the cone is drawn smooth', () => {
    const cone = T.frictionCone([0, 0, 0], [0, 0, 1], 10, null, 1);
    assert.equal(cone.pyramid, false);
    assert.equal(cone.rim.length, T.SMOOTH_CONE_SEGMENTS);
  });
});

describe('points and grasps', () => {
  test('points become Float32Arrays of count x 3', () => {
    const arrays = T.pointArrays(points);
    assert.equal(arrays.count, record.object.num_points);
    assert.ok(arrays.positions instanceof Float32Array);
    assert.equal(arrays.positions.length, 3 * points.count);
    assert.equal(arrays.normals.length, 3 * points.count);
    assert.equal(T.pointArrays({ ...points, normals: null }).normals, null);
    assert.throws(() => T.pointArrays({ ...points, count: points.count + 1 }), /expected 41 x 3/);
  });

  test('the bounding sphere holds every point', () => {
    const { positions } = T.pointArrays(points);
    const { center, radius } = T.boundingSphere(positions);
    for (let i = 0; i < positions.length; i += 3) {
      assert.ok(norm(sub([positions[i], positions[i + 1], positions[i + 2]], center)) <= radius + 1e-9);
    }
    assert.ok(radius > 0.5 && radius < 2, `duck radius ${radius}`);
    assert.deepEqual(T.boundingSphere(new Float32Array(0)), { center: [0, 0, 0], radius: 1 });
  });

  test('a top grasp is shown with its recorded contacts and normals', () => {
    const grasp = T.graspOfRank(record, 0);
    assert.deepEqual(grasp.indices, record.grasps[0].indices);
    assert.deepEqual(grasp.contacts, record.grasps[0].contacts);
    assert.equal(grasp.epsilon, record.grasps[0].epsilon);
    assert.equal(T.graspOfRank(record, record.grasps.length), null);
  });

  test("a generation's best grasp is looked up in the points", () => {
    const arrays = T.pointArrays(points);
    for (const generation of record.generations) {
      const grasp = T.graspOfGeneration(record, arrays, generation.generation);
      assert.deepEqual(grasp.indices, generation.best_grasp);
      assert.equal(grasp.epsilon, generation.best_epsilon);
      grasp.indices.forEach((index, i) => {
        closeVector(grasp.contacts[i], points.positions.slice(3 * index, 3 * index + 3), 1e-6);
        closeVector(grasp.normals[i], points.normals.slice(3 * index, 3 * index + 3), 1e-6);
      });
    }
    // The recorded grasps are the same points (the record copies them from the point set).
    const best = record.grasps[0];
    best.indices.forEach((index, i) => closeVector(best.contacts[i],
      points.positions.slice(3 * index, 3 * index + 3), 0));
    assert.equal(T.graspOfGeneration(record, arrays, 99), null);
    const broken = { ...record, generations: [{ ...record.generations[0], best_grasp: [0, 1, 2, 40] }] };
    assert.equal(T.graspOfGeneration(broken, arrays, 0), null);
  });
});

describe('live updates and charts', () => {
  test('a generation event appends (or replaces) without touching the old record', () => {
    const start = { ...record, generations: record.generations.slice(0, 2) };
    const next = T.withGeneration(start, record.generations[2]);
    assert.equal(start.generations.length, 2);
    assert.deepEqual(next.generations, record.generations.slice(0, 3));
    const again = T.withGeneration(next, { ...record.generations[1], mean_fitness: 1 });
    assert.equal(again.generations.length, 3);
    assert.equal(again.generations[1].mean_fitness, 1);
    assert.deepEqual(T.withGeneration(next, record.generations[0]).generations.map((g) => g.generation),
      [0, 1, 2]);
  });

  test('a status event updates status and counters', () => {
    const row = { ...fixture.run_row, status: 'canceled', message: 'stop', evaluations: 7 };
    const updated = T.withRunRow(record, row);
    assert.equal(updated.status, 'canceled');
    assert.equal(updated.message, 'stop');
    assert.equal(updated.evaluations, 7);
    assert.equal(updated.grasps, record.grasps);
  });

  test('the charts get one point per generation', () => {
    const series = T.chartSeries(record);
    for (const key of ['best', 'mean', 'unique']) assert.equal(series[key].length, record.generations.length);
    assert.deepEqual(series.best[0], [0, record.generations[0].best_epsilon]);
    assert.deepEqual(series.mean.at(-1), [3, record.generations[3].mean_fitness]);
    assert.deepEqual(series.unique.map((p) => p[1]), record.generations.map((g) => g.unique_force_closure));
    assert.deepEqual(T.chartSeries(null), { best: [], mean: [], unique: [] });
  });

  test('axis ticks are round and cover the range', () => {
    assert.deepEqual(T.niceTicks(0, 0.05, 5), [0, 0.01, 0.02, 0.03, 0.04, 0.05]);
    assert.deepEqual(T.niceTicks(0, 18, 4), [0, 5, 10, 15]);
    assert.deepEqual(T.niceTicks(2, 2), [2]);
    const ticks = T.niceTicks(0, 0.0068, 4);
    assert.ok(ticks.length >= 3 && ticks[0] === 0 && ticks.at(-1) <= 0.0068);
  });
});

describe('run list and URL', () => {
  const rows = [
    { ...fixture.run_row, id: 3, object_name: 'torus', method: 'ga', status: 'running' },
    { ...fixture.run_row, id: 2, object_name: 'duck', method: 'random' },
    { ...fixture.run_row, id: 1 },
  ];

  test('a run row summarises object, method, status, best epsilon, unique count, date', () => {
    const summary = T.runSummary(fixture.run_row);
    assert.deepEqual(summary, { id: 1, object: 'duck', method: 'ga', status: 'succeeded',
      bestEpsilon: fixture.run_row.best_epsilon, uniqueForceClosure: fixture.run_row.unique_force_closure,
      created: fixture.run_row.created_at, goalId: null });
  });

  test('the filter keeps rows matching every word', () => {
    assert.deepEqual(T.filterRuns(rows, '').map((r) => r.id), [3, 2, 1]);
    assert.deepEqual(T.filterRuns(rows, 'duck').map((r) => r.id), [2, 1]);
    assert.deepEqual(T.filterRuns(rows, 'DUCK ga').map((r) => r.id), [1]);
    assert.deepEqual(T.filterRuns(rows, 'running').map((r) => r.id), [3]);
    assert.deepEqual(T.filterRuns(rows, '#2').map((r) => r.id), [2]);
    assert.deepEqual(T.filterRuns(rows, 'cube').map((r) => r.id), []);
  });

  test('compare candidates: same object first, never the run itself', () => {
    assert.deepEqual(T.compareCandidates(rows, record).map((r) => r.id), [2, 3]);
  });

  test('the URL names the selected and the compared run', () => {
    assert.deepEqual(T.parseHash('#run=3'), { run: 3, compare: null });
    assert.deepEqual(T.parseHash('#run=3&compare=12'), { run: 3, compare: 12 });
    assert.deepEqual(T.parseHash('#run=x&compare=-1'), { run: null, compare: null });
    assert.deepEqual(T.parseHash(''), { run: null, compare: null });
    assert.equal(T.formatHash({ run: 3, compare: null }), '#run=3');
    assert.equal(T.formatHash({ run: 3, compare: 5 }), '#run=3&compare=5');
    assert.equal(T.formatHash({ run: null, compare: null }), '');
    assert.deepEqual(T.parseHash(T.formatHash({ run: 8, compare: 9 })), { run: 8, compare: 9 });
  });

  test('numbers and dates are formatted for the lists', () => {
    assert.equal(T.formatEpsilon(0.05028246807993775), '5.028e-2');
    assert.equal(T.formatEpsilon(0), '0');
    assert.equal(T.formatEpsilon(null), '—');
    assert.equal(T.formatDate('2026-12-12T09:05:31.123+00:00', { zone: 'UTC' }), '2026-12-12 09:05');
    assert.equal(T.formatDate('2026-12-12T09:05:31.123+00:00', { zone: 'UTC', short: true }), '12-12 09:05');
    assert.equal(T.formatDate(null), '');
  });

});

describe('start form from /api/schema (fixtures/api-schema.json)', () => {
  const byName = (fields, name) => fields.find((field) => field.name === name);
  const defaults = (fields) => Object.fromEntries(fields.map((field) => [field.name, field.default]));

  test('labels come from the names, with the unit once', () => {
    assert.equal(T.fieldLabel('friction_half_angle_deg', 'deg'), 'Friction half angle (deg)');
    assert.equal(T.fieldLabel('time_limit_s', 's'), 'Time limit (s)');
    assert.equal(T.fieldLabel('top_k'), 'Top k');
    assert.equal(T.fieldLabel('mutation_scheme', ''), 'Mutation scheme');
    assert.equal(T.fieldLabel('span', 'mm'), 'Span (mm)');
    assert.equal(T.fieldLabel('s', 's'), 'S (s)');
  });

  test('ranges read as the server writes them; huge integer bounds are clamped', () => {
    const seed = byName(schema.fields, 'seed');
    assert.ok(seed.max > Number.MAX_SAFE_INTEGER, '2^63 - 1 is rounded by JSON.parse');
    assert.deepEqual(T.fieldBounds(seed), { min: 0, max: Number.MAX_SAFE_INTEGER, minOpen: false, maxOpen: false });
    assert.equal(T.rangeText(byName(schema.fields, 'population')), '[2, 1000000]');
    assert.equal(T.rangeText(byName(schema.fields, 'friction_half_angle_deg')), '(0, 90)');
    assert.equal(T.rangeText(byName(schema.fields, 'method')), 'ga, random or explore');
    assert.equal(T.rangeText({ type: 'real', min: null, max: 1 }), '(-∞, 1]');
  });

  test('one control per schema field, after the object, in the schema\'s order', () => {
    const fields = T.formFields(schema);
    assert.deepEqual(fields.map((f) => f.name), ['object', ...schema.fields.map((f) => f.name)]);
    assert.deepEqual(byName(fields, 'object'), { name: 'object', label: 'Object', kind: 'select',
      options: ['duck', 'ellipsoid42', 'torus'], step: null, min: null, max: null, default: 'duck',
      title: 'the built-in object to plan on\none of duck, ellipsoid42 or torus' });
    // A field the hard-coded form never had.
    const scheme = byName(fields, 'mutation_scheme');
    assert.equal(scheme.label, 'Mutation scheme');
    assert.equal(scheme.kind, 'select');
    assert.deepEqual(scheme.options, ['galib', 'gene']);
    assert.equal(scheme.default, 'galib');
    assert.match(scheme.title, /^GAlib's flip mutator/);
    assert.deepEqual(byName(fields, 'metric').options, ['L1', 'Linf']);
    const population = byName(fields, 'population');
    assert.deepEqual([population.kind, population.step, population.min, population.max, population.default],
      ['number', '1', 2, 1000000, '100']);
    const half = byName(fields, 'friction_half_angle_deg');
    assert.deepEqual([half.label, half.kind, half.step, half.min, half.max, half.default],
      ['Friction half angle (deg)', 'number', 'any', 0, 90, '10']);
    assert.equal(half.title, 'friction cone half-angle; mu = tan of it\na number in (0, 90) deg; default 10 deg');
    assert.equal(byName(fields, 'time_limit_s').label, 'Time limit (s)');
    assert.equal(byName(fields, 'seed').max, Number.MAX_SAFE_INTEGER);
    assert.equal(byName(fields, 'crossover_probability').default, '0.9');
  });

  test('the defaults give the body of POST /api/runs, numbers as numbers', () => {
    const answer = T.startParameters(defaults(T.formFields(schema)), schema);
    assert.deepEqual(answer, { body: { object: 'duck', method: 'ga', seed: 1, population: 100,
      generations: 100, crossover_probability: 0.9, mutation_probability: 0.48, selection: 'paper',
      mutation_scheme: 'galib', friction_half_angle_deg: 10, cone_edges: 8, metric: 'L1', top_k: 20,
      feedback_every: 1, time_limit_s: 0, points: 1200 } });
  });

  test('a bad value names its field and what it takes', () => {
    const values = defaults(T.formFields(schema));
    for (const [field, value, message] of [
      ['object', 'cube', 'object: expected one of duck, ellipsoid42 or torus'],
      ['object', '', 'object: expected one of duck, ellipsoid42 or torus'],
      ['method', 'hill', 'method: expected one of ga, random or explore'],
      ['metric', 'L2', 'metric: expected one of L1 or Linf'],
      ['population', '1', 'population: expected an integer in [2, 1000000]'],
      ['population', '', 'population: expected an integer in [2, 1000000]'],
      ['points', '1.5', 'points: expected an integer in [4, 100000000]'],
      ['generations', 'many', 'generations: expected an integer in [1, 1000000]'],
      ['cone_edges', '0x10', 'cone_edges: expected an integer in [3, 64]'],
      ['seed', '-1', 'seed: expected an integer in [0, 9007199254740991]'],
      ['seed', '9007199254740992', 'seed: expected an integer in [0, 9007199254740991]'],
      ['friction_half_angle_deg', '90', 'friction_half_angle_deg: expected a number in (0, 90) deg'],
      ['friction_half_angle_deg', '0', 'friction_half_angle_deg: expected a number in (0, 90) deg'],
      ['crossover_probability', '1.01', 'crossover_probability: expected a number in [0, 1]'],
      ['time_limit_s', 'Infinity', 'time_limit_s: expected a number in [0, 1000000000] s'],
    ]) {
      assert.deepEqual(T.startParameters({ ...values, [field]: value }, schema), { error: message, field },
        `${field}=${value}`);
    }
  });

  test('inclusive bounds take their ends; numbers and choices are read leniently', () => {
    const values = defaults(T.formFields(schema));
    const body = (extra) => T.startParameters({ ...values, ...extra }, schema).body;
    assert.equal(body({ crossover_probability: '1' }).crossover_probability, 1);
    assert.equal(body({ crossover_probability: '0' }).crossover_probability, 0);
    assert.equal(body({ seed: String(Number.MAX_SAFE_INTEGER) }).seed, Number.MAX_SAFE_INTEGER);
    assert.equal(body({ population: ' 1e3 ' }).population, 1000);
    assert.equal(body({ friction_half_angle_deg: '89.5' }).friction_half_angle_deg, 89.5);
    assert.equal(body({ mutation_probability: '.25' }).mutation_probability, 0.25);
    // The server matches choices ignoring case; they are sent as given.
    assert.equal(body({ metric: 'linf' }).metric, 'linf');
    assert.equal(body({ method: 'GA' }).method, 'GA');
  });

  test('the first bad field in schema order is reported', () => {
    const values = { ...defaults(T.formFields(schema)), points: '2', population: '1', method: 'x' };
    assert.equal(T.startParameters(values, schema).field, 'method');
    assert.equal(T.startParameters({ ...values, method: 'ga' }, schema).field, 'population');
  });

  test('fields missing from the values take the server defaults; the object is required', () => {
    assert.deepEqual(T.startParameters({ object: 'torus', population: '30' }, schema),
      { body: { object: 'torus', population: 30 } });
    assert.deepEqual(T.startParameters({ population: '30' }, schema),
      { error: 'object: expected one of duck, ellipsoid42 or torus', field: 'object' });
    assert.deepEqual(T.startParameters({ object: 'duck', half_angle: '12', cone: '4' }, schema),
      { body: { object: 'duck' } }, 'names not in the schema are not sent');
  });

  test('a field added to the server\'s table shows up and is sent, with no change here', () => {
    const grown = { ...schema, fields: [...schema.fields,
      { name: 'restart_after_generations', type: 'integer', default: 0, min: 0, max: 1000, min_open: false,
        max_open: true, choices: [], unit: '', help: 'restart a stalled population', aliases: [] },
      { name: 'jitter_mm', type: 'real', default: 0.5, min: 0, max: null, min_open: true, max_open: false,
        choices: [], unit: 'mm', help: '', aliases: [] },
      { name: 'tag', type: 'text', default: null, help: 'a type this page does not know' }] };
    const fields = T.formFields(grown);
    const restart = byName(fields, 'restart_after_generations');
    assert.deepEqual([restart.label, restart.kind, restart.min, restart.max, restart.default],
      ['Restart after generations', 'number', 0, 1000, '0']);
    const jitter = byName(fields, 'jitter_mm');
    assert.deepEqual([jitter.label, jitter.step, jitter.min, jitter.max], ['Jitter (mm)', 'any', 0, null]);
    assert.deepEqual([byName(fields, 'tag').kind, byName(fields, 'tag').default], ['text', '']);
    const values = defaults(fields);
    const { body } = T.startParameters({ ...values, restart_after_generations: '7', tag: ' x ' }, grown);
    assert.equal(body.restart_after_generations, 7);
    assert.equal(body.jitter_mm, 0.5);
    assert.equal(body.tag, 'x');
    assert.equal('tag' in T.startParameters(values, grown).body, false, 'an empty unknown-type field is left out');
    assert.deepEqual(T.startParameters({ ...values, restart_after_generations: '1000' }, grown),
      { error: 'restart_after_generations: expected an integer in [0, 1000)', field: 'restart_after_generations' });
    assert.deepEqual(T.startParameters({ ...values, jitter_mm: '0' }, grown),
      { error: 'jitter_mm: expected a number in (0, ∞) mm', field: 'jitter_mm' });
  });

  test('a schema without objects or fields is an error, not an empty form', () => {
    assert.throws(() => T.formFields(null), /^Error: schema: expected/);
    assert.throws(() => T.formFields({ objects: ['duck'] }), /schema: expected/);
    assert.throws(() => T.formFields({ objects: [], fields: [{ type: 'integer' }] }), /a field has no name/);
    assert.throws(() => T.startParameters({ object: 'duck' }, { fields: [] }), /schema: expected/);
    assert.throws(() => T.formFields({ objects: [], fields: [{ name: 'm', type: 'choice' }] }), /m has no choices/);
  });
});

test('the fixture is a graspga.run/1 record as the server sends it', () => {
  assert.equal(record.schema, 'graspga.run/1');
  for (const key of ['id', 'status', 'message', 'object', 'contact_model', 'search', 'generations', 'grasps']) {
    assert.ok(key in record, key);
  }
  assert.equal(points.count, record.object.num_points);
  assert.ok(record.grasps.every((g) => g.indices.length === 4 && g.contacts.length === 4 && g.normals.length === 4));
});
