// Uploaded objects (GET /api/objects, POST /api/objects): their labels, the schema with them, and
// the checks and messages of an upload.

import { count } from './format.js';

/** How the object select names an uploaded object: "bunny (uploaded mesh, 1000 faces)",
 * "scan (uploaded points, 3000 points)". */
export function uploadLabel(entry) {
  const size = entry.kind === 'mesh' && Number.isInteger(entry.faces) ? `, ${count(entry.faces, 'face', 'faces')}`
    : entry.kind === 'points' && Number.isInteger(entry.points) ? `, ${count(entry.points, 'point', 'points')}`
      : '';
  return `${entry.name} (uploaded ${entry.kind}${size})`;
}

/** The schema with GET /api/objects' uploaded objects added to the object's choices, so the
 * start form offers them and startParameters takes them. */
export function withUploads(schema, objects) {
  const builtin = Array.isArray(schema?.objects) ? schema.objects : [];
  const uploaded = (objects?.uploaded ?? []).filter((entry) => typeof entry?.object === 'string' &&
    !builtin.includes(entry.object));
  return { ...schema, uploaded };
}

/** The extension of a file name as the server matches it: ".obj" (lower case), '' for none. */
export function fileExtension(name) {
  const last = String(name ?? '').split(/[\\/]/).pop();
  const dot = last.lastIndexOf('.');
  return dot > 0 ? last.slice(dot).toLowerCase() : '';
}

/** Why the server would refuse a file before it is sent ({name, size}: a File), from what GET
 * /api/objects says it takes (its extensions and size limit), in the server's words; null if
 * it may be sent (its readers then decide), or if the list is not known. */
export function uploadProblem(file, objects) {
  const extensions = objects?.extensions;
  if (Array.isArray(extensions) && extensions.length && !extensions.includes(fileExtension(file.name))) {
    return `${file.name}: unsupported file type; expected one of ${extensions.join(', ')}`;
  }
  const limit = objects?.max_upload_bytes;
  if (Number.isInteger(limit) && file.size > limit) {
    return `the file of ${file.size} bytes is over the upload limit of ${limit} bytes`;
  }
  return null;
}

/** What the start panel says after an upload: "Uploaded bunny.obj: a mesh of 502 vertices and
 * 1000 faces (normals: mesh faces)."; `again` when the server had the same bytes already. */
export function uploadedText(entry, again = false) {
  const shape = entry.kind === 'mesh'
    ? `a mesh of ${count(entry.vertices ?? 0, 'vertex', 'vertices')} and ${count(entry.faces ?? 0, 'face', 'faces')}`
    : `${count(entry.points ?? 0, 'point', 'points')}`;
  const normals = entry.normals_origin ? ` (normals: ${entry.normals_origin})` : '';
  return `${again ? `${entry.file_name} was uploaded before as` : `Uploaded ${entry.file_name}:`} ` +
    `${again ? `"${entry.name}", ` : ''}${shape}${normals}. Selected for the next run.`;
}
