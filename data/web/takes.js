// The list of takes, newest first, under the box's state bar (state_bar.js).
import { bytes, duration, el, getJson, logoutButton, plural, startTime, videoStatus }
  from './app.js';
import { startStateBar } from './state_bar.js';

function details(t) {
  return [duration(t.duration_s), plural(t.markers.length, 'marker'),
          t.calibrated ? 'calibrated' : 'not calibrated', bytes(t.size_bytes),
          videoStatus(t) === 'preparing' ? 'video being made' : ''].filter(Boolean).join(' · ');
}

function takeItem(t) {
  const a = el('a');
  a.href = `/take.html#${encodeURIComponent(t.name)}`;
  a.append(el('strong', startTime(t.start_time)), el('span', details(t), 'detail'),
           el('span', t.name, 'detail name'));
  if (t.recovered) a.append(el('span', 'recovered after a power cut', 'badge'));
  const li = el('li');
  li.append(a);
  return li;
}

async function showTakes() {
  const takes = await getJson('/api/takes');
  takes.sort((a, b) => (a.start_time < b.start_time) - (a.start_time > b.start_time));
  document.getElementById('takes').replaceChildren(...takes.map(takeItem));
  document.getElementById('empty').hidden = takes.length > 0;
}

logoutButton();
showTakes().catch((e) => {
  const message = document.getElementById('message');
  message.textContent = `Cannot list the takes: ${e.message}`;
  message.hidden = false;
});
// A take that just closed (or a video just made) shows without reloading the page.
startStateBar({ onTakesChanged: () => showTakes().catch(() => {}) });
