// What the phone pages share: the JSON API (docs/BOX.md, "Takes from a phone"), the CSRF token
// that state-changing requests carry, and how times and sizes read. No other server is contacted.

export function el(tag, content, className) {
  const e = document.createElement(tag);
  if (content !== undefined) e.textContent = content;
  if (className) e.className = className;
  return e;
}

// 75.3 -> "1:15.3"
export function clockTime(s) {
  const m = Math.floor(s / 60);
  const rest = (s - 60 * m).toFixed(1).padStart(4, '0');
  return `${m}:${rest}`;
}

// A take's length: "12.4 s", "3 min 05 s".
export function duration(s) {
  if (s < 60) return `${s.toFixed(1)} s`;
  const m = Math.floor(s / 60);
  return `${m} min ${String(Math.round(s - 60 * m)).padStart(2, '0')} s`;
}

export function bytes(n) {
  if (n >= 1e9) return `${(n / 1e9).toFixed(1)} GB`;
  if (n >= 1e6) return `${(n / 1e6).toFixed(1)} MB`;
  return `${Math.max(1, Math.round(n / 1e3))} kB`;
}

export function plural(n, word) { return `${n} ${word}${n === 1 ? '' : 's'}`; }

export function startTime(iso) {
  const d = new Date(iso);
  return Number.isNaN(d.getTime()) ? iso : d.toLocaleString();
}

export async function getJson(url) {
  const r = await fetch(url, { credentials: 'same-origin', cache: 'no-store' });
  if (r.status === 401) {
    window.location.href = '/login.html';
    throw new Error('not logged in');
  }
  if (!r.ok) throw new Error(`${url}: ${r.status}`);
  return r.json();
}

// A POST that changes something: the token comes from /api/state, fresh each time (a session
// has one token; asking again costs one small request and survives a re-login in another tab).
export async function post(url) {
  const { csrf_token: token } = await getJson('/api/state');
  const r = await fetch(url, { method: 'POST', credentials: 'same-origin',
                               headers: { 'X-CSRF-Token': token } });
  if (r.status === 401) window.location.href = '/login.html';
  const body = await r.json().catch(() => ({}));
  if (!r.ok) throw new Error(body.error || `${url}: ${r.status}`);
  return body;
}

// The take's review video: "ready", "preparing" (being made after the take closed) or "none".
export function videoStatus(take) {
  if (take.video) return take.video;
  return take.files.includes('review.mp4') ? 'ready' : 'none';
}

export function logoutButton() {
  document.getElementById('logout').addEventListener('click', async () => {
    await post('/logout').catch(() => {});
    window.location.href = '/login.html';
  });
}
