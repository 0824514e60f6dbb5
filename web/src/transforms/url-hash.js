// The URL's hash: the selected run, its top grasp, the compared run and the Domain page.

/** `#run=3&grasp=2&compare=5` -> {run: 3, grasp: 2, compare: 5, domain: false}: the selected
 * run, its selected top grasp as the rank the list shows (1 = the best; null: the default view),
 * the compared run, and whether the Domain page is shown (`#domain`). Anything else is null. */
export function parseHash(hash) {
  const params = new URLSearchParams(String(hash ?? '').replace(/^#/, ''));
  const id = (name) => (/^\d+$/.test(params.get(name) ?? '') ? Number(params.get(name)) : null);
  const grasp = id('grasp');
  return { run: id('run'), grasp: grasp > 0 ? grasp : null, compare: id('compare'),
    domain: params.has('domain') };
}

export function formatHash({ run, grasp, compare, domain }) {
  const parts = [];
  const given = (value) => value !== null && value !== undefined;
  if (given(run)) parts.push(`run=${run}`);
  if (given(run) && given(grasp)) parts.push(`grasp=${grasp}`);
  if (given(compare)) parts.push(`compare=${compare}`);
  if (domain) parts.push('domain');
  return parts.length ? `#${parts.join('&')}` : '';
}
