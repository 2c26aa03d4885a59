// Colour scales of the view. Clearance: red at contact, orange inside the planner's safety
// margin, yellow to green over the next two margins. Data age: cyan when fresh, orange towards the
// daemon's stale age (human.max_age_ms), grey past it (the daemon no longer trusts the data either).
// Rollouts: dim indigo to bright yellow by weight relative to the heaviest shown, towards red as
// their survival falls (terminated ones).
import { Color } from 'three';

const red = new Color(0xdc2626), orange = new Color(0xf97316), yellow = new Color(0xeab308), green = new Color(0x22c55e);
const cyan = new Color(0x22d3ee), grey = new Color(0x6b7280);
const indigo = new Color(0x6366f1), gold = new Color(0xfde047);

export function clearanceColor(clearance_m, margin_m, out) {
  if (clearance_m === null || clearance_m === undefined) return out.copy(green);  // no obstacle at all
  if (clearance_m <= 0) return out.copy(red);
  if (clearance_m < margin_m) return out.copy(orange).lerp(yellow, clearance_m / margin_m);
  return out.copy(yellow).lerp(green, Math.min(1, (clearance_m - margin_m) / (2 * margin_m)));
}

export function ageColor(age_s, max_age_s, out) {
  if (age_s >= max_age_s) return out.copy(grey);
  // Cyan through half the stale age (an estimator's usual latency), then towards orange.
  return out.copy(cyan).lerp(orange, Math.max(0, 2 * age_s / max_age_s - 1));
}

export function rolloutColor(weight, max_weight, survival, out) {
  out.copy(indigo).lerp(gold, max_weight > 0 ? Math.min(1, weight / max_weight) : 0);
  return out.lerp(red, Math.min(1, Math.max(0, 1 - survival)));
}
