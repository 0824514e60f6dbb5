// What the page's modules share: DOM shortcuts, the New run panel's message line and start-form
// controls, and a run's surface answer as arrays to draw.

import * as T from './transforms.js';

/** The first element matching `selector`, or null. */
export const $ = (selector) => document.querySelector(selector);

/** A new `tag` element with `props` assigned and `children` appended. */
export const el = (tag, props = {}, ...children) => {
  const node = Object.assign(document.createElement(tag), props);
  node.append(...children);
  return node;
};

/** The New run panel's message line (#start-message): `text`, marked as an error if `error`. */
export function setMessage(text, error = false) {
  const message = $('#start-message');
  message.textContent = text;
  message.classList.toggle('error', error);
}

/** A start-form control: the control of `name` in #start-form, or null. */
export function formControl(name) {
  const control = $('#start-form').elements.namedItem(name);
  return control instanceof Element ? control : null;
}

/** A surface answer as arrays to draw, or null (a point set, none on disk, or a bad answer,
 * which the surface toggle's tooltip then tells). */
export function surfaceOf(surface) {
  try {
    return { arrays: T.surfaceArrays(surface), message: surface?.message ?? '' };
  } catch (error) {
    return { arrays: null, message: error.message };
  }
}

/** The surface answer to draw when GET /api/runs/<id>/surface failed with `error`. */
export const noSurface = (error) => ({ kind: 'unavailable', message: `no surface: ${error.message}` });
