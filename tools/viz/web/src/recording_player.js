// Plays a recording embedded in the page (window.COSMIK_RECORDING, a benchmark trial's HTML file):
// the same frames a viewer server would push, on a local clock that the time slider steers with
// the log player's requests ({seek_s}, {play}, {speed}).
const kTickMs = 40;

export class RecordingPlayer {
  constructor(recording, onFrame) {
    this.recording = recording;
    this.frames = recording.frames;
    this.onFrame = onFrame;
    this.duration = this.frames.length ? this.frames[this.frames.length - 1].t_s : 0;
    this.position = 0;
    this.playing = true;
    this.speed = 1;
    this.last = performance.now();
    setInterval(() => this.tick(), kTickMs);
    this.tick();
  }

  request(msg) {
    if (typeof msg.seek_s === 'number') this.position = Math.min(Math.max(0, msg.seek_s), this.duration);
    if (typeof msg.play === 'boolean') {
      this.playing = msg.play;
      if (this.playing && this.position >= this.duration) this.position = 0;  // play at the end starts over
    }
    if (typeof msg.speed === 'number' && msg.speed > 0) this.speed = msg.speed;
    this.tick();
  }

  tick() {
    const now = performance.now();
    if (this.playing) this.position += ((now - this.last) / 1000) * this.speed;
    this.last = now;
    if (this.position >= this.duration) {
      this.position = this.duration;
      this.playing = false;
    }
    const frame = this.frames[this.indexAt(this.position)];
    if (!frame) return;
    frame.source = {
      kind: 'file', title: this.recording.title,
      log: { position_s: this.position, duration_s: this.duration, playing: this.playing, speed: this.speed },
    };
    this.onFrame(frame);
  }

  // The newest frame at or before t_s.
  indexAt(t_s) {
    let lo = 0, hi = this.frames.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.frames[mid].t_s <= t_s) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
}
