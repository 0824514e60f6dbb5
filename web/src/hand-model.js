// A grasp's robot hand (docs/hands.md), drawn from its URDF with urdf-loader: the URDF's
// collision primitives (boxes, cylinders, spheres) as see-through meshes, its joints at the
// grasp or the pre-grasp, and its palm link at the grasp's palm pose. Each hand's URDF is fetched
// once from GET /api/hands/<name> and made into one robot, posed anew for each grasp.

import * as THREE from 'three';
import URDFLoader from 'urdf-loader';
import { api } from './api.js';

const MATERIAL = new THREE.MeshNormalMaterial({ transparent: true, opacity: 0.55, depthWrite: false });
/** A new three.js robot of the hand `name`, its collision shapes shown. */
async function buildRobot(name) {
  const { urdf, palm, fingers, tips } = await api.hand(name);
  const loader = new URDFLoader();
  loader.parseVisual = false;
  loader.parseCollision = true;
  const robot = loader.parse(urdf);
  robot.traverse((child) => {
    child.visible = true; // urdf-loader hides colliders
    if (child.isMesh) child.material = MATERIAL;
  });
  robot.userData.palm = palm;
  robot.userData.tips = Object.fromEntries(fingers.map((finger, i) => [finger, tips[i]]));
  return robot;
}

/** Puts `robot` in the configuration `hand` (a grasp's record `hand`): joint angles at the
 * grasp or, with `preGrasp`, at the pre-grasp; the palm link at the palm pose, in the object's
 * unit (`metresPerUnit`: the hand's URDF is in metres). Returns the joints set. */
export function poseRobot(robot, hand, { preGrasp, metresPerUnit }) {
  const positions = preGrasp ? hand.pre_grasp_positions : hand.joint_positions;
  hand.joint_names.forEach((name, i) => robot.setJointValue(name, positions[i]));
  // The palm pose is the palm link's: the robot's root goes where that puts it.
  robot.position.set(0, 0, 0);
  robot.quaternion.identity();
  robot.scale.setScalar(1);
  robot.updateMatrixWorld(true);
  const palmInRoot = robot.links[robot.userData.palm].matrixWorld.clone();
  const [x, y, z] = hand.palm.position;
  const [qx, qy, qz, qw] = hand.palm.orientation;
  const palm = new THREE.Matrix4().compose(new THREE.Vector3(x, y, z), new THREE.Quaternion(qx, qy, qz, qw),
    new THREE.Vector3(1, 1, 1));
  const units = new THREE.Matrix4().makeScale(1 / metresPerUnit, 1 / metresPerUnit, 1 / metresPerUnit);
  // Object frame <- palm frame (in the object's unit) <- metres <- root frame.
  const root = palm.multiply(units).multiply(palmInRoot.invert());
  root.decompose(robot.position, robot.quaternion, robot.scale);
  robot.updateMatrixWorld(true);
  return hand.joint_names.length;
}

/** The largest distance between a fingertip link of the posed `robot` (urdf-loader's own
 * kinematics) and the tip centre the record reports for it: a check of both. */
export function tipError(robot, hand) {
  let worst = 0;
  const at = new THREE.Vector3();
  hand.fingers.forEach((finger, k) => {
    robot.links[robot.userData.tips[finger]].getWorldPosition(at);
    worst = Math.max(worst, at.distanceTo(new THREE.Vector3(...hand.tip_centres[k])));
  });
  return worst;
}

const robots = new Map(); // hand name -> Promise of its robot, posed anew for each grasp

/** The hand of a grasp, ready to add to a scene: a promise of the posed robot. */
export async function handOf(hand, options) {
  if (!robots.has(hand.hand)) robots.set(hand.hand, buildRobot(hand.hand));
  const robot = await robots.get(hand.hand);
  const joints = poseRobot(robot, hand, options);
  return { robot, joints, tipError: options.preGrasp ? null : tipError(robot, hand) };
}
