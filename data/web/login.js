// The login page: the form posts to /login, which comes back here with #wrong or #wait.
const messages = { '#wrong': 'Wrong password.', '#wait': 'Too many tries: wait a little.' };
const m = messages[window.location.hash];
if (m) {
  const p = document.getElementById('message');
  p.textContent = m;
  p.hidden = false;
}
