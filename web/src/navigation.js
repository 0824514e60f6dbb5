// The URL's selection: #run=3&grasp=2&compare=5 (the run, its top grasp as the list ranks it, the
// compared run) and #domain (the Domain page). A change of it selects what it names: hashchange
// -> applyHash (main.js).

import * as T from './transforms.js';

/** The URL's selection. `context`: `applyHash()` (selects what the URL names; called here when
 * the URL is replaced, which fires no hashchange). Returns `parseHash()`, `navigate(changes,
 * replace)` and `setHashGrasp(grasp)`. */
export function createNavigation({ applyHash }) {
  const parseHash = () => T.parseHash(window.location.hash);

  /** Changes the URL's selection (the keys of `changes`; another run drops the grasp), which then
   * selects it (hashchange -> applyHash). */
  function navigate(changes, replace = false) {
    const current = parseHash();
    const next = { ...current, ...changes };
    if (next.run !== current.run && !('grasp' in changes)) next.grasp = null;
    const hash = T.formatHash(next);
    if (hash === window.location.hash) return;
    if (replace) {
      window.history.replaceState(null, '', hash || window.location.pathname);
      applyHash();
    } else {
      window.location.hash = hash; // -> hashchange -> applyHash
    }
  }

  /** Keeps the shown top grasp in the URL (its rank as listed, null for none) without a history
   * entry per click: the selection is already shown. */
  function setHashGrasp(grasp) {
    const hash = T.formatHash({ ...parseHash(), grasp });
    if (hash !== window.location.hash) window.history.replaceState(null, '', hash || window.location.pathname);
  }

  return { parseHash, navigate, setHashGrasp };
}
