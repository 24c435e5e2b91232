// Where the take page is in the take, in seconds: the review video's time when the take has a
// video (it plays, pauses and seeks with the video's own controls), else a clock of its own.
export class Playhead {
  constructor(duration) {
    this.duration = duration;
    this.video = null;
    this.pausedAt = 0;
    this.startedAt = null;  // performance.now() of the own clock's time 0 while it plays
  }

  // From now on the video leads, from where the own clock was.
  followVideo(video) {
    const t = this.time();
    this.startedAt = null;
    this.video = video;
    if (t > 0) video.currentTime = t;
  }

  time() {
    if (this.video) return this.video.currentTime;
    if (this.startedAt === null) return this.pausedAt;
    const t = (performance.now() - this.startedAt) / 1000;
    if (t < this.duration) return t;
    this.pausedAt = this.duration;
    this.startedAt = null;
    return this.duration;
  }

  playing() { return this.video ? !this.video.paused : this.startedAt !== null; }

  seek(t) {
    const to = Math.min(Math.max(t, 0), this.duration);
    if (this.video) {
      this.video.currentTime = to;
    } else if (this.startedAt !== null) {
      this.startedAt = performance.now() - 1000 * to;
    } else {
      this.pausedAt = to;
    }
  }

  toggle() {
    if (this.video) {
      if (this.video.paused) this.video.play(); else this.video.pause();
    } else if (this.startedAt !== null) {
      this.pausedAt = this.time();
      this.startedAt = null;
    } else {
      if (this.pausedAt >= this.duration) this.pausedAt = 0;
      this.startedAt = performance.now() - 1000 * this.pausedAt;
    }
  }
}
