// A take recorded by the simulated box, on a phone in headless Chromium: log in, open the take,
// the review video plays (its time advances), the skeleton is drawn (the canvas has the
// skeleton's colours, in another place at another frame) and follows the video, a tap on a marker
// moves the video there, the BVH downloaded is byte for byte the take's, the zip holds the take.
//   node tests/browser/take_page.mjs --mocap PATH --mocapbox PATH [--screenshot PNG] [--keep]
//                                    [--takes DIR]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { check, launchPhone, logIn, makePasswordFile, noErrors, parseArgs, loadPlaywright, report,
         run, startServer, tempDir, writeJson } from './support.mjs';

const source = fileURLToPath(new URL('../..', import.meta.url));
const args = parseArgs(process.argv);
const playwright = await loadPlaywright();
const started = Date.now();
const dir = tempDir();

// A short rehearsal: one take with two MARK presses, its review video on.
const scenario = path.join(dir, 'scenario.json');
writeJson(scenario, {
  bvh: path.join(source, 'tests/fixtures/cmu_05_02.bvh'),
  duration: 5.5,
  joints: 'truth',
  events: [
    { t: 0.3, button: 'record', action: 'press' }, { t: 0.4, button: 'record', action: 'release' },
    { t: 1.6, button: 'mark', action: 'press' }, { t: 1.7, button: 'mark', action: 'release' },
    { t: 3.2, button: 'mark', action: 'press' }, { t: 3.3, button: 'mark', action: 'release' },
    { t: 4.6, button: 'record', action: 'press' }, { t: 4.7, button: 'record', action: 'release' },
  ],
});
const config = path.join(dir, 'box.json');
writeJson(config, { take: { review_video: true } });
// --takes DIR: a folder the box has already recorded (to work on the pages without a new run).
const takes = args.takes || path.join(dir, 'takes');
// The review video is made at idle priority after the take closes, and the run waits for it: on
// a busy machine (a parallel build or ctest -j) that is most of the time.
if (!args.takes)
  run(args.mocapbox, ['--platform', 'sim', '--config', config, '--scenario', scenario,
                      '--out', takes], 300000);
const names = fs.readdirSync(takes).filter((n) => n.startsWith('take-'));
check(names.length === 1, `the simulated box recorded one take (${names.join(', ')})`);
const take = path.join(takes, names[0]);

const passwordFile = path.join(dir, 'password');
makePasswordFile(args.mocap, passwordFile);
const serve = startServer(args.mocap, ['serve', '--takes', takes, '--port', '0',
                                       '--password-file', passwordFile]);
const { browser, page, errors } = await launchPhone(playwright);

// The skeleton's pixels (its left side blue, its right orange: the floor and background are
// grey) as 48 x 48 cells, each set when a skeleton pixel falls in it.
function skeletonCells() {
  const c = document.getElementById('skeleton');
  const copy = document.createElement('canvas');
  copy.width = c.width;
  copy.height = c.height;
  const g = copy.getContext('2d');
  g.drawImage(c, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  const cells = new Array(48 * 48).fill(0);
  let pixels = 0;
  for (let y = 0; y < c.height; ++y)
    for (let x = 0; x < c.width; ++x) {
      const i = 4 * (y * c.width + x);
      const [r, gr, b] = [d[i], d[i + 1], d[i + 2]];
      if ((b > r + 60 && b > gr) || (r > b + 80 && r > gr)) {
        ++pixels;
        cells[Math.floor((48 * y) / c.height) * 48 + Math.floor((48 * x) / c.width)] = 1;
      }
    }
  return { pixels, total: c.width * c.height, cells };
}

const sync = () => page.evaluate(() => {
  const v = document.getElementById('video');
  return { time: v.currentTime, paused: v.paused, seeking: v.seeking,
           frame: Number(document.getElementById('skeleton').dataset.frame) };
});
const frameAt = (time, fps) => Math.floor(time * fps + 1e-3);

try {
  const url = await serve.url;
  await logIn(page, url);
  const item = page.locator('.takes li a');
  await item.first().waitFor();
  check(await item.count() === 1, 'the list shows the take');
  const listed = await item.first().innerText();
  check(/2 markers/.test(listed) && /calibrated/.test(listed),
        `its line says what it is: ${listed.replace(/\n/g, ' | ')}`);
  await Promise.all([page.waitForURL(/\/take\.html#/), item.first().tap()]);

  const info = await page.evaluate(async (name) => (await (await fetch('/api/takes')).json())
    .find((t) => t.name === name), names[0]);
  const fps = info.frame_rate || info.frames / info.duration_s;
  check(info.markers.length === 2, `the take has the two marks (${JSON.stringify(info.markers)})`);

  // The video: ready at once, or made by mocap serve while the page looks again.
  await page.waitForFunction(() => {
    const v = document.getElementById('video');
    return !v.hidden && v.readyState >= 2;
  }, null, { timeout: 60000 });
  const canvas = page.locator('#skeleton');
  await page.waitForFunction(() => document.getElementById('skeleton').dataset.frame !== undefined,
                             null, { timeout: 20000 });
  await page.evaluate(() => document.getElementById('video').play());
  await page.waitForFunction(() => document.getElementById('video').currentTime > 0.5, null,
                             { timeout: 20000 });
  // Playing, the skeleton moves on with the video (how closely depends on how fast this
  // machine draws in software; paused, below, it must be the video's frame exactly).
  const a = await sync();
  await page.waitForFunction((f) => Number(document.getElementById('skeleton').dataset.frame) > f,
                             a.frame, { timeout: 10000 });
  const b = await sync();
  check(b.time > a.time && !b.paused,
        `the video plays (${a.time.toFixed(2)} s, then ${b.time.toFixed(2)} s)`);
  check(b.frame > a.frame, `the skeleton plays with it (frame ${a.frame}, then ${b.frame})`);

  // Paused: the skeleton comes to the video's frame at the next frame the page draws.
  const showsVideoFrame = () => page.waitForFunction((rate) => {
    const v = document.getElementById('video');
    const shown = Number(document.getElementById('skeleton').dataset.frame);
    return v.paused && !v.seeking && shown === Math.floor(v.currentTime * rate + 1e-3);
  }, fps, { timeout: 10000 }).catch(() => {});
  await page.evaluate(() => document.getElementById('video').pause());
  await showsVideoFrame();
  const paused = await sync();
  check(paused.frame === frameAt(paused.time, fps),
        `paused, the skeleton shows the video's frame (${paused.frame} at ${paused.time} s)`);
  const before = await page.evaluate(skeletonCells);
  check(before.pixels > 0.003 * before.total,
        `the skeleton is drawn (${before.pixels} of ${before.total} pixels)`);

  // A tap on the second marker: the video goes there, the skeleton with it.
  const mark = info.markers[1];
  await page.locator('.marker-list .marker').nth(1).tap();
  await page.waitForFunction((t) => {
    const v = document.getElementById('video');
    return !v.seeking && Math.abs(v.currentTime - t) < 0.01;
  }, mark.t, { timeout: 10000 });
  await showsVideoFrame();
  const jumped = await sync();
  check(Math.abs(jumped.time - mark.t) < 1 / fps,
        `the marker moves the video to ${mark.t} s (${jumped.time.toFixed(3)} s)`);
  check(Math.abs(jumped.frame - mark.frame) <= 1,
        `and the skeleton to the marker's frame ${mark.frame} (${jumped.frame})`);
  const after = await page.evaluate(skeletonCells);
  const moved = before.cells.filter((c, i) => c !== after.cells[i]).length;
  check(moved >= 5,
        `the skeleton is drawn where the other frame has it (${moved} of 2304 cells differ)`);

  // The picture for docs/BOX.md: the take at its second marker.
  if (args.screenshot) {
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.waitForTimeout(100);
    await page.screenshot({ path: args.screenshot });
    console.log(`screenshot: ${args.screenshot}`);
  }

  // Downloads: the BVH byte for byte; the zip, the take's folder.
  const download = async (label) => {
    const [d] = await Promise.all([page.waitForEvent('download'),
                                   page.locator('.files a', { hasText: label }).tap()]);
    return fs.readFileSync(await d.path());
  };
  const bvh = await download('Skeleton, BVH');
  check(bvh.equals(fs.readFileSync(path.join(take, 'take.bvh'))),
        `the BVH downloaded is the take's (${bvh.length} bytes)`);
  const zip = await download('The whole take');
  check(zip.subarray(0, 2).toString() === 'PK' && zip.includes(`${names[0]}/take.bvh`),
        `the zip holds the take's folder (${zip.length} bytes)`);

  noErrors(errors);
} catch (e) {
  if (!process.exitCode) console.error(`FAIL: ${e.message}`);
  console.error(serve.output());
  process.exitCode = 1;
} finally {
  await browser.close();
  await serve.stop();
  if (args.keep) console.log(`kept ${dir}`);
  else fs.rmSync(dir, { recursive: true, force: true });
}
report(started);
