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
// GET /api/schema as the server answers it (written from core/request/request_table.cc's table).
const schema = JSON.parse(readFileSync(new URL('./fixtures/api-schema.json', import.meta.url)));
// GET /api/objects, /api/domain and /api/runs/<id>/surface, written from the API's contract
// (issue #20); the end-to-end test checks the live answers have their keys.
const objects = JSON.parse(readFileSync(new URL('./fixtures/api-objects.json', import.meta.url)));
const domain = JSON.parse(readFileSync(new URL('./fixtures/api-domain.json', import.meta.url)));
const surface = JSON.parse(readFileSync(new URL('./fixtures/api-surface.json', import.meta.url)));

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

  test('a top grasp is shown with its recorded contacts, normals and pose', () => {
    const grasp = T.graspOfRank(record, 0);
    assert.deepEqual(grasp.indices, record.grasps[0].indices);
    assert.deepEqual(grasp.contacts, record.grasps[0].contacts);
    assert.equal(grasp.epsilon, record.grasps[0].epsilon);
    assert.deepEqual(grasp.pose, record.grasps[0].pose);
    assert.equal(T.graspOfRank(record, record.grasps.length), null);
    const old = { ...record, grasps: record.grasps.map(({ pose, ...rest }) => rest) };
    assert.equal(T.graspOfRank(old, 0).pose, null, 'grasps recorded before poses have none');
  });

  test('a pose is drawn as x, y, z axes: the columns of its rotation, from its position', () => {
    const { pose } = record.grasps[0];
    const axes = T.poseAxes(pose, 0.5);
    assert.deepEqual(axes.map((a) => [a.axis, a.color]), [['x', '#ff3b30'], ['y', '#34c759'], ['z', '#0a84ff']]);
    for (const [k, axis] of axes.entries()) {
      assert.deepEqual(axis.from, pose.position);
      close(norm(axis.direction), 1, 1e-12);
      closeVector(sub(axis.to, axis.from), axis.direction.map((v) => 0.5 * v), 1e-12);
      for (const other of axes.slice(k + 1)) close(dot(axis.direction, other.direction), 0, 1e-12);
    }
    // Right-handed: x cross y is z.
    const [x, y, z] = axes.map((a) => a.direction);
    closeVector([x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]], z, 1e-12);
    // A quarter turn about z takes x to y and y to -x.
    const quarter = T.poseAxes({ position: [1, 2, 3], orientation: [0, 0, Math.SQRT1_2, Math.SQRT1_2] }, 1);
    closeVector(quarter[0].direction, [0, 1, 0], 1e-15);
    closeVector(quarter[1].direction, [-1, 0, 0], 1e-15);
    closeVector(quarter[2].to, [1, 2, 4], 1e-15);
    assert.deepEqual(T.poseAxes(null, 1), []);
    assert.deepEqual(T.poseAxes({ position: [0, 0, 0], orientation: [0, 0, 0, 0] }, 1), []);
    assert.deepEqual(T.poseAxes({ position: [0, 0], orientation: [0, 0, 0, 1] }, 1), []);
  });

  test('grasps of 3 and 5 fingers: every contact looked up, a color each', () => {
    const arrays = T.pointArrays(points);
    for (const indices of [[0, 5, 9], [1, 2, 3, 4, 5]]) {
      const run = { ...record, generations: [{ ...record.generations[0], best_grasp: indices }] };
      const grasp = T.graspOfGeneration(run, arrays, 0);
      assert.equal(grasp.contacts.length, indices.length);
      assert.equal(grasp.normals.length, indices.length);
      assert.equal(grasp.pose, null, 'generations record no pose');
    }
    const colors = [0, 1, 2, 3, 4].map(T.contactColor);
    assert.equal(new Set(colors).size, 5, 'five fingers, five colors');
    assert.equal(T.contactColor(0), '#ff6b6b');
  });

  test('the run info tells the hand and the frame', () => {
    assert.equal(T.handText(record), '4 fingers');
    assert.equal(T.frameText(record), 'object · m');
    const constrained = { ...record, frame: { frame_id: 'base_link', unit: 'mm' },
      hand: { ...record.hand, fingers: 3, max_span: 80, exclude_halfspace: [[0, 0, -1, 0.1], [1, 0, 0, 2]],
        exclude_box: [[0, 0, 0, 1, 1, 1]], approach: [[0, 0, 1, 30]] } };
    assert.equal(T.handText(constrained), '3 fingers · span ≤ 80 mm · 2 excluded half-spaces · ' +
      '1 excluded box · approach within 30° of (0, 0, 1)');
    assert.equal(T.frameText(constrained), 'base_link · mm');
    const old = { ...record, frame: { frame_id: null, unit: null } };
    assert.equal(T.frameText(old), 'unknown frame · unknown unit');
    assert.equal(T.handText({ ...record, hand: undefined }), '4 fingers');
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

  test('the URL names the selected and the compared run, the shown grasp and the Domain page', () => {
    const none = { run: null, grasp: null, compare: null, domain: false };
    assert.deepEqual(T.parseHash('#run=3'), { ...none, run: 3 });
    assert.deepEqual(T.parseHash('#run=3&compare=12'), { ...none, run: 3, compare: 12 });
    assert.deepEqual(T.parseHash('#run=x&compare=-1'), none);
    assert.deepEqual(T.parseHash(''), none);
    assert.equal(T.formatHash({ run: 3, compare: null }), '#run=3');
    assert.equal(T.formatHash({ run: 3, compare: 5 }), '#run=3&compare=5');
    assert.equal(T.formatHash({ run: null, compare: null }), '');
    assert.deepEqual(T.parseHash(T.formatHash({ run: 8, compare: 9 })), { ...none, run: 8, compare: 9 });
    // The grasp is the rank the list shows (1: the best); 0, negative or text is none.
    assert.deepEqual(T.parseHash('#run=3&grasp=5'), { ...none, run: 3, grasp: 5 });
    assert.deepEqual(T.parseHash('#grasp=5&run=3&compare=4'), { ...none, run: 3, grasp: 5, compare: 4 });
    for (const bad of ['0', '-2', '2.5', 'x', '']) assert.equal(T.parseHash(`#run=3&grasp=${bad}`).grasp, null, bad);
    assert.equal(T.formatHash({ run: 3, grasp: 5, compare: 4 }), '#run=3&grasp=5&compare=4');
    assert.equal(T.formatHash({ run: null, grasp: 5 }), '', 'a grasp needs its run');
    assert.equal(T.formatHash({ run: 3, grasp: null }), '#run=3');
    // #domain: the Domain page, with or without a run.
    assert.deepEqual(T.parseHash('#domain'), { ...none, domain: true });
    assert.deepEqual(T.parseHash('#run=2&grasp=1&domain'), { ...none, run: 2, grasp: 1, domain: true });
    assert.equal(T.formatHash({ domain: true }), '#domain');
    assert.equal(T.formatHash({ run: 2, grasp: 1, compare: null, domain: true }), '#run=2&grasp=1&domain');
    for (const selection of [{ run: 8, grasp: 3, compare: 9, domain: false }, { ...none, domain: true }]) {
      assert.deepEqual(T.parseHash(T.formatHash(selection)), selection);
    }
  });

  test('numbers and dates are formatted for the lists', () => {
    assert.equal(T.formatEpsilon(0.05028246807993775), '5.028e-2');
    assert.equal(T.formatEpsilon(0), '0');
    assert.equal(T.formatEpsilon(null), '—');
    assert.equal(T.formatMeasures({ epsilon: 0.1 }), '');
    assert.equal(T.formatMeasures({ volume: 0.005793082 }), 'V 5.793e-3');
    assert.equal(T.formatMeasures({ volume: 0.005793082, robust_mean: 0.003489145, robust_p10: 0 }),
      'V 5.793e-3 · robust 3.489e-3 (p10 0)');
    assert.equal(T.formatMeasures({ robust_mean: 0.02, robust_p10: 0.01 }), 'robust 2.000e-2 (p10 1.000e-2)');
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
      options: ['duck', 'ellipsoid42', 'torus'], labels: ['duck', 'ellipsoid42', 'torus'], step: null,
      min: null, max: null, default: 'duck', title: 'the built-in object to plan on\none of duck, ellipsoid42 or torus' });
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
      mutation_scheme: 'galib', friction_half_angle_deg: 10, cone_edges: 8, metric: 'L1', fingers: 4,
      max_span: 0, min_separation: 0, exclude_halfspace: [], exclude_box: [], approach: [], top_k: 20,
      feedback_every: 1, time_limit_s: 0, frame_id: 'object', unit: 'm', points: 1200 } });
  });

  test('tuples fields are text inputs of tuples separated by ";", sent as lists of numbers', () => {
    const fields = T.formFields(schema);
    const halfspace = byName(fields, 'exclude_halfspace');
    assert.deepEqual([halfspace.label, halfspace.kind, halfspace.default, halfspace.placeholder],
      ['Exclude halfspace', 'tuples', '', 'NX,NY,NZ,D; NX,NY,NZ,D; …']);
    assert.match(halfspace.title, /^no contact at the points p/);
    assert.match(halfspace.title, /tuples NX,NY,NZ,D separated by ';' \(at most 64 tuples; empty: none\)$/);
    assert.equal(byName(fields, 'approach').placeholder, 'DX,DY,DZ,DEG', 'one tuple at most: no ";" hint');
    const values = defaults(fields);
    const body = (extra) => T.startParameters({ ...values, ...extra }, schema);
    assert.deepEqual(body({ exclude_halfspace: ' 0, 0,-1,0.1 ;1,0,0,2.5e-1; ' }).body.exclude_halfspace,
      [[0, 0, -1, 0.1], [1, 0, 0, 0.25]]);
    assert.deepEqual(body({ exclude_box: '-1,-1,-1,1,1,1' }).body.exclude_box, [[-1, -1, -1, 1, 1, 1]]);
    for (const [field, text, message] of [
      ['exclude_halfspace', '0,0,-1', "exclude_halfspace: '0,0,-1' has 3 numbers, expected 4 (NX,NY,NZ,D); " +
        "separate tuples with ';'"],
      ['exclude_halfspace', '0,0,-1,0.1;1,0,0', "exclude_halfspace: tuple 2 ('1,0,0') has 3 numbers, expected 4 " +
        "(NX,NY,NZ,D); separate tuples with ';'"],
      ['exclude_halfspace', '0,0,-1,0.1,1,0,0,2', "exclude_halfspace: '0,0,-1,0.1,1,0,0,2' has 8 numbers, " +
        "expected 4 (NX,NY,NZ,D); separate tuples with ';'"],
      ['exclude_box', '0,0,0,1,1,z', "exclude_box: '0,0,0,1,1,z': 'z' is not a number (expected X0,Y0,Z0,X1,Y1,Z1)"],
      ['approach', '0,0,1,,', "approach: '0,0,1,,' has 5 numbers, expected 4 (DX,DY,DZ,DEG); separate tuples with ';'"],
      ['approach', '0,0,1,30;1,0,0,30', 'approach: 2 tuples given, at most 1 tuple'],
      ['approach', '0,0,1,Infinity', "approach: '0,0,1,Infinity': 'Infinity' is not a number (expected DX,DY,DZ,DEG)"],
    ]) {
      assert.deepEqual(body({ [field]: text }), { error: message, field }, `${field}=${text}`);
      assert.equal(T.fieldError(field, text, schema), message, 'checked as typed too');
    }
    assert.equal(T.fieldError('exclude_halfspace', '0,0,-1,0.1', schema), null);
    assert.equal(T.fieldError('exclude_halfspace', '', schema), null, 'empty: no tuple');
    assert.deepEqual(T.tuplesText([[0, 0, -1, 0.1], [1, 2, 3, 4]]), '0,0,-1,0.1;1,2,3,4');
  });

  test('text fields are text inputs of at most max_items characters; fingers is a number', () => {
    const fields = T.formFields(schema);
    const frame = byName(fields, 'frame_id');
    assert.deepEqual([frame.label, frame.kind, frame.default, frame.maxLength], ['Frame id', 'text', 'object', 256]);
    assert.match(frame.title, /1 to 256 characters; default object$/);
    const fingers = byName(fields, 'fingers');
    assert.deepEqual([fingers.kind, fingers.step, fingers.min, fingers.max, fingers.default], ['number', '1', 3, 5, '4']);
    const values = defaults(fields);
    assert.equal(T.startParameters({ ...values, frame_id: ' base_link ' }, schema).body.frame_id, 'base_link');
    assert.deepEqual(T.startParameters({ ...values, frame_id: '' }, schema),
      { error: 'frame_id: expected 1 to 256 characters', field: 'frame_id' });
    assert.deepEqual(T.startParameters({ ...values, frame_id: 'x'.repeat(257) }, schema),
      { error: 'frame_id: expected 1 to 256 characters', field: 'frame_id' });
    assert.deepEqual(T.startParameters({ ...values, fingers: '6' }, schema),
      { error: 'fingers: expected an integer in [3, 5]', field: 'fingers' });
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
      { name: 'tag', type: 'colour', default: null, help: 'a type this page does not know' }] };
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
    assert.throws(() => T.formFields({ objects: [], fields: [{ name: 't', type: 'tuples' }] }), /t has no arity/);
  });
});

describe('uploaded objects (fixtures/api-objects.json)', () => {
  test('uploaded objects are labelled by name, kind and size', () => {
    assert.equal(T.uploadLabel(objects.uploaded[1]), 'bunny (uploaded mesh, 1000 faces)');
    assert.equal(T.uploadLabel(objects.uploaded[0]), 'scan (uploaded points, 3000 points)');
    assert.equal(T.uploadLabel({ ...objects.uploaded[1], faces: 1 }), 'bunny (uploaded mesh, 1 face)');
    assert.equal(T.uploadLabel({ ...objects.uploaded[1], faces: null }), 'bunny (uploaded mesh)');
  });

  test('the object select offers the built-in objects, then the uploaded ones, newest first', () => {
    const fields = T.formFields(T.withUploads(schema, objects));
    const object = fields.find((field) => field.name === 'object');
    assert.deepEqual(object.options, ['duck', 'ellipsoid42', 'torus', 'upload:4', 'upload:3']);
    assert.deepEqual(object.labels, ['duck', 'ellipsoid42', 'torus', 'scan (uploaded points, 3000 points)',
      'bunny (uploaded mesh, 1000 faces)']);
    assert.equal(object.default, 'duck');
    assert.match(object.title, /^the object to plan on: built in, or a file uploaded here\n/);
    assert.deepEqual(fields.map((field) => field.name), ['object', ...schema.fields.map((field) => field.name)],
      'uploads add choices, not controls');
    // Without uploads (or before GET /api/objects answers) the form is the schema's alone.
    assert.deepEqual(T.formFields(T.withUploads(schema, null)), T.formFields(schema));
    assert.deepEqual(T.formFields(T.withUploads(schema, { ...objects, uploaded: [] }))[0].options, schema.objects);
  });

  test('a run on an uploaded object is posted by its reference; an unknown one is refused', () => {
    const grown = T.withUploads(schema, objects);
    assert.deepEqual(T.startParameters({ object: 'upload:3', population: '30' }, grown),
      { body: { object: 'upload:3', population: 30 } });
    assert.deepEqual(T.startParameters({ object: 'upload:9' }, grown).field, 'object');
    assert.deepEqual(T.startParameters({ object: 'upload:3' }, schema).field, 'object',
      'not without the list');
    assert.equal(T.fieldError('object', 'upload:4', grown), null);
  });

  test('files of a type or size the server refuses are not sent, in its words', () => {
    assert.equal(T.fileExtension('bunny.OBJ'), '.obj');
    assert.equal(T.fileExtension('C:\\scans\\part.v2.Stl'), '.stl');
    assert.equal(T.fileExtension('.obj'), '', 'a dot file has no extension');
    assert.equal(T.fileExtension('README'), '');
    assert.equal(T.uploadProblem({ name: 'bunny.obj', size: 1234 }, objects), null);
    assert.equal(T.uploadProblem({ name: 'scan.PTS', size: 1 }, objects), null);
    assert.equal(T.uploadProblem({ name: 'bunny.exe', size: 10 }, objects),
      'bunny.exe: unsupported file type; expected one of .obj, .stl, .ply, .off, .dae, .gltf, .glb, .xyz, .txt, .pts');
    assert.equal(T.uploadProblem({ name: 'mesh', size: 10 }, objects).startsWith('mesh: unsupported file type'), true);
    assert.equal(T.uploadProblem({ name: 'huge.stl', size: objects.max_upload_bytes + 1 }, objects),
      'the file of 67108865 bytes is over the upload limit of 67108864 bytes');
    assert.equal(T.uploadProblem({ name: 'huge.stl', size: objects.max_upload_bytes }, objects), null);
    assert.equal(T.uploadProblem({ name: 'bunny.exe', size: 10 }, null), null, 'unknown limits: the server decides');
  });

  test('the start panel tells what was stored', () => {
    assert.equal(T.uploadedText(objects.uploaded[1]),
      'Uploaded bunny.obj: a mesh of 502 vertices and 1000 faces (normals: mesh faces). Selected for the next run.');
    assert.equal(T.uploadedText(objects.uploaded[0], true), 'scan.xyz was uploaded before as "scan", ' +
      '3000 points (normals: estimated (12 nearest neighbours)). Selected for the next run.');
  });
});

describe('surface, picking and compare', () => {
  test('a mesh surface becomes typed arrays; anything else is no surface', () => {
    const arrays = T.surfaceArrays(surface);
    assert.ok(arrays.vertices instanceof Float32Array && arrays.faces instanceof Uint32Array);
    assert.deepEqual([arrays.vertexCount, arrays.faceCount, arrays.vertices.length, arrays.faces.length], [4, 4, 12, 12]);
    assert.equal(T.surfaceArrays({ kind: 'points', vertex_count: 0, face_count: 0, vertices: [], faces: [],
      message: 'a point set has no surface' }), null);
    assert.equal(T.surfaceArrays({ kind: 'unavailable', message: 'gone' }), null);
    assert.equal(T.surfaceArrays(null), null);
    assert.throws(() => T.surfaceArrays({ ...surface, face_count: 5 }), /expected 4 vertices and 5 faces/);
    assert.throws(() => T.surfaceArrays({ ...surface, faces: [0, 1, 4, ...surface.faces.slice(3)] }),
      /a face uses vertex 4 of 4/);
  });

  test('a point is told by index, position and normal to 4 significant digits', () => {
    const arrays = T.pointArrays(points);
    const info = T.pointInfo(arrays, 3);
    assert.deepEqual(info.position, [...arrays.positions.slice(9, 12)]);
    assert.deepEqual(info.normal, [...arrays.normals.slice(9, 12)]);
    assert.equal(T.pointInfo(arrays, arrays.count), null);
    assert.equal(T.pointInfo(arrays, -1), null);
    assert.equal(T.pointInfo({ ...arrays, normals: null }, 0).normal, null);
    assert.deepEqual(T.pointText({ index: 12, position: [0.123456, -0.5, 1], normal: [0.000123456, -12345.6, 1e-9] }),
      ['point 12', 'position 0.1235, -0.5, 1', 'normal 0.0001235, -12350, 1e-9']);
    assert.equal(T.pointText({ index: 0, position: [0, 0, 0], normal: null })[2], 'normal not recorded');
    const [, position] = T.pointText(info);
    for (const number of position.replace('position ', '').split(', ')) {
      assert.ok(number.replace(/^-|e.*$|\./g, '').replace(/^0+/, '').length <= 4, number);
    }
  });

  test('the pick threshold follows the object size and the dot size', () => {
    assert.equal(T.pickThreshold(2, 300), 2 * T.pickThreshold(1, 300));
    assert.ok(T.pickThreshold(1, 300) > T.pickThreshold(1, 30000), 'denser clouds, finer picking');
    assert.ok(T.pickThreshold(1, 300) > T.pointSize(1, 300) / 2, 'the whole dot is under the cursor');
    assert.equal(T.pointSize(1, 1), 0.1);
    assert.equal(T.pointSize(1, 1e8), 0.012);
  });

  test('a clicked point selects the best top grasp using it', () => {
    const grasps = record.grasps;
    assert.ok(grasps.length >= 2, 'the fixture has several grasps');
    const used = (rank) => new Set(grasps[rank].indices);
    for (const index of grasps[0].indices) assert.equal(T.bestGraspWith(record, index), 0);
    const later = grasps.findIndex((grasp, rank) => rank > 0 && grasp.indices.some((i) => !used(0).has(i)));
    const index = grasps[later].indices.find((i) => !used(0).has(i));
    const expected = grasps.findIndex((grasp) => grasp.indices.includes(index));
    assert.ok(expected > 0 && expected <= later);
    assert.equal(T.bestGraspWith(record, index), expected);
    const unused = Array.from({ length: points.count }, (_, i) => i)
      .find((i) => grasps.every((grasp) => !grasp.indices.includes(i)));
    assert.equal(T.bestGraspWith(record, unused), null);
    assert.equal(T.bestGraspWith({ ...record, grasps: [] }, index), null);
    assert.equal(T.bestGraspWith(null, 0), null);
  });

  test('two views share a camera only on the same object, source and point count', () => {
    assert.equal(T.camerasLinked(record, { ...record, id: 2, search: { ...record.search, method: 'random' } }), true);
    assert.equal(T.camerasLinked(record, { ...record, object: { ...record.object, num_points: 41 } }), false);
    assert.equal(T.camerasLinked(record, { ...record, object: { ...record.object, name: 'torus' } }), false);
    assert.equal(T.camerasLinked(record, { ...record, object: { ...record.object, source: 'upload:3' } }), false);
    assert.equal(T.camerasLinked(record, null), false);
    assert.equal(T.camerasLinked(null, record), false);
  });

  test('exports and screenshots are saved as graspga-run-<id>.<ext>', () => {
    assert.deepEqual(T.EXPORT_FORMATS.map((entry) => entry.format), ['json', 'csv', 'ply', 'yaml', 'mcap']);
    assert.equal(T.mcapViewUrl(3), 'mcap.html?src=%2Fapi%2Fruns%2F3%2Fexport%3Fformat%3Dmcap');
    assert.equal(T.exportFileName(3, 'png'), 'graspga-run-3.png');
    assert.equal(T.exportFileName(12, 'csv'), 'graspga-run-12.csv');
  });
});

describe('domain page (fixtures/api-domain.json)', () => {
  const view = T.domainView(domain);

  test('the servers, as they advertise themselves', () => {
    assert.deepEqual([view.domain, view.actionName, view.watching, view.message], [0, 'graspga/plan_grasps', true, '']);
    assert.deepEqual(view.servers[0], { id: '01020304-0506-0708-090a-0b0c00000000', short: '01020304-0506',
      host: 'fake', pid: 1, workers: 2, running: 2, queued: '1/16', accepting: true });
    assert.equal(view.servers[1].accepting, false);
  });

  test('every goal in flight with its progress, server and whether it may be canceled here', () => {
    assert.deepEqual(view.goals.map((goal) => goal.short), ['6b1f7d2e', '9a8b7c6d', 'c0ffee00']);
    const [mine, theirs, queued] = view.goals;
    assert.deepEqual(mine, { goalId: '6b1f7d2e-3c4a-4b5d-8e9f-0a1b2c3d4e5f', short: '6b1f7d2e', object: 'duck',
      method: 'ga', status: 'executing', generation: 15, generations: 60, progress: 0.25, progressText: '15 / 60',
      bestEpsilon: '5.028e-2', unique: 12, server: 'fake · 01020304-0506', startedHere: true, runId: 7 });
    assert.deepEqual([theirs.startedHere, theirs.runId, theirs.bestEpsilon, theirs.progress], [false, null, '—', 0.3]);
    assert.deepEqual([queued.generation, queued.progress, queued.progressText, queued.unique, queued.server,
      queued.startedHere], [null, null, '—', '—', '—', true]);
    // A goal started here before its first generation, as the server fills it in.
    const fresh = T.domainView({ ...domain, goals: [{ ...domain.goals[0], generation: -1, generations: 0,
      best_epsilon: 0, unique: 0, server: '' }] }).goals[0];
    assert.deepEqual([fresh.generation, fresh.generations, fresh.progress, fresh.progressText, fresh.server],
      [null, null, null, '—', '—']);
    const past = T.domainView({ ...domain, goals: [{ ...domain.goals[0], generation: 70 }] });
    assert.equal(past.goals[0].progress, 1, 'clamped');
    assert.equal(T.domainView({ ...domain, goals: [{ ...domain.goals[0], server: 'elsewhere' }] }).goals[0].server,
      'elsewhere', 'a server not in the list is shown as named');
  });

  test('no answer yet is an empty domain', () => {
    assert.deepEqual(T.domainView(null), { domain: null, actionName: '', watching: false, message: '',
      servers: [], goals: [] });
  });
});

test('the fixture is a graspga.run/1 record as the server sends it', () => {
  assert.equal(record.schema, 'graspga.run/1');
  for (const key of ['id', 'status', 'message', 'object', 'contact_model', 'search', 'hand', 'frame',
    'generations', 'grasps']) {
    assert.ok(key in record, key);
  }
  assert.equal(points.count, record.object.num_points);
  const d = record.hand.fingers;
  assert.ok(record.grasps.every((g) => g.indices.length === d && g.contacts.length === d && g.normals.length === d));
  assert.ok(record.grasps.every((g) => g.pose.position.length === 3 && g.pose.orientation.length === 4));
  assert.ok(record.generations.every((g) => g.best_grasp.length === d));
});
