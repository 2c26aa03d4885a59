// The banner: where the data comes from, the daemon's phase and mode, the goal and its state,
// the latched fault, and how much the view has received.
function esc(text) {
  return String(text).replace(/[&<>]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' })[c]);
}

export function drawBanner(el, frame, connected) {
  if (!connected) {
    el.className = 'banner offline';
    el.innerHTML = 'cosmik-viz: <b>not connected</b> to the viewer server (retrying)';
    return;
  }
  const s = frame.status;
  const kind = frame.source.kind;
  const parts = [kind === 'log' ? `<b>LOG</b> ${esc(frame.source.path)}` : kind === 'file' ? `<b>RECORDING</b> ${esc(frame.source.title)}` : '<b>LIVE</b>'];
  if (frame.note) parts.push(esc(frame.note));
  // A recording has no daemon status: its note says what there is.
  if (kind !== 'file' && !s) parts.push('no status_t from cosmikd yet');
  if (kind !== 'file' && s) {
    parts.push(`phase <b>${esc(s.phase)}</b>`, `mode <b>${esc(s.mode)}</b>`);
    parts.push(s.goal_state === 'NONE' ? 'no goal' : `goal ${s.goal_id} <b>${esc(s.goal_state)}</b> (${s.goals_reached} reached)`);
    parts.push(`fault <b>${esc(s.fault)}</b>${s.fault_text ? ': ' + esc(s.fault_text) : ''}`);
    if (s.separation_m !== null && s.separation_m >= 0) parts.push(`separation ${s.separation_m.toFixed(3)} m, speed x${(s.speed_scale ?? 1).toFixed(2)}`);
    if (s.age_s > 1) parts.push(`<b>status ${s.age_s.toFixed(1)} s old</b>`);
  }
  const refused = frame.human && frame.human.refused;
  if (refused) parts.push(`<b>person frame refused by the daemon's checks</b>: ${esc(refused)}`);
  const c = frame.counts;
  if (c) parts.push(`rx state ${c.robot_state} plan ${c.plan} human ${c.human} status ${c.status}${c.rejected ? `, ${c.rejected} refused` : ''}`);
  el.innerHTML = parts.join(' &middot; ');
  // The planner heartbeat and stale human data are warnings: the arm stops, nothing is latched.
  const faulted = s && s.fault !== 'none' && s.fault.split('|').some((f) => f !== 'PLANNER_HEARTBEAT' && f !== 'HUMAN_DATA_STALE');
  const warned = refused || (s && (s.fault !== 'none' || s.age_s > 1));
  el.className = 'banner' + (faulted ? ' fault' : warned ? ' warn' : '');
}
