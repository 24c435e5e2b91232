// The simulated box live (at wall-clock speed, its web server on), on a phone in headless
// Chromium: the state bar says ready; RECORD starts a take (the bar says recording, and for how
// long), MARK adds a marker, STOP closes the take, which then shows in the list with its marker.
//   node tests/browser/live_box.mjs --mocap PATH --mocapbox PATH [--screenshot PNG] [--keep]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { check, launchPhone, logIn, makePasswordFile, noErrors, parseArgs, loadPlaywright, report,
         startServer, tempDir, writeJson } from './support.mjs';

const source = fileURLToPath(new URL('../..', import.meta.url));
const args = parseArgs(process.argv);
const playwright = await loadPlaywright();
const started = Date.now();
const dir = tempDir();

const passwordFile = path.join(dir, 'password');
makePasswordFile(args.mocap, passwordFile);
const config = path.join(dir, 'box.json');
writeJson(config, {
  web: { enabled: true, bind: '127.0.0.1', port: 0, password_file: passwordFile,
         first_boot_password_file: '' },
  take: { review_video: false },
});
// No presses of its own: the page presses. SIGTERM ends it before `duration`.
const scenario = path.join(dir, 'scenario.json');
writeJson(scenario, { bvh: path.join(source, 'tests/fixtures/cmu_05_02.bvh'), duration: 120,
                      realtime: true, joints: 'truth', events: [] });
const takes = path.join(dir, 'takes');
const box = startServer(args.mocapbox, ['--platform', 'sim', '--config', config,
                                        '--scenario', scenario, '--out', takes]);
const { browser, page, errors } = await launchPhone(playwright);

const bar = page.locator('#box');
const state = () => bar.getAttribute('data-state');
const waitText = (id, re, timeout = 10000) =>
  page.waitForFunction(([i, r]) => new RegExp(r).test(document.getElementById(i).textContent),
                       [id, re.source], { timeout });
const waitState = (s, timeout = 10000) =>
  page.waitForFunction((want) => document.getElementById('box').dataset.state === want, s,
                       { timeout });

try {
  const url = await box.url;
  await logIn(page, url);
  await waitState('ready', 20000);
  const said = await page.locator('#box-state').innerText();
  check(await bar.isVisible(), `the state bar shows the box: ${said}`);
  const detail = await page.locator('#box-detail').innerText();
  check(/free/.test(detail), `with its free space (${detail})`);

  await page.locator('#record').tap();
  await waitState('recording');
  check(await state() === 'recording', 'RECORD on the page starts a take');
  check(await page.locator('#record').innerText() === 'STOP', 'the button now stops it');

  await page.locator('#mark').tap();  // waits for the button's rest after RECORD
  await waitText('box-detail', /\b1 mark\b/);
  check(true, `MARK adds a marker: ${await page.locator('#box-detail').innerText()}`);
  await waitText('box-state', /Recording 0:0[2-9]/);
  check(true, `the bar says for how long: ${await page.locator('#box-state').innerText()}`);

  await page.locator('#record').tap();
  await waitState('ready', 20000);
  await page.locator('.takes li').first().waitFor({ timeout: 15000 });
  const listed = await page.locator('.takes li').first().innerText();
  check(/1 marker\b/.test(listed),
        `STOP closes the take, and the list shows it: ${listed.replace(/\n/g, ' | ')}`);

  // The next take (the box's SIGTERM below closes it): the picture for docs/BOX.md.
  await page.locator('#record').tap();
  await waitState('recording');
  check(true, 'RECORD again starts the next take');
  if (args.screenshot) {
    await waitText('box-state', /Recording 0:0[1-9]/);
    await page.screenshot({ path: args.screenshot });
    console.log(`screenshot: ${args.screenshot}`);
  }
  noErrors(errors);
} catch (e) {
  if (!process.exitCode) console.error(`FAIL: ${e.message}`);
  console.error(box.output());
  process.exitCode = 1;
} finally {
  await browser.close();
  const end = await box.stop();
  if (!process.exitCode && end.code !== 0) {
    console.error(`FAIL: mocapbox ended with ${JSON.stringify(end)}:\n${box.output()}`);
    process.exitCode = 1;
  }
  if (args.keep) console.log(`kept ${dir}`);
  else fs.rmSync(dir, { recursive: true, force: true });
}
report(started);
