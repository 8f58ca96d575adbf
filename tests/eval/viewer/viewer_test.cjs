// The viewer in a real browser: Debian's Chromium, headless, driven by
// playwright-core. Usage:
//   node viewer_test.cjs RUN_DIR SCREENSHOT.png          checks (exit 1 on a failure)
//   node viewer_test.cjs RUN_DIR SCREENSHOT.png --measure  also prints open and step times
// RUN_DIR holds fused/fusion.json and viewer/ (`trisense view RUN_DIR`).
'use strict';

const fs = require('fs');
const path = require('path');
const { chromium } = require('playwright-core');

const [runDir, screenshotPath, mode] = process.argv.slice(2);
const failures = [];
const errors = [];  // what the page reported
function check(ok, what) {
  console.log((ok ? 'ok   ' : 'FAIL ') + what);
  if (!ok) failures.push(what);
}

async function syncState(page) {
  return page.$eval('#sync-state', (e) => ({
    frame: Number(e.dataset.frame), scan: e.dataset.scan === '' ? null : Number(e.dataset.scan),
    pose: Number(e.dataset.pose),
  }));
}

// The state must be what sync gave: the frame's pose in the fused track and
// the scan fusion.json associates with that pose.
function consistent(s, fusion) {
  const k = fusion.frame_index.indexOf(s.frame);
  return k === s.pose && k >= 0 && s.scan === Math.round(fusion.frame_scans[k]);
}

(async () => {
  const fusion = JSON.parse(fs.readFileSync(path.join(runDir, 'fused', 'fusion.json'), 'utf8'));
  const url = 'file://' + path.resolve(runDir, 'viewer', 'index.html');
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page.on('pageerror', (e) => errors.push('page error: ' + e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push('console error: ' + m.text()); });
  page.on('requestfailed', (r) => errors.push('failed request: ' + r.url()));

  // Open: from the navigation to the page being usable (its views drawn and
  // its controls live; the radargram image may still be decoding).
  const t0 = Date.now();
  await page.goto(url, { waitUntil: 'commit' });
  await page.waitForSelector('#sync-state[data-ready="true"]', { state: 'attached', timeout: 30000 });
  const openMs = Date.now() - t0;
  await page.waitForLoadState('load');
  const readyMs = await page.$eval('#sync-state', (e) => Number(e.dataset.readyMs));

  const start = await syncState(page);
  check(consistent(start, fusion), `first state is sync's: ${JSON.stringify(start)}`);
  let s = start;
  for (let i = 1; i <= 3; ++i) {
    await page.getByRole('button', { name: 'Next', exact: true }).click();
    s = await syncState(page);
    check(s.frame === start.frame + i && consistent(s, fusion),
          `Next ${i}: frame ${s.frame}, scan ${s.scan}, pose ${s.pose}`);
  }
  check(s.frame !== start.frame && s.scan !== start.scan && s.pose !== start.pose,
        'frame, scan and pose all moved after three Nexts');
  await page.getByRole('button', { name: 'Previous', exact: true }).click();
  check((await syncState(page)).frame === s.frame - 1, 'Previous steps back one frame');
  await page.keyboard.press('ArrowRight');
  check((await syncState(page)).frame === s.frame, 'the right arrow key steps forward');

  // The slider chooses a frame too.
  const target = Math.floor(fusion.frame_index[Math.floor(fusion.frame_index.length / 2)]);
  await page.locator('#slider').fill(String(target));
  const sl = await syncState(page);
  check(sl.frame === target && consistent(sl, fusion), `slider to ${target}: frame ${sl.frame}, scan ${sl.scan}, pose ${sl.pose}`);

  // A click on the radargram at 70 % of its plot: the frame whose scan is
  // nearest the clicked scan, and every view with it.
  const box = await page.locator('#radargram').boundingBox();
  const plot = await page.$eval('#radargram', (c) => ({
    left: Number(c.dataset.plotLeft), width: Number(c.dataset.plotWidth), scans: Number(c.dataset.scans),
    canvasWidth: c.width,
  }));
  const xCanvas = plot.left + 0.7 * plot.width;
  await page.mouse.click(box.x + xCanvas * box.width / plot.canvasWidth, box.y + box.height / 2);
  // The scan under the pointer, as the page read it (the click lands on a whole CSS pixel).
  const clickedScan = await page.$eval('#radargram', (c) => Number(c.dataset.clickedScan));
  check(Math.abs(clickedScan - 0.7 * plot.scans) <= 2 * plot.scans / plot.width + 1,
        `the click read scan ${clickedScan.toFixed(1)} where 70 % of the plot is scan ${(0.7 * plot.scans).toFixed(1)}`);
  const c = await syncState(page);
  let nearest = null;
  for (let k = 0; k < fusion.frame_index.length; ++k) {
    if (nearest === null || Math.abs(fusion.frame_scans[k] - clickedScan) < Math.abs(fusion.frame_scans[nearest] - clickedScan)) nearest = k;
  }
  check(c.frame === fusion.frame_index[nearest] && consistent(c, fusion),
        `radargram click at scan ${clickedScan.toFixed(1)} chose frame ${c.frame} (scan ${c.scan}; nearest is frame ${fusion.frame_index[nearest]})`);

  // A click on a camera pose in the world view chooses its frame.
  const pose = Math.floor(fusion.frame_index.length / 4);
  const [px, py] = await page.evaluate((k) => window.trisenseViewer.poseOnScreen(k), pose);
  await page.mouse.click(px, py);
  const w = await syncState(page);
  check(w.pose === pose && consistent(w, fusion), `click on pose ${pose} in 3D: frame ${w.frame}, scan ${w.scan}, pose ${w.pose}`);

  // The deck plan (the run made its map/): a click on it chooses the frame
  // whose camera centre is nearest; the GPR slice is a layer that switches.
  const map = JSON.parse(fs.readFileSync(path.join(runDir, 'map', 'map.json'), 'utf8'));
  check(await page.isVisible('#plan'), 'the plan view is shown');
  const aim = map.frames[Math.floor(map.frames.length * 0.6)];
  await page.locator('#plan').scrollIntoViewIfNeeded();
  const [sx, sy] = await page.evaluate(([x, y]) => window.trisenseViewer.planOnScreen(x, y), [aim[1], aim[2]]);
  await page.mouse.click(sx, sy);
  const clicked = (await page.$eval('#plan', (e) => e.dataset.clicked)).split(',').map(Number);
  let near = null;
  for (const f of map.frames) {
    const d = (f[1] - clicked[0]) ** 2 + (f[2] - clicked[1]) ** 2;
    if (near === null || d < near.d) near = { f: f[0], d };
  }
  const pl = await syncState(page);
  check(pl.frame === near.f && consistent(pl, fusion),
        `plan click at (${clicked[0].toFixed(3)}, ${clicked[1].toFixed(3)}) m chose frame ${pl.frame} (nearest centre: frame ${near.f}; aimed at frame ${aim[0]})`);
  check(await page.$eval('#plan', (e) => e.dataset.frameShown) === String(pl.frame), 'the plan marks the chosen frame');
  // A screenshot's RGBA pixels, decoded in the page.
  await page.evaluate(() => {
    window.testPixels = async (b64) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + b64;
      await img.decode();
      const cv = document.createElement('canvas');
      cv.width = img.width; cv.height = img.height;
      const g = cv.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, cv.width, cv.height).data;
    };
  });
  const planShot = async () => (await page.locator('#plan').screenshot()).toString('base64');
  const before = await planShot();
  await page.locator('#show-gpr-slice').check();
  const withSlice = await planShot();
  check(before !== withSlice, 'the GPR slice layer changes the plan when switched on');
  const planStats = await page.evaluate(async (b64) => {
    const px = await window.testPixels(b64);
    let drawn = 0;
    for (let i = 0; i < px.length; i += 4) if (Math.abs(px[i] - 250) + Math.abs(px[i + 1] - 250) + Math.abs(px[i + 2] - 250) > 30) ++drawn;
    return drawn / (px.length / 4);
  }, withSlice);
  check(planStats > 0.1, `the plan drew the surface and the slice: ${(100 * planStats).toFixed(1)} % of its pixels`);
  await page.locator('#show-gpr-slice').uncheck();

  // The camera frame and the 3D view are drawn: count colours in a screenshot.
  await page.waitForFunction(() => document.getElementById('camera-image').complete);
  const shot = await page.screenshot({ path: screenshotPath, fullPage: true });
  const stats = await page.evaluate(async (b64) => {
    const px = await window.testPixels(b64);
    const colours = new Set();
    let dark = 0;
    for (let i = 0; i < px.length; i += 4) {
      colours.add((px[i] >> 3) << 10 | (px[i + 1] >> 3) << 5 | (px[i + 2] >> 3));
      if (px[i] + px[i + 1] + px[i + 2] < 600) ++dark;
    }
    // The world view's own pixels (WebGL, kept for reading).
    const gl = document.querySelector('#world-box canvas');
    const w2 = document.createElement('canvas');
    w2.width = gl.width; w2.height = gl.height;
    const g2 = w2.getContext('2d');
    g2.drawImage(gl, 0, 0);
    const wp = g2.getImageData(0, 0, w2.width, w2.height).data;
    let drawn = 0;
    for (let i = 0; i < wp.length; i += 4) if (Math.abs(wp[i] - 250) + Math.abs(wp[i + 1] - 250) + Math.abs(wp[i + 2] - 250) > 30) ++drawn;
    return { colours: colours.size, inked: dark / (px.length / 4), world: drawn / (wp.length / 4) };
  }, shot.toString('base64'));
  check(stats.colours > 64 && stats.inked > 0.05, `screenshot is not blank: ${stats.colours} colours, ${(100 * stats.inked).toFixed(1)} % inked`);
  check(stats.world > 0.01, `the world view drew the survey: ${(100 * stats.world).toFixed(2)} % of its pixels`);
  check(errors.length === 0, 'no page errors' + (errors.length ? ': ' + errors.join('; ') : ''));

  if (mode === '--measure') {
    // Stepping: Next, then wait until the new frame is decoded and drawn.
    const steps = 40;
    const stepMs = await page.evaluate(async (n) => {
      const next = document.getElementById('next');
      const img = document.getElementById('camera-image');
      document.getElementById('prev').click();
      const t = performance.now();
      for (let i = 0; i < n; ++i) {
        next.click();
        if (!img.hidden) await img.decode();
        await new Promise((r) => requestAnimationFrame(r));
      }
      return (performance.now() - t) / n;
    }, steps);
    console.log(`measure: open ${openMs} ms (navigation to ready; the page's own clock: ${readyMs} ms), step ${stepMs.toFixed(1)} ms a frame = ${(1000 / stepMs).toFixed(1)} frames/s over ${steps} frames`);
  }
  await browser.close();
  if (failures.length) {
    console.log(`${failures.length} check(s) failed`);
    process.exit(1);
  }
})().catch((e) => {
  console.log('FAIL ' + e.message + (errors.length ? '\n' + errors.join('\n') : ''));
  process.exit(1);
});
