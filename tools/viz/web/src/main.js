// cosmik-viz page: receives frames from the viewer server over /ws and draws them. It exposes
// what it received and drew as window.cosmikViz, for tools/viewer-check and its test.
import 'uplot/dist/uPlot.min.css';
import './style.css';
import { drawBanner } from './banner.js';
import { Charts } from './charts.js';
import { Player } from './player.js';
import { RecordingPlayer } from './recording_player.js';
import { SceneView } from './scene_view.js';

const state = {
  frames_received: 0,
  frames_drawn: 0,
  robot_frames: 0,
  plan_frames: 0,
  human_frames: 0,
  robot_capsules_drawn: 0,
  human_capsules_drawn: 0,
  plan_points_drawn: 0,
  rollout_frames: 0,
  rollouts_drawn: 0,
  scene_objects_drawn: 0,
  page_errors: [],
  last_frame: null,
};
window.addEventListener('error', (e) => state.page_errors.push(String(e.message || e)));
window.addEventListener('unhandledrejection', (e) => state.page_errors.push(String(e.reason)));

const banner = document.getElementById('banner');
const view = new SceneView(document.getElementById('view'));
const charts = new Charts(document.getElementById('charts'));
let socket = null;
let send = (msg) => socket && socket.readyState === WebSocket.OPEN && socket.send(JSON.stringify(msg));
const player = new Player((msg) => send(msg));
document.querySelectorAll('#presets button').forEach((b) => b.addEventListener('click', () => view.preset(b.dataset.preset)));
document.getElementById('legend').innerHTML =
  'robot clearance <span style="background:#dc2626"></span>contact <span style="background:#f97316"></span>inside margin ' +
  '<span style="background:#22c55e"></span>clear &middot; person age <span style="background:#22d3ee"></span>fresh ' +
  '<span style="background:#6b7280"></span>stale <span style="background:#d946ef"></span>predicted &middot; ' +
  '<span style="background:#60a5fa"></span>plan TCP path &middot; rollouts <span style="background:#fde047"></span>heavy ' +
  '<span style="background:#6366f1"></span>light <span style="background:#dc2626"></span>terminated';

// Frames are counted as they arrive and drawn once per display frame, the newest only: a slow
// renderer (software WebGL, a busy laptop) skips frames instead of falling behind.
let pending = null;
function onFrame(frame) {
  state.frames_received += 1;
  if (frame.robot) state.robot_frames += 1;
  if (frame.plan) state.plan_frames += 1;
  if (frame.human) state.human_frames += 1;
  if (frame.rollouts) state.rollout_frames += 1;
  state.last_frame = frame;
  if (pending === null) requestAnimationFrame(drawPending);
  pending = frame;
}

function drawPending() {
  const frame = pending;
  pending = null;
  view.draw(frame);
  if (frame.chart) charts.draw(frame.chart);  // a recording's chart spans it all, drawn once
  player.draw(frame.source);
  drawBanner(banner, frame, true);
  const counts = view.sceneCounts();
  state.robot_capsules_drawn = counts.robot;
  state.human_capsules_drawn = counts.human;
  state.plan_points_drawn = counts.plan;
  state.rollouts_drawn = counts.rollouts;
  state.scene_objects_drawn = counts.scene_capsules + counts.scene_primitives;
  state.frames_drawn += 1;
}

function connect() {
  socket = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
  socket.onmessage = (e) => onFrame(JSON.parse(e.data));
  socket.onclose = () => {
    drawBanner(banner, null, false);
    setTimeout(connect, 1000);
  };
}

// A self-contained recording (a benchmark trial's HTML file) plays locally; otherwise frames come
// from the viewer server.
const recording = window.COSMIK_RECORDING;
let recordingPlayer = null;
if (recording) {
  view.drawTrail(recording.trail || []);
  charts.draw(recording.chart);
  recordingPlayer = new RecordingPlayer(recording, onFrame);
  send = (msg) => recordingPlayer.request(msg);
} else {
  connect();
}

window.cosmikViz = {
  state,
  sceneCounts: () => view.sceneCounts(),
  canvasStats: () => view.canvasStats(),
  preset: (name) => view.preset(name),
  // The log player's requests, as the slider and buttons send them: {seek_s}, {play}, {speed}.
  request: (msg) => send(msg),
};
