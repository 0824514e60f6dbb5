// Uploading objects: GET /api/objects (the object select's uploaded objects and the upload
// limits), the "Upload object…" button, the drop zone over the page, and POST /api/objects.

import { api, ApiError } from './api.js';
import { $, el } from './page.js';
import * as T from './transforms.js';

const formatBytes = (bytes) => (bytes >= 1 << 20 ? `${(bytes / (1 << 20)).toFixed(1)} MiB`
  : bytes >= 1024 ? `${(bytes / 1024).toFixed(1)} KiB` : `${bytes} bytes`);

/** The uploads of the page. `context`: `state` (the page state: its `baseSchema` is read, its
 * `schema` and `formFields` get the uploaded objects), `debug` (window.__graspga:
 * `objectOptions`, `upload`), `setMessage(text, error)` (the New run panel's message line) and
 * `formControl(name)` (a start-form control or null). Returns the functions main.js calls and
 * `objects`, the last GET /api/objects (null before it answered). */
export function createUploads({ state, debug, setMessage, formControl }) {
  const uploads = {
    objects: null, // GET /api/objects: built-in and uploaded objects, upload limits
    objectsText: '',
    objectsOff: false, // the server has no /api/objects: no uploads, not asked again
    objectsLoading: false,
    uploadedObject: null, // the object of the last upload, selected in the form once it is built
  };

  /** GET /api/objects: the built-in and uploaded objects for the object select, and what an
   * upload may be. A server without it gets no uploads (and is not asked again). */
  async function loadObjects() {
    if (uploads.objectsOff || uploads.objectsLoading) return;
    uploads.objectsLoading = true;
    let objects;
    try {
      objects = await api.objects();
    } catch (error) {
      if (error instanceof ApiError && (error.status === 404 || error.status === 405)) {
        uploads.objectsOff = true;
        renderUploadControls(`This server takes no uploads (${error.message}).`);
      }
      return;
    } finally {
      uploads.objectsLoading = false;
    }
    setObjects(objects);
  }

  function setObjects(objects) {
    const text = JSON.stringify(objects);
    if (text === uploads.objectsText) return;
    uploads.objectsText = text;
    uploads.objects = objects;
    applyUploads();
    renderUploadControls();
  }

  /** The uploaded objects as choices of the start form's object (its other controls are kept). */
  function applyUploads() {
    if (!state.baseSchema) return;
    state.schema = T.withUploads(state.baseSchema, uploads.objects);
    state.formFields = T.formFields(state.schema);
    renderObjectSelect();
  }

  /** Fills the start form's object select from `state.formFields`, keeping `value`, else the
   * object just uploaded, else the current choice, if it is still one. */
  function renderObjectSelect(value = null) {
    const select = formControl('object');
    const field = state.formFields.find((entry) => entry.name === 'object');
    if (!select || !field) return;
    const keep = value ?? uploads.uploadedObject ?? select.value;
    uploads.uploadedObject = null;
    select.replaceChildren(...field.options.map((option, i) => el('option', { value: option,
      textContent: field.labels[i] })));
    select.value = field.options.includes(keep) ? keep : field.default;
    select.title = field.title;
    debug.objectOptions = [...field.options];
  }

  /** The upload button's accepted extensions and tooltip; `off`: why there are no uploads. */
  function renderUploadControls(off = '') {
    const extensions = uploads.objects?.extensions;
    const input = $('#upload-input');
    if (Array.isArray(extensions) && extensions.length) input.accept = extensions.join(',');
    const button = $('#upload-button');
    button.disabled = Boolean(off);
    const limit = uploads.objects?.max_upload_bytes;
    button.title = off || `a mesh or point file${Array.isArray(extensions) ? ` (${extensions.join(' ')})` : ''}` +
      `${Number.isInteger(limit) ? `, at most ${formatBytes(limit)}` : ''}; or drop it on the view`;
    $('#upload-hint').textContent = off || 'or drop a mesh or point file on the view';
  }

  function reportUpload(status, message, object = null) {
    debug.upload = { status, message, object };
    setMessage(message, status === 'refused' || status === 'error');
  }

  /** Sends a file to POST /api/objects; once stored it is an object of the form, selected. A file
   * the server would refuse by its type or size is not sent; one its readers refuse gets their
   * message. */
  async function uploadFile(file) {
    if (uploads.objectsOff) return;
    const problem = T.uploadProblem(file, uploads.objects);
    if (problem) {
      reportUpload('refused', problem);
      return;
    }
    reportUpload('uploading', `Uploading ${file.name} (${formatBytes(file.size)})…`);
    let answer;
    try {
      answer = await api.uploadObject(file);
    } catch (failure) {
      reportUpload('error', failure.message);
      return;
    }
    const entry = answer.data;
    const uploaded = [entry, ...(uploads.objects?.uploaded ?? []).filter((other) => other.object !== entry.object)];
    uploads.uploadedObject = entry.object;
    setObjects({ ...(uploads.objects ?? { builtin: [] }), uploaded });
    renderObjectSelect(entry.object);
    reportUpload('done', T.uploadedText(entry, answer.status === 200), entry.object);
    loadObjects(); // the server's own list, with what others uploaded
  }

  async function uploadFiles(files) {
    for (const file of files) await uploadFile(file);
  }

  /** Files dragged anywhere over the page can be dropped on it (the view shows where); the
   * upload button opens the file chooser. */
  function setupDropZone() {
    const zone = $('#drop-zone');
    const hasFiles = (event) => [...(event.dataTransfer?.types ?? [])].includes('Files');
    let depth = 0;
    window.addEventListener('dragenter', (event) => {
      if (!hasFiles(event) || uploads.objectsOff) return;
      depth += 1;
      zone.hidden = false;
    });
    window.addEventListener('dragleave', (event) => {
      if (!hasFiles(event)) return;
      depth = Math.max(0, depth - 1);
      if (depth === 0) zone.hidden = true;
    });
    window.addEventListener('dragover', (event) => {
      if (!hasFiles(event)) return;
      event.preventDefault(); // a drop here, not the browser opening the file
      event.dataTransfer.dropEffect = uploads.objectsOff ? 'none' : 'copy';
    });
    window.addEventListener('drop', (event) => {
      if (!hasFiles(event)) return;
      event.preventDefault();
      depth = 0;
      zone.hidden = true;
      uploadFiles([...event.dataTransfer.files]);
    });
    $('#upload-button').addEventListener('click', () => $('#upload-input').click());
    $('#upload-input').addEventListener('change', (event) => {
      const files = [...event.target.files];
      event.target.value = ''; // the same file again is a new change
      uploadFiles(files);
    });
  }

  return {
    get objects() {
      return uploads.objects;
    },
    loadObjects,
    renderObjectSelect,
    renderUploadControls,
    setupDropZone,
  };
}
