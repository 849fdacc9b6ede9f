// Opens a report.html in headless Chromium (Debian's, driven by playwright-core) from file://
// and checks it as a person would: no console errors, one table row per wall and room, a click
// on a wall shows its thickness, the 3D view starts, the screenshots are not blank, and at three
// window sizes the wall points are drawn on their walls (`alignment`).
//
//   node scripts/check_report.js REPORT.html MODEL.json OUT_DIR
//
// Prints one JSON line of what it measured; exits 1 with the reasons when a check fails.
// Chromium: $SPACEWISE_CHROMIUM or /usr/bin/chromium; playwright-core from .tools/node_modules.
'use strict';
const fs = require('fs');
const path = require('path');
const root = path.join(__dirname, '..');
const { chromium } = require(path.join(root, '.tools/node_modules/playwright-core'));

const [report, modelPath, outDir] = process.argv.slice(2);
if (!report || !modelPath || !outDir) {
  console.error('usage: node scripts/check_report.js REPORT.html MODEL.json OUT_DIR');
  process.exit(2);
}
const model = JSON.parse(fs.readFileSync(modelPath, 'utf8'));
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };

// How much of a screenshot is not background: decoded by the browser itself.
async function inkShare(page, png) {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = 'data:image/png;base64,' + b64;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const first = [d[0], d[1], d[2]];
    let ink = 0; const colours = new Set();
    for (let i = 0; i < d.length; i += 4 * 7) {
      if (Math.abs(d[i] - first[0]) + Math.abs(d[i + 1] - first[1]) + Math.abs(d[i + 2] - first[2]) > 24) ink++;
      colours.add((d[i] >> 4) << 8 | (d[i + 1] >> 4) << 4 | (d[i + 2] >> 4));
    }
    return { ink: ink / (d.length / 28), colours: colours.size };
  }, png.toString('base64'));
}

// Points and walls in one transform, at a window size: with only the wall class shown, each
// wall's own points (within 2 cm of its faces in the model) must be drawn on the canvas within
// 2 px of where the SVG puts them (the wall's drawn faces; its screen matrix, as the browser
// laid it out). Returns, per wall with at least 20 points on screen, the share that is.
async function alignment(browser, url, width, height) {
  const page = await browser.newPage({ viewport: { width, height } });
  await page.goto(url);
  await page.waitForFunction(() => document.documentElement.dataset.ready === 'plan', null, { timeout: 30000 });
  const walls = await page.evaluate(async () => {
    const SW = window.SW, P = SW.points, O = SW.origin;
    for (const lab of document.querySelectorAll('#layers label')) {
      const name = lab.textContent.split(' ')[0], box = lab.querySelector('input');
      if (name in SW.layers.classes && (name === 'wall') !== box.checked) box.click();
    }
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const canvas = document.getElementById('plan-points');
    const px = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    const cr = canvas.getBoundingClientRect(), kx = canvas.width / cr.width, ky = canvas.height / cr.height;
    const lit = (x, y) => x >= 0 && y >= 0 && x < canvas.width && y < canvas.height && px[(y * canvas.width + x) * 4 + 3] > 0;
    const wc = P.names.indexOf('wall');
    const out = [];
    for (const w of SW.model.walls || []) {
      const node = document.querySelector(`#plan-svg polygon.wall[data-id="${w.id}"]`);
      const m = node && node.getScreenCTM();
      if (!m || wc < 0) continue;
      const p = [w.axis[0][0] - O[0], w.axis[0][1] - O[1]], q = [w.axis[1][0] - O[0], w.axis[1][1] - O[1]];
      const len = Math.hypot(q[0] - p[0], q[1] - p[1]), u = [(q[0] - p[0]) / len, (q[1] - p[1]) / len];
      let n = 0, hit = 0;
      for (let i = 0; i < P.n; i++) {
        if (P.cls[i] !== wc) continue;
        const dx = P.x[i] - p[0], dy = P.y[i] - p[1], a = dx * u[0] + dy * u[1];
        if (a < 0.2 || a > len - 0.2 || Math.abs(-dx * u[1] + dy * u[0]) > w.thickness / 2 + 0.02) continue;
        const sx = m.a * P.x[i] + m.c * P.y[i] + m.e, sy = m.b * P.x[i] + m.d * P.y[i] + m.f;
        if (sx < cr.left + 3 || sy < cr.top + 3 || sx > cr.right - 3 || sy > cr.bottom - 3) continue;
        n++;
        const cx = Math.floor((sx - cr.left) * kx), cy = Math.floor((sy - cr.top) * ky), r = Math.ceil(2 * kx);
        let ok = false;
        for (let ey = -r; ey <= r && !ok; ey++) for (let ex = -r; ex <= r && !ok; ex++) ok = lit(cx + ex, cy + ey);
        if (ok) hit++;
      }
      if (n >= 20) out.push([w.id, n, hit / n]);
    }
    return out;
  });
  await page.close();
  return walls;
}

(async () => {
  const browser = await chromium.launch({
    executablePath: process.env.SPACEWISE_CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader'],
  });
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  const errors = [], requests = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!/^(file|blob|data):/.test(r.url())) requests.push(r.url()); });
  const url = 'file://' + path.resolve(report);
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => document.documentElement.dataset.ready === 'plan', null, { timeout: 30000 });
  const openMs = Date.now() - t0;
  const readyMs = Number(await page.evaluate(() => document.documentElement.dataset.readyMs));

  const rows = await page.evaluate(() => ({
    walls: document.querySelectorAll('#table-walls tbody tr').length,
    spaces: document.querySelectorAll('#table-spaces tbody tr').length,
  }));
  check(rows.walls === model.walls.length, `walls table has ${rows.walls} rows for ${model.walls.length} walls`);
  check(rows.spaces === model.spaces.length, `rooms table has ${rows.spaces} rows for ${model.spaces.length} rooms`);

  // Click the first wall on the plan, where it is drawn, as a person would.
  const wall = model.walls[0];
  await page.locator(`#plan-svg polygon.wall[data-id="${wall.id}"]`).click();
  const inspector = await page.locator('#inspector').innerText();
  const thickness = wall.thickness.toFixed(3) + ' m';
  check(inspector.includes(wall.id) && inspector.includes(thickness), `clicking ${wall.id} shows ${JSON.stringify(inspector.slice(0, 200))}, not its thickness ${thickness}`);
  // A warning that names elements outlines them on the plan when clicked.
  const named = await page.evaluate(() => JSON.parse(document.getElementById('sw-meta').textContent).warnings.findIndex((w) => w.elements.length));
  let flagged = null;
  if (named >= 0) {
    await page.locator('#warnings li').nth(named).click();
    flagged = await page.evaluate(() => document.querySelectorAll('#plan-svg .hi.flag').length);
    check(flagged > 0, 'clicking a warning that names elements outlines none of them');
    await page.keyboard.press('Escape');
    await page.click('#zoom-fit');
    await page.locator(`#plan-svg polygon.wall[data-id="${wall.id}"]`).click();
  }
  await page.mouse.move(5, 5);
  const shot = await page.screenshot();
  fs.writeFileSync(path.join(outDir, 'report.png'), shot);
  const plan = await page.locator('#plan').screenshot();
  const planInk = await inkShare(page, plan);
  check(planInk.ink > 0.05 && planInk.colours > 8, `the plan looks blank: ${JSON.stringify(planInk)}`);

  await page.click('#tab-3d');
  await page.waitForFunction(() => document.documentElement.dataset.ready3d, null, { timeout: 30000 });
  const ready3d = await page.evaluate(() => document.documentElement.dataset.ready3d);
  check(ready3d !== 'failed', 'the 3D view did not start');
  const view3d = await page.locator('#view3d').screenshot();
  fs.writeFileSync(path.join(outDir, 'report-3d.png'), view3d);
  const ink3d = await inkShare(page, view3d);
  check(ink3d.ink > 0.05 && ink3d.colours > 8, `the 3D view looks blank: ${JSON.stringify(ink3d)}`);

  // Three window sizes and aspect ratios (wide, nearly square, tall).
  const aligned = {};
  if (await page.evaluate(() => window.SW.points.n > 0)) {
    for (const [w, h] of [[1600, 1000], [1200, 1100], [800, 1400]]) {
      const walls = await alignment(browser, url, w, h);
      const worst = walls.reduce((a, b) => (b[2] < a[2] ? b : a), walls[0] || ['-', 0, 1]);
      aligned[w + 'x' + h] = { walls: walls.length, worst: worst[0], share: +worst[2].toFixed(3) };
      check(walls.length >= Math.min(3, model.walls.length), `at ${w}x${h} only ${walls.length} walls have their points on screen`);
      for (const [id, n, share] of walls) {
        check(share >= 0.95, `at ${w}x${h} only ${(share * 100).toFixed(1)} % of ${id}'s ${n} points are drawn within 2 px of the wall`);
      }
    }
  }

  check(errors.length === 0, `console errors: ${errors.join(' | ')}`);
  check(requests.length === 0, `network requests: ${requests.join(' ')}`);
  await browser.close();
  console.log(JSON.stringify({ openMs, readyMs, ready3dMs: Number(ready3d), rows, flagged, planInk, ink3d, aligned, bytes: fs.statSync(report).size }));
  if (failures.length) {
    console.error(failures.map((f) => 'check_report: ' + f).join('\n'));
    process.exit(1);
  }
})().catch((e) => { console.error('check_report:', e); process.exit(1); });
