// The run's points and its object's surface as typed arrays to draw, the cloud's extent, dot size
// and pick threshold, and the hovered point's text.

import { significant } from './format.js';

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
