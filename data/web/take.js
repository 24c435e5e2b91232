// One take: the review video, the 3D skeleton in step with it, the markers timeline, downloads.
import { bytes, clockTime, duration, el, getJson, logoutButton, plural, startTime, videoStatus }
  from './app.js';
import { Playhead } from './playhead.js';
import { loadSkeleton } from './skeleton_view.js';
import { buildTimeline } from './timeline.js';

const kVideoRecheckMs = 4000;

const downloads = [
  ['take.zip', 'The whole take (zip)'],
  ['take.bvh', 'Skeleton, BVH'],
  ['joints3d.csv', '3D joints, CSV'],
  ['joints2d.csv', '2D joints, CSV'],
  ['markers.csv', 'Markers, CSV'],
  ['review.mp4', 'Review video, MP4'],
  ['review.avi', 'Review video, MJPG AVI'],
  ['take.json', 'Take facts, JSON'],
];

function fileUrl(take, file) {
  return `/takes/${encodeURIComponent(take.name)}/${encodeURIComponent(file)}`;
}

async function findTake(name) {
  return (await getJson('/api/takes')).find((x) => x.name === name);
}

function showFacts(t) {
  document.getElementById('name').textContent = startTime(t.start_time);
  document.title = `mocapbox: ${t.name}`;
  document.getElementById('summary').textContent =
    [t.name, duration(t.duration_s), plural(t.markers.length, 'marker')].join(' · ');
  const facts = document.getElementById('facts');
  for (const [k, v] of [['name', t.name], ['started', startTime(t.start_time)],
                        ['length', duration(t.duration_s)], ['frames', String(t.frames)],
                        ['frame rate', t.frame_rate ? `${t.frame_rate} fps` : ''],
                        ['calibrated', t.calibrated ? 'yes' : 'no'],
                        ['recovered', t.recovered ? 'yes, after a power cut' : 'no'],
                        ['size', bytes(t.size_bytes)]])
    if (v) facts.append(el('dt', k), el('dd', v));
  const files = document.getElementById('files');
  for (const [file, label] of downloads) {
    if (file !== 'take.zip' && !t.files.includes(file)) continue;
    const a = el('a', label);
    a.href = fileUrl(t, file);
    a.download = `${t.name}-${file}`;
    a.append(el('span', file, 'detail'));
    const li = el('li');
    li.append(a);
    files.append(li);
  }
}

function note(id, message) {
  const p = document.getElementById(id);
  p.textContent = message;
  p.hidden = !message;
}

// The review video once it is there; while the box is still making it, a look every few seconds.
function setUpVideo(t, playhead, ownControls) {
  const video = document.getElementById('video');
  const attach = () => {
    note('video-message', '');
    video.src = fileUrl(t, 'review.mp4');
    video.hidden = false;
    ownControls.hidden = true;
    playhead.followVideo(video);
  };
  const status = videoStatus(t);
  if (status === 'ready') return attach();
  if (status === 'none') return note('video-message', 'This take has no review video.');
  note('video-message', 'The review video is being made; this page looks again every few seconds.');
  const timer = setInterval(async () => {
    const now = await findTake(t.name).catch(() => null);
    if (!now || videoStatus(now) === 'preparing') return;
    clearInterval(timer);
    if (videoStatus(now) === 'ready') attach();
    else note('video-message', 'This take has no review video.');
  }, kVideoRecheckMs);
}

function setUpOwnControls(playhead, length) {
  const controls = document.getElementById('own-controls');
  const play = document.getElementById('play');
  const scrub = document.getElementById('scrub');
  scrub.max = String(length);
  play.addEventListener('click', () => playhead.toggle());
  scrub.addEventListener('input', () => playhead.seek(Number(scrub.value)));
  controls.hidden = false;
  return (t) => {
    play.textContent = playhead.playing() ? 'Pause' : 'Play';
    if (document.activeElement !== scrub) scrub.value = String(t);
  };
}

async function main() {
  logoutButton();
  const name = decodeURIComponent(window.location.hash.slice(1));
  const t = await findTake(name);
  if (!t) {
    document.getElementById('name').textContent = 'No such take';
    return;
  }
  showFacts(t);
  const fps = t.frame_rate || (t.duration_s > 0 ? t.frames / t.duration_s : 30);
  const length = t.duration_s > 0 ? t.duration_s : t.frames / fps;
  const playhead = new Playhead(length);
  const showOwnControls = setUpOwnControls(playhead, length);
  const ownControls = document.getElementById('own-controls');
  const movePlayhead = buildTimeline(t, length, (s) => playhead.seek(s));
  setUpVideo(t, playhead, ownControls);

  let view = null;
  loadSkeleton(document.getElementById('skeleton'), fileUrl(t, 'take.bvh'))
    .then((v) => { view = v; })
    .catch((e) => note('view-message', `No 3D view: ${e.message}`));
  const position = document.getElementById('position');
  const tick = () => {
    const s = playhead.time();
    // The BVH frame on screen at this time; a thousandth of a frame absorbs rounding at a
    // frame's start (a seek to frame k's time shows frame k, not k - 1).
    const frameTime = view ? view.frameTime : 1 / fps;
    const frame = Math.floor(s / frameTime + 1e-3);
    if (view) {
      view.showFrame(frame);
      view.render();
    }
    position.textContent = `${clockTime(s)} · frame ${view ? view.frame : frame}`;
    movePlayhead(s);
    if (!ownControls.hidden) showOwnControls(s);
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

main().catch((e) => note('video-message', `Cannot show this take: ${e.message}`));
