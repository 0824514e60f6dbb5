// visualization_msgs/Marker as three.js objects, the way RViz2 and Foxglove draw them: each
// marker's pose, scale and colour (or per-point colours), for the types graspga publishes and
// the other common ones (ARROW as a line, CUBE, SPHERE, CYLINDER along z, LINE_STRIP, LINE_LIST,
// SPHERE_LIST, CUBE_LIST, POINTS, TEXT_VIEW_FACING as a sprite, TRIANGLE_LIST). The replay keeps
// markers by namespace and id as RViz2 does: ADD replaces, DELETE removes, DELETEALL clears.
import * as THREE from 'three';

export const MARKER = {
  ARROW: 0, CUBE: 1, SPHERE: 2, CYLINDER: 3, LINE_STRIP: 4, LINE_LIST: 5, CUBE_LIST: 6,
  SPHERE_LIST: 7, POINTS: 8, TEXT_VIEW_FACING: 9, MESH_RESOURCE: 10, TRIANGLE_LIST: 11,
};
const ACTION = { ADD: 0, DELETE: 2, DELETEALL: 3 };

/** The markers shown after applying `arrays` (decoded MarkerArrays, in log-time order): a Map
 * from "ns/id" to the marker. */
export function replayMarkers(arrays) {
  const shown = new Map();
  for (const array of arrays) {
    for (const marker of array.markers) {
      const key = `${marker.ns}/${marker.id}`;
      if (marker.action === ACTION.DELETEALL) shown.clear();
      else if (marker.action === ACTION.DELETE) shown.delete(key);
      else shown.set(key, marker);
    }
  }
  return shown;
}

// Marker colours are sRGB values, as RViz2 and Foxglove show them.
const colorOf = (c) => new THREE.Color().setRGB(c.r, c.g, c.b, THREE.SRGBColorSpace);

function material(marker, kind) {
  const { a } = marker.color;
  const options = { color: colorOf(marker.color), transparent: a < 1, opacity: a, depthWrite: a >= 1 };
  if (kind === 'line') return new THREE.LineBasicMaterial(options);
  if (kind === 'points') return new THREE.PointsMaterial({ ...options, size: marker.scale.x, sizeAttenuation: true });
  if (kind === 'flat') return new THREE.MeshBasicMaterial({ ...options, side: THREE.DoubleSide });
  // Solids are lit, as RViz2 shades them.
  return new THREE.MeshLambertMaterial({ ...options, side: THREE.DoubleSide });
}

function pointGeometry(marker) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(marker.points.flatMap((p) => [p.x, p.y, p.z]), 3));
  if (marker.colors.length === marker.points.length && marker.colors.length) {
    geometry.setAttribute('color', new THREE.Float32BufferAttribute(marker.colors.flatMap((c) => [c.r, c.g, c.b]), 3));
  }
  return geometry;
}

function withVertexColors(object, marker) {
  if (marker.colors.length === marker.points.length && marker.colors.length) {
    object.material.vertexColors = true;
    object.material.color.set(0xffffff);
    object.material.opacity = marker.colors[0].a;
    object.material.transparent = marker.colors[0].a < 1;
  }
  return object;
}

function instanced(marker, geometry) {
  const mesh = new THREE.InstancedMesh(geometry, material(marker), marker.points.length);
  const matrix = new THREE.Matrix4();
  const scale = new THREE.Vector3(marker.scale.x, marker.scale.y, marker.scale.z);
  marker.points.forEach((p, i) => {
    mesh.setMatrixAt(i, matrix.compose(new THREE.Vector3(p.x, p.y, p.z), new THREE.Quaternion(), scale));
    if (marker.colors[i]) mesh.setColorAt(i, colorOf(marker.colors[i]));
  });
  return mesh;
}

function textSprite(marker) {
  const canvas = document.createElement('canvas');
  const context = canvas.getContext('2d');
  const font = '48px sans-serif';
  context.font = font;
  canvas.width = Math.ceil(context.measureText(marker.text).width) + 16;
  canvas.height = 64;
  context.font = font;
  context.fillStyle = `#${colorOf(marker.color).getHexString()}`;
  context.textBaseline = 'middle';
  context.fillText(marker.text, 8, 32);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({
    map: new THREE.CanvasTexture(canvas), transparent: true, opacity: marker.color.a, depthTest: false,
  }));
  sprite.scale.set(marker.scale.z * (canvas.width / canvas.height), marker.scale.z, 1);
  return sprite;
}

const shared = {
  cube: new THREE.BoxGeometry(1, 1, 1),
  sphere: new THREE.SphereGeometry(0.5, 20, 14),
  cylinder: new THREE.CylinderGeometry(0.5, 0.5, 1, 24).rotateX(Math.PI / 2), // along z
};

/** One marker as a three.js object in its header's frame (null for a type not drawn here). */
export function markerObject(marker) {
  let object = null;
  const scaled = (geometry) => {
    const mesh = new THREE.Mesh(geometry, material(marker));
    mesh.scale.set(marker.scale.x, marker.scale.y, marker.scale.z);
    return mesh;
  };
  switch (marker.type) {
    case MARKER.CUBE: object = scaled(shared.cube); break;
    case MARKER.SPHERE: object = scaled(shared.sphere); break;
    case MARKER.CYLINDER: object = scaled(shared.cylinder); break;
    case MARKER.SPHERE_LIST: object = instanced(marker, shared.sphere); break;
    case MARKER.CUBE_LIST: object = instanced(marker, shared.cube); break;
    case MARKER.LINE_LIST: case MARKER.ARROW:
      object = withVertexColors(new THREE.LineSegments(pointGeometry(marker), material(marker, 'line')), marker); break;
    case MARKER.LINE_STRIP:
      object = withVertexColors(new THREE.Line(pointGeometry(marker), material(marker, 'line')), marker); break;
    case MARKER.POINTS: object = withVertexColors(new THREE.Points(pointGeometry(marker), material(marker, 'points')), marker); break;
    case MARKER.TRIANGLE_LIST: {
      const geometry = pointGeometry(marker);
      geometry.computeVertexNormals();
      object = new THREE.Mesh(geometry, material(marker, marker.color.a < 1 ? 'flat' : 'solid'));
      break;
    }
    case MARKER.TEXT_VIEW_FACING: object = textSprite(marker); break;
    default: return null;
  }
  const group = new THREE.Group();
  const { position: p, orientation: q } = marker.pose;
  group.position.set(p.x, p.y, p.z);
  if (q.x || q.y || q.z || q.w) group.quaternion.set(q.x, q.y, q.z, q.w).normalize();
  group.add(object);
  group.userData.marker = `${marker.ns}/${marker.id}`;
  return group;
}
