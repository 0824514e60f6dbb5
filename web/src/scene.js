// The 3D view: the run's point cloud (BufferGeometry + PointsMaterial, as three.js's
// webgl_buffergeometry_points), the object's surface when it is a mesh, optional normals, and
// one grasp: its 3 to 5 contacts with their inward normals and friction cones, and its pose as
// an RGB axis triad (their objects come from grasp-marks.js). Points and contacts are picked with
// a Raycaster. Frames are drawn on demand (orbit, resize, data), not in a loop.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { addGraspMarks, GraspLooks } from './grasp-marks.js';
import { boundingSphere, pickThreshold, pointSize } from './transforms.js';

export const BACKGROUND = 0x1b1d21;

/** Whether this browser can give three.js the WebGL 2 context it needs. */
export function webglAvailable() {
  try {
    const canvas = document.createElement('canvas');
    const gl = window.WebGL2RenderingContext ? canvas.getContext('webgl2') : null;
    gl?.getExtension('WEBGL_lose_context')?.loseContext();
    return Boolean(gl);
  } catch {
    return false;
  }
}

function disposeGeometries(object) {
  object.traverse((child) => {
    if (child.geometry && !child.geometry.userData.shared) child.geometry.dispose();
  });
}

/** Per-point colors: a fixed light on the outward normal (-n), so the shape reads without
 * lighting points; a height ramp when the run has no normals. */
function shadedColors(positions, normals, sphere) {
  const colors = new Float32Array(positions.length);
  const light = new THREE.Vector3(0.45, 0.8, 0.4).normalize();
  const base = new THREE.Color(0xcfd8e3);
  const low = new THREE.Color(0x3a4352);
  const color = new THREE.Color();
  for (let i = 0; i < positions.length; i += 3) {
    let t;
    if (normals) {
      t = 0.5 - 0.5 * (normals[i] * light.x + normals[i + 1] * light.y + normals[i + 2] * light.z);
    } else {
      t = 0.5 + (positions[i + 1] - sphere.center[1]) / (2 * sphere.radius);
    }
    color.copy(low).lerp(base, 0.15 + 0.85 * Math.min(1, Math.max(0, t)));
    colors.set([color.r, color.g, color.b], i);
  }
  return colors;
}

let dot = null;
/** A round point sprite drawn on a canvas (nothing is fetched). */
function dotTexture() {
  if (!dot) {
    const canvas = document.createElement('canvas');
    canvas.width = canvas.height = 64;
    const g = canvas.getContext('2d');
    g.fillStyle = '#ffffff';
    g.beginPath();
    g.arc(32, 32, 30, 0, 2 * Math.PI);
    g.fill();
    dot = new THREE.CanvasTexture(canvas);
    dot.colorSpace = THREE.SRGBColorSpace;
  }
  return dot;
}

export class GraspScene {
  /** @param {HTMLElement} container  the element the canvas fills
   *  @param {(info: {frame: number}) => void} onFrame  called after each drawn frame */
  constructor(container, onFrame) {
    this.container = container;
    this.onFrame = onFrame;
    this.frames = 0;
    this.renderer = new THREE.WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(BACKGROUND, 1);
    container.appendChild(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x2a2d33, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(2, 3, 2);
    this.scene.add(sun);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.requestRender());

    this.surface = new THREE.Group();
    this.cloud = new THREE.Group();
    this.normals = new THREE.Group();
    this.grasp = new THREE.Group();
    this.hover = new THREE.Group();
    this.scene.add(this.surface, this.cloud, this.normals, this.grasp, this.hover);
    this.normals.visible = false;
    // Materials live as long as the view: disposing them would recompile shaders, which
    // software WebGL takes ~100 ms for.
    this.pointsMaterial = new THREE.PointsMaterial({ vertexColors: true, sizeAttenuation: true,
      map: dotTexture(), alphaTest: 0.5 });
    this.normalsMaterial = new THREE.LineBasicMaterial({ color: 0x6f8fbf, transparent: true,
      opacity: 0.55 });
    // The surface is see-through (the contacts' cones open inside the object) and pushed back in
    // depth, so the points lying on it are drawn over it, not half-hidden.
    this.surfaceMaterial = new THREE.MeshStandardMaterial({ color: 0x7f93ad, roughness: 0.75,
      metalness: 0, side: THREE.DoubleSide, transparent: true, opacity: 0.5, depthWrite: false,
      polygonOffset: true, polygonOffsetFactor: 2, polygonOffsetUnits: 2 });
    this.hoverMaterial = new THREE.PointsMaterial({ color: 0xffffff, sizeAttenuation: true,
      map: dotTexture(), alphaTest: 0.5, depthTest: false });
    this.looks = new GraspLooks(); // the contacts' and pose axes' materials (grasp-marks.js)
    this.raycaster = new THREE.Raycaster();
    this.positions = null;
    this.pointsObject = null;
    this.surfaceMesh = null;
    this.surfaceFaces = 0;
    this.sphere = { center: [0, 0, 0], radius: 1 };
    this.contactCount = 0;
    this.poseShown = false;
    this.showCones = true;

    this.pending = false;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const { clientWidth: width, clientHeight: height } = this.container;
    if (width === 0 || height === 0) return;
    this.renderer.setSize(width, height, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderer.render(this.scene, this.camera);
      this.frames += 1;
      this.onFrame?.({ frame: this.frames });
    });
  }

  /** Replaces the point cloud; `positions`/`normals` are flat Float32Arrays (normals may be
   * null). Drops the surface (setSurface draws the new one) and refits the camera. */
  setCloud(positions, normals) {
    for (const group of [this.cloud, this.normals, this.surface, this.hover]) {
      disposeGeometries(group);
      group.clear();
    }
    this.surfaceMesh = null;
    this.surfaceFaces = 0;
    this.clearGrasp();
    this.graspKey = null;
    this.positions = positions;
    this.hoverIndex = null;
    this.sphere = boundingSphere(positions);
    const r = this.sphere.radius;

    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
    geometry.setAttribute('color',
      new THREE.Float32BufferAttribute(shadedColors(positions, normals, this.sphere), 3));
    const count = positions.length / 3;
    this.pointsMaterial.size = pointSize(r, count);
    this.hoverMaterial.size = 2.2 * this.pointsMaterial.size;
    this.pickThreshold = pickThreshold(r, count);
    this.pointsObject = new THREE.Points(geometry, this.pointsMaterial);
    this.cloud.add(this.pointsObject);

    if (normals) {
      const length = r * 0.07;
      const segments = new Float32Array(positions.length * 2);
      for (let i = 0; i < positions.length; i += 3) {
        for (let k = 0; k < 3; ++k) {
          segments[2 * i + k] = positions[i + k];
          segments[2 * i + 3 + k] = positions[i + k] + length * normals[i + k];
        }
      }
      const lines = new THREE.BufferGeometry();
      lines.setAttribute('position', new THREE.Float32BufferAttribute(segments, 3));
      this.normals.add(new THREE.LineSegments(lines, this.normalsMaterial));
    }
    this.fit();
  }

  /** Draws the object's surface (T.surfaceArrays: flat vertices and triangle indices in the
   * points' frame), or none for null. */
  setSurface(arrays) {
    disposeGeometries(this.surface);
    this.surface.clear();
    this.surfaceMesh = null;
    this.surfaceFaces = 0;
    if (arrays && arrays.faceCount > 0) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(arrays.vertices, 3));
      geometry.setIndex(new THREE.BufferAttribute(arrays.faces, 1));
      geometry.computeVertexNormals();
      this.surfaceMesh = new THREE.Mesh(geometry, this.surfaceMaterial);
      this.surface.add(this.surfaceMesh);
      this.surfaceFaces = arrays.faceCount;
    }
    this.requestRender();
  }

  get surfaceShown() {
    return this.surfaceMesh !== null && this.surface.visible;
  }

  get pointsShown() {
    return this.pointsObject !== null && this.cloud.visible;
  }

  setSurfaceVisible(visible) {
    this.surface.visible = visible;
    this.requestRender();
  }

  setPointsVisible(visible) {
    this.cloud.visible = visible;
    this.requestRender();
  }

  /** The ray through client coordinates (x, y) of the canvas. */
  rayAt(x, y) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    if (rect.width === 0 || rect.height === 0) return null;
    this.scene.updateMatrixWorld(); // a grasp set since the last frame is where it will be drawn
    this.camera.updateMatrixWorld();
    const ndc = new THREE.Vector2(((x - rect.left) / rect.width) * 2 - 1,
      -((y - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    this.raycaster.params.Points.threshold = this.pickThreshold;
    return this.raycaster;
  }

  /** The point under client coordinates (x, y): {index, contact} with contact true when a
   * contact of the shown grasp was hit, or null. Of the points the ray passes within the pick
   * threshold of, the front ones count (not those behind the drawn surface or the object's near
   * side), and of those the one nearest the ray; hidden points are not picked. */
  pick(x, y) {
    if (!this.pointsObject || !this.rayAt(x, y)) return null;
    const balls = this.grasp.children.filter((child) => Number.isInteger(child.userData.pointIndex));
    const contact = this.raycaster.intersectObjects(balls, false)[0];
    if (contact) return { index: contact.object.userData.pointIndex, contact: true };
    if (!this.cloud.visible) return null;
    let hits = this.raycaster.intersectObject(this.pointsObject, false);
    const threshold = this.raycaster.params.Points.threshold;
    if (this.surfaceShown) {
      const wall = this.raycaster.intersectObject(this.surfaceMesh, false)[0];
      if (wall) hits = hits.filter((hit) => hit.distance <= wall.distance + 2 * threshold);
    }
    if (!hits.length) return null;
    const front = hits[0].distance + 2 * threshold;
    const best = hits.filter((hit) => hit.distance <= front)
      .reduce((a, b) => (b.distanceToRay < a.distanceToRay ? b : a));
    return { index: best.index, contact: false };
  }

  /** Client coordinates of point `index` as drawn now (null past the cloud). */
  screenOf(index) {
    const positions = this.positions;
    if (!positions || !Number.isInteger(index) || index < 0 || 3 * index >= positions.length) return null;
    const rect = this.renderer.domElement.getBoundingClientRect();
    this.camera.updateMatrixWorld();
    const p = new THREE.Vector3(positions[3 * index], positions[3 * index + 1], positions[3 * index + 2])
      .project(this.camera);
    return { x: rect.left + ((p.x + 1) / 2) * rect.width, y: rect.top + ((1 - p.y) / 2) * rect.height };
  }

  /** Marks point `index` (null: none) as the hovered one. */
  setHover(index) {
    if (index === this.hoverIndex) return;
    this.hoverIndex = index;
    disposeGeometries(this.hover);
    this.hover.clear();
    if (index !== null && this.positions) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(
        this.positions.slice(3 * index, 3 * index + 3), 3));
      const marker = new THREE.Points(geometry, this.hoverMaterial);
      marker.renderOrder = 2;
      this.hover.add(marker);
    }
    this.requestRender();
  }

  /** The camera's {position, target} as arrays, for tests. */
  cameraState() {
    return { position: this.camera.position.toArray(), target: this.controls.target.toArray() };
  }

  /** Puts this view's camera where `other`'s is (the same position, orientation and target). */
  copyCamera(other) {
    this.camera.position.copy(other.camera.position);
    this.camera.quaternion.copy(other.camera.quaternion);
    this.camera.up.copy(other.camera.up);
    this.camera.near = other.camera.near;
    this.camera.far = other.camera.far;
    this.camera.zoom = other.camera.zoom;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(other.controls.target);
    this.controls.update();
    this.requestRender();
  }

  /** A PNG of the view at the canvas's pixel size: drawn now and read back at once (the
   * drawing buffer is not kept between frames). Resolves to a Blob, or null for an empty
   * canvas. */
  snapshot() {
    this.renderer.render(this.scene, this.camera);
    return new Promise((resolve) => this.renderer.domElement.toBlob(resolve, 'image/png'));
  }

  /** Frames the cloud's bounding sphere from a three-quarter view. */
  fit() {
    const center = new THREE.Vector3(...this.sphere.center);
    const r = this.sphere.radius;
    const vertical = THREE.MathUtils.degToRad(this.camera.fov) / 2;
    const horizontal = Math.atan(Math.tan(vertical) * this.camera.aspect);
    const distance = (1.08 * r) / Math.sin(Math.min(vertical, horizontal));
    const direction = new THREE.Vector3(0.55, 0.45, 1).normalize();
    this.camera.position.copy(center).addScaledVector(direction, distance);
    this.camera.near = Math.max(distance - 3 * r, r * 0.01);
    this.camera.far = distance + 3 * r;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(center);
    this.controls.update();
    this.requestRender();
  }

  setNormalsVisible(visible) {
    this.normals.visible = visible;
    this.requestRender();
  }

  setConesVisible(visible) {
    this.showCones = visible;
    for (const child of this.grasp.children) {
      if (child.userData.cone) child.visible = visible;
    }
    this.requestRender();
  }

  /** Shows one grasp: `contacts` and inward unit `normals` (D x [x, y, z], D = 3 to 5; normals
   * may be null), with friction cones of the run's half-angle as pyramids of `coneEdges` edges
   * (smooth cones when coneEdges is null), and its `pose` (null: none) as a triad of x (red),
   * y (green) and z (blue) axes. Redraws only when something changed. */
  setGrasp(grasp, { halfAngleDeg, coneEdges }) {
    const key = JSON.stringify([grasp?.indices, grasp?.contacts, grasp?.normals, grasp?.pose, halfAngleDeg,
      coneEdges, this.sphere]);
    if (key === this.graspKey) return;
    this.graspKey = key;
    this.clearGrasp();
    if (grasp) {
      const { contactCount, poseShown } = addGraspMarks(this.grasp, grasp, { halfAngleDeg, coneEdges },
        { radius: this.sphere.radius, looks: this.looks, showCones: this.showCones });
      this.contactCount = contactCount;
      this.poseShown = poseShown;
    }
    this.requestRender();
  }

  /** Shows `robot` (hand-model.js: a hand at the shown grasp), or none. */
  setHand(robot) {
    if (this.hand) this.scene.remove(this.hand);
    this.hand = robot;
    if (robot) this.scene.add(robot);
    this.requestRender();
  }

  clearGrasp() {
    disposeGeometries(this.grasp);
    this.grasp.clear();
    this.contactCount = 0;
    this.poseShown = false;
  }
}
