// What the browser tests share: their arguments, the skip (exit 77, CTest's SKIP_RETURN_CODE),
// the programs they start (the simulated box, mocap passwd, mocap serve), Chromium as a phone,
// and logging in through the page.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const kSkip = 77;
export const kChromium = process.env.MOCAP_CHROMIUM || '/usr/bin/chromium';
export const kPassword = 'rehearsal on tuesday';
// A phone: a 390 x 844 CSS-pixel screen (an iPhone 12-15's), touch, twice as many device pixels.
export const kPhone = { viewport: { width: 390, height: 844 }, deviceScaleFactor: 2,
                        isMobile: true, hasTouch: true };

export function skip(why) {
  console.log(`SKIP: ${why}`);
  process.exit(kSkip);
}

export function fail(why) {
  console.error(`FAIL: ${why}`);
  process.exitCode = 1;
  throw new Error(why);
}

export function noErrors(errors) {
  check(errors.length === 0,
        `no script errors on the pages${errors.length ? `: ${errors.join('; ')}` : ''}`);
}

export function report(started) {
  const s = ((Date.now() - started) / 1000).toFixed(1);
  console.log(`${process.exitCode ? 'failed' : 'passed'} in ${s} s`);
}

export function check(ok, what) {
  if (!ok) fail(what);
  console.log(`ok: ${what}`);
}

// --mocap PATH --mocapbox PATH [--screenshot PATH] [--keep]
export function parseArgs(argv) {
  const a = { keep: false };
  for (let i = 2; i < argv.length; ++i) {
    const k = argv[i];
    if (k === '--keep') a.keep = true;
    else if (k.startsWith('--')) a[k.slice(2)] = argv[++i];
  }
  for (const need of ['mocap', 'mocapbox'])
    if (!a[need]) {
      console.error(`usage: node ${path.basename(argv[1])} --mocap PATH --mocapbox PATH ` +
                    '[--screenshot PATH] [--keep]');
      process.exit(2);
    }
  return a;
}

// playwright-core, or a skip when `npm ci` has not been run in tests/browser.
export async function loadPlaywright() {
  if (!fs.existsSync(kChromium)) skip(`no ${kChromium} (scripts/setup installs chromium)`);
  try {
    return await import('playwright-core');
  } catch {
    return skip('no tests/browser/node_modules (scripts/setup runs npm ci there)');
  }
}

export function tempDir() { return fs.mkdtempSync(path.join(os.tmpdir(), 'mocap-browser-')); }

export function writeJson(file, value) { fs.writeFileSync(file, JSON.stringify(value, null, 2)); }

// `mocap passwd FILE` with the password on its standard input.
export function makePasswordFile(mocap, file) {
  const r = spawnSync(mocap, ['passwd', file], { input: `${kPassword}\n`, encoding: 'utf8' });
  if (r.status !== 0) fail(`mocap passwd: ${r.status} ${r.stderr}`);
}

// Runs a program to its end; its output on failure.
export function run(command, args, timeoutMs) {
  const r = spawnSync(command, args, { encoding: 'utf8', timeout: timeoutMs });
  if (r.status !== 0)
    fail(`${path.basename(command)} ${args.join(' ')}: exit ${r.status}\n${r.stdout}\n${r.stderr}`);
  return r;
}

// Starts a server and resolves with its URL, the first `http://HOST:PORT/` it prints (on either
// stream). The child is ended (SIGTERM) by stop(); its output is kept for a failure's report.
export function startServer(command, args, timeoutMs = 30000) {
  const child = spawn(command, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let output = '';
  const url = new Promise((resolve, reject) => {
    const name = path.basename(command);
    const timer = setTimeout(
      () => reject(new Error(`${name} printed no URL in ${timeoutMs} ms:\n${output}`)), timeoutMs);
    const look = (chunk) => {
      output += chunk;
      const m = output.match(/http:\/\/[0-9.]+:(\d+)\//);
      if (m) {
        clearTimeout(timer);
        resolve(`http://127.0.0.1:${m[1]}`);
      }
    };
    child.stdout.setEncoding('utf8').on('data', look);
    child.stderr.setEncoding('utf8').on('data', look);
    child.on('exit', (code) => reject(new Error(`${name} ended (${code}):\n${output}`)));
  });
  const exited = new Promise((resolve) => {
    child.on('exit', (code, signal) => resolve({ code, signal }));
  });
  return {
    url,
    output: () => output,
    async stop() {
      if (child.exitCode === null && child.signalCode === null) child.kill('SIGTERM');
      return exited;
    },
  };
}

export async function launchPhone(playwright) {
  const browser = await playwright.chromium.launch({
    executablePath: kChromium,
    // As root (CI) Chromium needs --no-sandbox; WebGL in software (SwiftShader): no GPU here.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const context = await browser.newContext({ ...kPhone, acceptDownloads: true });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  // The browser asks for /favicon.ico on its own (the pages have no icon): its 404 is no error.
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.location().url.endsWith('/favicon.ico'))
      errors.push(`${m.text()} (${m.location().url})`);
  });
  return { browser, page, errors };
}

// Any page of the box sends a stranger to the login page; the password takes the phone on.
export async function logIn(page, url) {
  await page.goto(url);
  check(new URL(page.url()).pathname === '/login.html',
        'a page without a session shows the login page');
  await page.locator('#password').fill(kPassword);
  await Promise.all([page.waitForURL(`${url}/`), page.locator('button[type=submit]').tap()]);
  check(new URL(page.url()).pathname === '/', 'the password leads to the list of takes');
}
