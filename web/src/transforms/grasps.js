// Grasps to show: a record's top grasp of a rank, the best one using a point, a generation's best
// grasp looked up in the points, and a grasp pose's axes.

import { AXIS_COLORS } from './colors.js';

/** The `rank`-th best grasp of a record, or null; `pose` is null for grasps recorded before
 * poses. */
export function graspOfRank(record, rank) {
  const grasp = record?.grasps?.[rank];
  if (!grasp) return null;
  return { indices: grasp.indices, contacts: grasp.contacts, normals: grasp.normals,
    epsilon: grasp.epsilon, pose: grasp.pose ?? null, rank, generation: null,
    volume: grasp.volume ?? null, robust_mean: grasp.robust_mean ?? null,
    robust_p10: grasp.robust_p10 ?? null, hand: grasp.hand ?? null };
}

/** The rank of the best top grasp of a record that uses point `index`, or null if none does
 * (the record's grasps are in rank order). */
export function bestGraspWith(record, index) {
  const rank = (record?.grasps ?? []).findIndex((grasp) => grasp.indices.includes(index));
  return rank < 0 ? null : rank;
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
