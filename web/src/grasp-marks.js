// One grasp as the 3D view draws it: a ball at each contact, its inward normal as an arrow and its
// friction cone (a pyramid of the run's cone edges, or smooth), and the grasp's pose as an x/y/z
// = red/green/blue axis triad drawn over the cloud. GraspScene (scene.js) puts them in its grasp
// group and keeps a GraspLooks of its own.

import * as THREE from 'three';
import { AXIS_COLORS, contactColor, frictionCone, poseAxes } from './transforms.js';

/** Unit geometries every grasp reuses (scaled per use); `userData.shared` keeps GraspScene from
 * disposing them. */
const shared = {
  ball: new THREE.SphereGeometry(1, 24, 16),
  head: new THREE.ConeGeometry(1, 1, 16),
};
for (const geometry of Object.values(shared)) geometry.userData.shared = true;

/** The materials of one view's grasps, each made on first use and kept as long as the view. */
export class GraspLooks {
  /** The materials of contact i, made once. */
  contact(i) {
    this.looks ??= [];
    if (!this.looks[i]) {
      const color = new THREE.Color(contactColor(i));
      this.looks[i] = {
        solid: new THREE.MeshStandardMaterial({ color, roughness: 0.45, emissive: color,
          emissiveIntensity: 0.25 }),
        face: new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.2,
          side: THREE.DoubleSide, depthWrite: false }),
        line: new THREE.LineBasicMaterial({ color, transparent: true, opacity: 0.85 }),
      };
    }
    return this.looks[i];
  }

  /** The materials of pose axis k (x, y, z), made once; drawn over the cloud so the triad at
   * the contacts' centre stays visible inside the object. */
  axis(k) {
    this.axisLooks ??= AXIS_COLORS.map((hex) => {
      const color = new THREE.Color(hex);
      return {
        solid: new THREE.MeshBasicMaterial({ color, depthTest: false }),
        line: new THREE.LineBasicMaterial({ color, depthTest: false }),
      };
    });
    return this.axisLooks[k];
  }
}

/** Adds one grasp (as GraspScene.setGrasp takes it) to `group`, sized from the cloud's `radius`
 * and drawn with `looks` (a GraspLooks): a ball per contact (`userData.pointIndex`: its point),
 * the inward normal and, for a half-angle in (0, 90), the friction cone (`userData.cone`, shown
 * if `showCones`) of each contact with a normal, and the pose's axes. Returns {contactCount,
 * poseShown}: the balls added, and whether the pose's three axes were. */
export function addGraspMarks(group, grasp, { halfAngleDeg, coneEdges }, { radius, looks, showCones }) {
  const r = radius;
  const length = r * 0.28;
  let contactCount = 0;
  grasp.contacts.forEach((contact, i) => {
    const look = looks.contact(i);
    const ball = new THREE.Mesh(shared.ball, look.solid);
    ball.scale.setScalar(r * 0.03);
    ball.position.set(...contact);
    ball.userData.pointIndex = grasp.indices?.[i];
    group.add(ball);
    contactCount += 1;
    const normal = grasp.normals?.[i];
    if (!normal) return;
    group.add(arrow(contact, normal, look, length * 1.35));
    if (halfAngleDeg > 0 && halfAngleDeg < 90) {
      group.add(cone(contact, normal, look, halfAngleDeg, coneEdges, length, showCones));
    }
  });
  const axes = poseAxes(grasp.pose, length * 0.8);
  for (const [k, axis] of axes.entries()) {
    const axisArrow = arrow(axis.from, axis.direction, looks.axis(k), length * 0.8);
    axisArrow.traverse((part) => { part.renderOrder = 1; }); // after the cloud, over it
    group.add(axisArrow);
  }
  return { contactCount, poseShown: axes.length === 3 };
}

/** The inward normal: a shaft from the contact and a cone head at its end. */
function arrow(contact, normal, look, length) {
  const n = new THREE.Vector3(...normal).normalize();
  const start = new THREE.Vector3(...contact);
  const headLength = length * 0.16;
  const tip = start.clone().addScaledVector(n, length);
  const shaft = new THREE.BufferGeometry().setFromPoints([start,
    start.clone().addScaledVector(n, length - headLength)]);
  const group = new THREE.Group();
  group.add(new THREE.Line(shaft, look.line));
  const head = new THREE.Mesh(shared.head, look.solid);
  head.scale.set(headLength * 0.4, headLength, headLength * 0.4);
  head.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), n);
  head.position.copy(tip).addScaledVector(n, -headLength / 2);
  group.add(head);
  return group;
}

/** A contact's friction cone (T.frictionCone): see-through faces and their outline, shown if
 * `visible`. */
function cone(contact, normal, look, halfAngleDeg, coneEdges, length, visible) {
  const { apex, rim, pyramid } = frictionCone(contact, normal, halfAngleDeg, coneEdges, length);
  const group = new THREE.Group();
  group.userData.cone = true;
  group.visible = visible;
  const faces = [];
  const edges = [];
  rim.forEach((point, j) => {
    const next = rim[(j + 1) % rim.length];
    faces.push(...apex, ...point, ...next);
    edges.push(...point, ...next);
    if (pyramid || j % 12 === 0) edges.push(...apex, ...point); // smooth: a few generators
  });
  const surface = new THREE.BufferGeometry();
  surface.setAttribute('position', new THREE.Float32BufferAttribute(faces, 3));
  group.add(new THREE.Mesh(surface, look.face));
  const outline = new THREE.BufferGeometry();
  outline.setAttribute('position', new THREE.Float32BufferAttribute(edges, 3));
  group.add(new THREE.LineSegments(outline, look.line));
  return group;
}
