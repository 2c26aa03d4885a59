// The log player's controls (cosmik-viz --log): a time slider, play/pause and speed. Requests go
// to the viewer server only; the frames that come back show where the log is.
export class Player {
  constructor(send) {
    this.el = document.getElementById('player');
    this.slider = document.getElementById('slider');
    this.play = document.getElementById('play');
    this.time = document.getElementById('time');
    this.speed = document.getElementById('speed');
    this.dragging = false;
    this.playing = true;
    this.slider.addEventListener('input', () => { this.dragging = true; send({ seek_s: Number(this.slider.value) }); });
    this.slider.addEventListener('change', () => { this.dragging = false; });
    this.play.addEventListener('click', () => send({ play: !this.playing }));
    this.speed.addEventListener('change', () => send({ speed: Number(this.speed.value) }));
  }

  draw(source) {
    this.el.hidden = !source.log;  // a log (cosmik-viz --log) or a recording file
    if (!source.log) return;
    const { position_s, duration_s, playing } = source.log;
    this.playing = playing;
    this.play.textContent = playing ? 'pause' : 'play';
    this.slider.max = String(duration_s);
    if (!this.dragging) this.slider.value = String(position_s);
    this.time.textContent = `${position_s.toFixed(1)} / ${duration_s.toFixed(1)} s`;
  }
}
