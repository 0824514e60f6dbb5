// Hovering and clicking the cloud: the point under the cursor is marked and described in a
// tooltip; a click (a press that does not orbit) selects the best top grasp using that point.

import { $, el } from './page.js';
import * as T from './transforms.js';

const CLICK_SLOP_PX = 5; // a press that moves further is an orbit, not a click

/** Hover and click picking on `scene`'s canvas. `context`: `scene` (a GraspScene), `element`
 * (the view's box, #view: the tooltip is placed in it), `state` (the page state: `points` and
 * `record` are read, `note` is set), `debug` (window.__graspga: `hoveredPoint`),
 * `showGrasp(rank)` (shows top grasp `rank` and keeps it in the URL) and `renderCaption()`
 * (draws the caption again, with `state.note`). */
export function setupPicking({ scene, element, state, debug, showGrasp, renderCaption }) {
  const canvas = scene.renderer.domElement;
  let press = null;
  let pending = null;

  /** The point under the cursor (`at`: client coordinates, null: none): marked, and its index,
   * position and normal in a tooltip beside the cursor. */
  function hover(at) {
    const hit = at && state.points ? scene.pick(at.x, at.y) : null;
    const index = hit?.index ?? null;
    debug.hoveredPoint = index;
    scene.setHover(index);
    const tip = $('#point-tooltip');
    if (index === null) {
      tip.hidden = true;
      element.classList.remove('picking');
      return;
    }
    element.classList.add('picking');
    const lines = T.pointText(T.pointInfo(state.points, index));
    const rank = T.bestGraspWith(state.record, index);
    lines.push(hit.contact ? 'a contact of the shown grasp' : '',
      rank === null ? 'no top grasp uses it' : `click: top grasp #${rank + 1}, the best one using it`);
    tip.replaceChildren(...lines.filter(Boolean).map((line, i) => el('div', { className: i ? 'sub' : '',
      textContent: line })));
    tip.hidden = false;
    const box = element.getBoundingClientRect();
    const left = Math.min(at.x - box.left + 14, box.width - tip.offsetWidth - 6);
    const top = Math.min(at.y - box.top + 14, box.height - tip.offsetHeight - 6);
    tip.style.left = `${Math.max(0, left)}px`;
    tip.style.top = `${Math.max(0, top)}px`;
  }

  /** A click on the cloud: the best top grasp using the contact or point under the cursor. */
  function pickAt(x, y) {
    if (!state.record) return;
    const hit = scene.pick(x, y);
    if (!hit) return;
    const rank = T.bestGraspWith(state.record, hit.index);
    if (rank === null) {
      state.note = state.record.grasps.length ? `no top grasp uses point ${hit.index}`
        : `point ${hit.index}: this run has no top grasps ${state.record.status === 'running' ? 'yet' : ''}`.trim();
      renderCaption();
      return;
    }
    state.note = `point ${hit.index}: top grasp #${rank + 1} is the best one using it`;
    showGrasp(rank);
    hover({ x, y });
  }

  canvas.addEventListener('pointerdown', (event) => {
    press = { x: event.clientX, y: event.clientY, button: event.button };
    hover(null);
  });
  canvas.addEventListener('pointerup', (event) => {
    const click = press && press.button === 0 &&
      Math.hypot(event.clientX - press.x, event.clientY - press.y) < CLICK_SLOP_PX;
    press = null;
    if (click) pickAt(event.clientX, event.clientY);
  });
  canvas.addEventListener('pointermove', (event) => {
    if (event.buttons) return; // orbiting: no picking per move
    const waiting = pending !== null;
    pending = { x: event.clientX, y: event.clientY };
    if (waiting) return;
    requestAnimationFrame(() => {
      if (pending === null) return; // the pointer left the canvas before this frame
      const { x, y } = pending;
      pending = null;
      hover({ x, y });
    });
  });
  canvas.addEventListener('pointerleave', () => {
    pending = null;
    hover(null);
  });
}
