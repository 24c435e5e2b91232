// The box's state bar: ready / recording and for how long / fault and why, free space, takes
// left, and RECORD and MARK buttons that do what the box's buttons do. Polled from /api/state;
// hidden under `mocap serve` (a folder of takes, no box).
import { bytes, clockTime, getJson, plural, post } from './app.js';

const kPollMs = 1000;
// After a press the button rests this long: a double tap must not start and stop a take.
const kPressRestMs = 1500;

const labels = {
  starting: 'Starting…', ready: 'Ready', recording: 'Recording', finishing: 'Closing the take…',
  fault: 'Fault', shutting_down: 'Shutting down',
};

function detail(s) {
  const parts = [];
  if (s.state === 'recording' && s.take) parts.push(`${s.take}, ${plural(s.marks || 0, 'mark')}`);
  if (s.state === 'fault' && s.fault) parts.push(s.fault);
  if (typeof s.free_bytes === 'number') parts.push(`${bytes(s.free_bytes)} free`);
  if (typeof s.takes_left === 'number') {
    // Hours of recording first (what a rehearsal plans by); the takes like the last ones after.
    const hours = typeof s.seconds_left === 'number'
      ? `${Math.floor(s.seconds_left / 3600)} h ${Math.floor(s.seconds_left / 60) % 60} min, ` : '';
    parts.push(`${hours}about ${plural(Math.floor(s.takes_left), 'take')} like the last left`);
  }
  return parts.join(' · ');
}

export function startStateBar({ onTakesChanged }) {
  const bar = document.getElementById('box');
  const stateText = document.getElementById('box-state');
  const detailText = document.getElementById('box-detail');
  const error = document.getElementById('box-error');
  const record = document.getElementById('record');
  const mark = document.getElementById('mark');
  let last = null;
  let resting = false;

  function show(s) {
    bar.hidden = false;
    bar.dataset.state = s.state;
    const label = labels[s.state] || s.state;
    stateText.textContent = s.state === 'recording' && typeof s.recording_s === 'number'
      ? `${label} ${clockTime(s.recording_s).replace(/\.\d$/, '')}` : label;
    detailText.textContent = detail(s);
    record.textContent = s.state === 'recording' ? 'STOP' : 'RECORD';
    record.disabled = resting || s.state === 'starting' || s.state === 'shutting_down';
    mark.disabled = resting || s.state !== 'recording';
  }

  async function poll() {
    let s;
    try {
      s = await getJson('/api/state');
    } catch (e) {
      stateText.textContent = 'The box does not answer';
      detailText.textContent = e.message;
      setTimeout(poll, 3 * kPollMs);
      return;
    }
    if (!s.box) return;  // mocap serve: nothing to show, nothing will change
    const wasBusy = last && (last.state === 'recording' || last.state === 'finishing');
    const busy = s.state === 'recording' || s.state === 'finishing';
    if ((wasBusy && !busy) || (last && s.takes !== last.takes)) onTakesChanged();
    last = s;
    show(s);
    setTimeout(poll, document.hidden ? 5 * kPollMs : kPollMs);
  }

  async function press(button, url) {
    resting = true;
    record.disabled = mark.disabled = true;
    error.hidden = true;
    try {
      await post(url);
    } catch (e) {
      error.textContent = `${button.textContent}: ${e.message}`;
      error.hidden = false;
    }
    setTimeout(() => { resting = false; if (last) show(last); }, kPressRestMs);
  }
  record.addEventListener('click', () => press(record, '/api/record'));
  mark.addEventListener('click', () => press(mark, '/api/mark'));
  poll();
}
