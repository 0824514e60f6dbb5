// The page's data contract: transforms.js on what `graspga serve` really answers
// (fixtures/api-duck-ga.json, captured by fixtures/capture.py from a real graspga-offline run),
// and the friction-cone convention of docs/contact-model.md.
//
//   node --test test/transforms.test.js

import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { describe, test } from 'node:test';
import * as T from '../src/transforms.js';

const fixture = JSON.parse(readFileSync(new URL('./fixtures/api-duck-ga.json', import.meta.url)));
const { record, points } = fixture;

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

describe('run list, URL and start form', () => {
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

  test('the start form gives the POST /api/runs body or names the bad field', () => {
    const values = Object.fromEntries(Object.entries(T.START_FIELDS).map(([k, f]) => [k, String(f.default)]));
    assert.deepEqual(T.startParameters(values).body, { object: 'duck', method: 'ga', points: 1200,
      population: 100, generations: 100, seed: 1, half_angle: 10, cone_edges: 8, metric: 'l1' });
    for (const [field, value] of [['object', 'cube'], ['points', '3'], ['points', '1.5'],
      ['population', ''], ['half_angle', '90'], ['half_angle', '0'], ['cone_edges', '65'],
      ['metric', 'l2'], ['generations', 'many']]) {
      const answer = T.startParameters({ ...values, [field]: value });
      assert.equal(answer.field, field, `${field}=${value}`);
      assert.match(answer.error, new RegExp(`^${field}: expected`));
    }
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
