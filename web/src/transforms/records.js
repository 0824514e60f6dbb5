// A run's record (graspga.run/1): its hand and frame as text, whether two records share a camera,
// and the live updates of it (a generation, a status row).

import { count } from './format.js';

/** Whether two runs' views share one camera: the same object (name and source) sampled to the
 * same number of points, so the same frame and extent. */
export function camerasLinked(a, b) {
  if (!a?.object || !b?.object) return false;
  return a.object.name === b.object.name && (a.object.source ?? null) === (b.object.source ?? null) &&
    a.object.num_points === b.object.num_points;
}

/** The hand of a record for the run info: "3 fingers · span <= 0.2 · 2 excluded half-spaces
 * · 1 excluded box · approach within 30° of (0, 0, 1)"; "4 fingers" when there are no limits. */
export function handText(record) {
  const hand = record?.hand;
  if (!hand) return '4 fingers';
  const unit = record.frame?.unit ? ` ${record.frame.unit}` : '';
  const parts = [count(hand.fingers ?? 4, 'finger', 'fingers')];
  if (hand.max_span > 0) parts.push(`span ≤ ${hand.max_span}${unit}`);
  if (hand.min_separation > 0) parts.push(`separation ≥ ${hand.min_separation}${unit}`);
  if (hand.exclude_halfspace?.length) {
    parts.push(`${count(hand.exclude_halfspace.length, 'excluded half-space', 'excluded half-spaces')}`);
  }
  if (hand.exclude_box?.length) parts.push(count(hand.exclude_box.length, 'excluded box', 'excluded boxes'));
  for (const [dx, dy, dz, deg] of hand.approach ?? []) parts.push(`approach within ${deg}° of (${dx}, ${dy}, ${dz})`);
  return parts.join(' · ');
}

/** The frame of a record for the run info: "base_link · mm"; "unknown" parts for runs
 * recorded before frames. */
export function frameText(record) {
  const frame = record?.frame ?? {};
  return `${frame.frame_id ?? 'unknown frame'} · ${frame.unit ?? 'unknown unit'}`;
}

/** A record with one more (or a replaced) generation, as a live event brings it. The stored
 * record is left alone: the caller swaps it in. */
export function withGeneration(record, generation) {
  const generations = record.generations.filter((g) => g.generation !== generation.generation);
  generations.push(generation);
  generations.sort((a, b) => a.generation - b.generation);
  return { ...record, generations };
}

/** A record updated from a run row (a `status` event). */
export function withRunRow(record, row) {
  return {
    ...record,
    status: row.status,
    message: row.message,
    finished_at: row.finished_at,
    evaluations: row.evaluations ?? record.evaluations,
    unique_force_closure: row.unique_force_closure ?? record.unique_force_closure,
  };
}
