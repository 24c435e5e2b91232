// The phone pages: the login message, the list of takes, one take's facts and downloads. Data
// from the JSON API (docs/BOX.md, "Takes from a phone"); no other server is contacted.
'use strict';

function text(tag, content, className) {
  const e = document.createElement(tag);
  e.textContent = content;
  if (className) e.className = className;
  return e;
}

function seconds(s) {
  const m = Math.floor(s / 60);
  return m > 0 ? `${m} min ${Math.round(s - 60 * m)} s` : `${s.toFixed(1)} s`;
}

function megabytes(bytes) { return `${(bytes / 1e6).toFixed(1)} MB`; }

async function getJson(url) {
  const r = await fetch(url, { credentials: 'same-origin' });
  if (r.status === 401) { window.location.href = '/login.html'; throw new Error('log in'); }
  if (!r.ok) throw new Error(`${url}: ${r.status}`);
  return r.json();
}

function summary(t) {
  return [new Date(t.start_time).toLocaleString(), seconds(t.duration_s),
          `${t.markers.length} marker${t.markers.length === 1 ? '' : 's'}`,
          t.calibrated ? 'calibrated' : 'not calibrated', t.recovered ? 'recovered after a cut' : '',
          megabytes(t.size_bytes)].filter(Boolean).join(' · ');
}

async function logoutButton() {
  const button = document.getElementById('logout');
  if (!button) return;
  button.addEventListener('click', async () => {
    const state = await getJson('/api/state');
    await fetch('/logout', { method: 'POST', credentials: 'same-origin',
                             headers: { 'X-CSRF-Token': state.csrf_token } });
    window.location.href = '/login.html';
  });
}

async function takesPage() {
  const list = document.getElementById('takes');
  const takes = await getJson('/api/takes');
  if (takes.length === 0) document.getElementById('state').textContent = 'No takes yet.';
  for (const t of takes) {
    const a = document.createElement('a');
    a.href = `/take.html#${encodeURIComponent(t.name)}`;
    a.append(text('strong', t.name), text('span', summary(t), 'detail'));
    const li = document.createElement('li');
    li.append(a);
    list.append(li);
  }
}

async function takePage() {
  const name = decodeURIComponent(window.location.hash.slice(1));
  const t = (await getJson('/api/takes')).find((x) => x.name === name);
  document.getElementById('name').textContent = t ? t.name : 'No such take';
  if (!t) return;
  const facts = document.getElementById('facts');
  for (const [k, v] of [['started', new Date(t.start_time).toLocaleString()],
                        ['length', seconds(t.duration_s)], ['frames', String(t.frames)],
                        ['calibrated', t.calibrated ? 'yes' : 'no'],
                        ['recovered', t.recovered ? 'yes, after a power cut' : 'no'],
                        ['size', megabytes(t.size_bytes)]])
    facts.append(text('dt', k), text('dd', v));
  const markers = document.getElementById('markers');
  if (t.markers.length === 0) markers.append(text('li', 'none'));
  for (const m of t.markers) markers.append(text('li', `${seconds(m.t)} (frame ${m.frame})`));
  const files = document.getElementById('files');
  for (const f of t.files) {
    const a = text('a', f);
    a.href = `/takes/${encodeURIComponent(t.name)}/${encodeURIComponent(f)}`;
    const li = document.createElement('li');
    li.append(a);
    files.append(li);
  }
}

function loginPage() {
  const messages = { '#wrong': 'Wrong password.', '#wait': 'Too many tries: wait a little.' };
  const m = messages[window.location.hash];
  if (m) {
    const p = document.getElementById('message');
    p.textContent = m;
    p.hidden = false;
  }
}

const page = document.body.dataset.page;
if (page === 'login') loginPage();
if (page === 'takes') { logoutButton(); takesPage(); }
if (page === 'take') { logoutButton(); takePage(); }
