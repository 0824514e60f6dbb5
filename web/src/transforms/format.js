// Numbers, counts and dates as the page shows them.

/** "1 face", "1000 faces". */
export const count = (n, one, many) => `${n} ${n === 1 ? one : many}`;

export function formatEpsilon(value) {
  if (value === null || value === undefined || !Number.isFinite(value)) return '—';
  if (value === 0) return '0';
  return value.toExponential(3);
}

/** The quality measures a grasp carries beyond epsilon (those its run asked for), as
 * "V 5.793e-3 · robust 3.489e-3 (p10 0)"; empty when it has none. */
export function formatMeasures(grasp) {
  const parts = [];
  if (Number.isFinite(grasp?.volume)) parts.push(`V ${formatEpsilon(grasp.volume)}`);
  if (Number.isFinite(grasp?.robust_mean)) {
    parts.push(`robust ${formatEpsilon(grasp.robust_mean)} (p10 ${formatEpsilon(grasp.robust_p10)})`);
  }
  return parts.join(' · ');
}

/** "2026-12-12 09:05" (or "12-12 09:05" when `short`) in the browser's time zone, or `zone`,
 * from an ISO 8601 timestamp. */
export function formatDate(iso, { short = false, zone } = {}) {
  if (!iso) return '';
  const date = new Date(iso);
  if (Number.isNaN(date.getTime())) return String(iso);
  const parts = new Intl.DateTimeFormat('en-CA', {
    year: 'numeric', month: '2-digit', day: '2-digit', hour: '2-digit', minute: '2-digit',
    hour12: false, timeZone: zone,
  }).formatToParts(date);
  const part = (type) => parts.find((p) => p.type === type)?.value ?? '';
  const day = `${part('month')}-${part('day')} ${part('hour')}:${part('minute')}`;
  return short ? day : `${part('year')}-${day}`;
}

/** `value` to `digits` significant digits, without trailing zeros: 0.1235, -0.01234, 1.235e-7. */
export function significant(value, digits = 4) {
  if (!Number.isFinite(value)) return String(value);
  return String(Number(value.toPrecision(digits)));
}
