// The markers on a bar as long as the take, with the playhead: tap a marker (or anywhere on the
// bar) to jump there. The same markers as a list of large buttons below it.
import { clockTime, el } from './app.js';

export function buildTimeline(take, duration, seek) {
  const bar = document.getElementById('timeline');
  const list = document.getElementById('markers');
  const at = (t) => `${(100 * Math.min(Math.max(t / duration, 0), 1)).toFixed(3)}%`;
  bar.addEventListener('click', (e) => {
    if (e.target.closest('.tick')) return;
    const r = bar.getBoundingClientRect();
    seek(duration * (e.clientX - r.left) / r.width);
  });
  take.markers.forEach((m, i) => {
    const label = `Marker ${i + 1} at ${clockTime(m.t)}`;
    const tick = el('button', String(i + 1), 'tick');
    tick.type = 'button';
    tick.style.left = at(m.t);
    tick.setAttribute('aria-label', label);
    tick.addEventListener('click', () => seek(m.t));
    bar.append(tick);
    const button = el('button', label, 'marker');
    button.type = 'button';
    button.addEventListener('click', () => seek(m.t));
    const li = el('li');
    li.append(button);
    list.append(li);
  });
  if (take.markers.length === 0) list.append(el('li', 'No markers in this take.', 'detail'));
  const playhead = document.getElementById('playhead');
  return (t) => { playhead.style.left = at(t); };
}
