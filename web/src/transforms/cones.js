// Friction cones (docs/contact-model.md): the friction coefficient, a contact's tangent basis,
// the linearized cone's edges, and the cone to draw at a contact.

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
