// The replay page of a real run, in Debian's headless Chromium (playwright-core drives it; no
// browser download), opened from file:// with the network off:
//   node replay/test/replay_test.mjs RUN_FOLDER [SCREENSHOT.png]
// Checks: no console or page error and no request off file://; one frame per recorded row;
// the page's own kinematics puts every foot where gaitlab's did; seeking to the start and the
// end puts the drawn body where the recorded one projects, so it moves on screen by the
// distance walked; a recorded slip turns that foot's friction arrow red, and grip keeps it
// green; and the canvas's pixels where an independent pinhole model of the page's camera puts
// the ground, the body, a foot and a slipping foot's red arrow (a blank canvas fails). Exits 1
// with every failure listed.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const [runFolder, screenshot] = process.argv.slice(2);
if (!runFolder) {
  console.error('usage: node replay/test/replay_test.mjs RUN_FOLDER [SCREENSHOT.png]');
  process.exit(2);
}
const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
};

// The recorded rows, by column name without the unit.
const lines = readFileSync(resolve(runFolder, 'timeseries.csv'), 'utf8').trim().split('\n');
const header = lines[0].split(',').map((c) => c.replace(/\[.*\]$/, ''));
const rows = lines.slice(1).map((l) => l.split(',').map(Number));
const column = (name) => {
  const i = header.indexOf(name);
  if (i < 0) throw new Error(`timeseries.csv has no column ${name}`);
  return rows.map((r) => r[i]);
};
const events = readFileSync(resolve(runFolder, 'events.csv'), 'utf8').trim().split('\n').slice(1)
  .map((l) => l.match(/^([^,]*),([^,]*),([^,]*),(.*)$/)).filter(Boolean)
  .map((m) => ({ time: Number(m[1]), type: m[2], subject: m[3], detail: m[4] }));

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  // Software WebGL (SwiftShader) on a machine without a GPU; no background connections.
  args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--no-first-run', '--disable-quic'],
});
try {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, offline: true });
  const page = await context.newPage();
  const errors = [], offFile = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:')) return route.continue();
    offFile.push(url);
    return route.abort();
  });
  await page.goto(pathToFileURL(resolve(runFolder, 'replay.html')).href);
  await page.waitForFunction(() => window.gaitlab && window.gaitlab.ready, null, { timeout: 60000 });

  const frames = await page.evaluate(() => window.gaitlab.frames[0]);
  check(frames === rows.length, `one frame per recorded row (${frames} frames, ${rows.length} rows)`);

  // The page's forward kinematics against gaitlab's, at records through the run.
  const legs = await page.evaluate(() => window.gaitlab.legs(0));
  let worst = 0;
  for (const k of [0, Math.floor(frames / 3), Math.floor((2 * frames) / 3), frames - 1]) {
    const result = await page.evaluate(([k, n]) => {
      const g = window.gaitlab;
      g.seek(g.recordTime(0, k));
      const out = [];
      for (let l = 0; l < n; ++l) out.push([g.footWorld(0, l), g.recordedFoot(0, k, l)]);
      return out;
    }, [k, legs.length]);
    for (const [drawn, recorded] of result) {
      worst = Math.max(worst, ...drawn.map((v, i) => Math.abs(v - recorded[i])));
    }
  }
  // float32 angles and positions: a few micrometres over a 0.3 m leg.
  check(worst < 1e-4, `the page's feet are gaitlab's to ${worst.toExponential(2)} m`);

  // Start and end, the camera still: the drawn body where the recorded body projects.
  await page.evaluate(() => window.gaitlab.setFollow(false));
  const body = (k) => ['body_x', 'body_y', 'body_z'].map((c) => column(c)[k]);
  const ends = [];
  for (const k of [0, rows.length - 1]) {
    const [drawn, recorded] = await page.evaluate(([t, p]) => {
      window.gaitlab.seek(t);
      return [window.gaitlab.bodyScreen(0), window.gaitlab.pointScreen(0, p)];
    }, [column('time')[k], body(k)]);
    check(Math.hypot(drawn[0] - recorded[0], drawn[1] - recorded[1]) < 1,
      `at record ${k} the body is drawn where it was (${drawn.map((v) => v.toFixed(1))} px)`);
    ends.push([drawn, recorded]);
  }
  const moved = Math.hypot(ends[1][0][0] - ends[0][0][0], ends[1][0][1] - ends[0][0][1]);
  const walked = Math.hypot(ends[1][1][0] - ends[0][1][0], ends[1][1][1] - ends[0][1][1]);
  check(moved > 50 && Math.abs(moved - walked) < 2,
    `from start to end the body moves ${moved.toFixed(1)} px on screen, the walk's ${walked.toFixed(1)} px`);

  // Pixels: what the canvas shows where a pinhole model of the page's camera, computed here
  // (the camera's pose and field of view read from the page, not its projection), puts the
  // recorded body, a foot and the ground; and a slip's arrow colour read from the canvas. A
  // blank or black canvas fails these.
  const cam = await page.evaluate(() => window.gaitlab.camera(0));
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const project = (p) => {
    const d = p.map((v, i) => v - cam.position[i]);
    const depth = dot(d, cam.forward), half = Math.tan((cam.fov * Math.PI) / 360);
    const x = dot(d, cam.right) / (depth * half * cam.aspect), y = dot(d, cam.up) / (depth * half);
    const [vx, vy, vw, vh] = cam.viewport;
    return [vx + ((x + 1) / 2) * vw, vy + ((1 - y) / 2) * vh];
  };
  // The canvas's pixels in a square of side 2 r + 1 about (x, y), as [r, g, b] each.
  const pixels = (xy, r) => page.evaluate(([x, y, r]) => {
    const canvas = [...document.querySelectorAll('canvas')].find((c) => c.id !== 'timeline');
    const copy = document.createElement('canvas');
    copy.width = canvas.width;
    copy.height = canvas.height;
    const g = copy.getContext('2d');
    g.drawImage(canvas, 0, 0);
    const data = g.getImageData(Math.round(x) - r, Math.round(y) - r, 2 * r + 1, 2 * r + 1).data;
    const out = [];
    for (let i = 0; i < data.length; i += 4) out.push([data[i], data[i + 1], data[i + 2]]);
    return out;
  }, [xy[0], xy[1], r]);
  const luminance = ([r, g, b]) => 0.299 * r + 0.587 * g + 0.114 * b;
  // A slip: a record inside a slip event of the slip analyser (detail "from T0 s for D s"), its
  // foot's arrow red; a record of the same foot gripping under load, green.
  const time = column('time');
  let slip, inside = -1;
  for (const e of events.filter((e) => e.type === 'slip')) {
    const from = Number((e.detail.match(/from ([0-9.]+) s/) || [])[1]);
    const slipping = column(`${e.subject}_slipping`);
    inside = time.findIndex((t, k) => t >= from && t <= e.time && slipping[k] > 0.5);
    if (inside >= 0) { slip = e; break; }
  }
  check(slip !== undefined, 'a slip event spans a record');
  if (slip) {
    const l = legs.indexOf(slip.subject);
    const slipping = column(`${slip.subject}_slipping`), load = column(`${slip.subject}_normal_force`);
    const gripping = slipping.findIndex((s, k) => s < 0.5 && load[k] > 1 && time[k] > 1);
    const arrowAt = (k) => page.evaluate(([t, l]) => {
      window.gaitlab.seek(t);
      return window.gaitlab.frictionArrow(0, l);
    }, [time[k], l]);
    const arrow = await arrowAt(inside);
    check(arrow.visible && arrow.color === 'e02020',
      `${slip.subject} slipping at ${time[inside]} s (event ending ${slip.time} s): friction arrow ${arrow.color}, visible ${arrow.visible}`);
    check(gripping >= 0, `a record of ${slip.subject} gripping under load`);
    if (gripping >= 0) {
      const grip = await arrowAt(gripping);
      check(grip.color === '1a9e4a', `${slip.subject} gripping at ${time[gripping]} s: friction arrow ${grip.color}`);
    }
  }

  await page.evaluate((t) => window.gaitlab.seek(t), column('time')[0]);
  const groundAhead = [column('body_x')[0] + 0.45, column('body_y')[0], 0];
  const ground = (await pixels(project(groundAhead), 1))[4];
  check(ground[1] > ground[0] && ground[1] > ground[2] && luminance(ground) > 100,
    `the ground 0.45 m ahead of the robot is drawn grey-green (rgb ${ground})`);
  const bodyPixel = (await pixels(project(body(0)), 1))[4];
  check(luminance(bodyPixel) < luminance(ground) - 30 && bodyPixel[2] >= bodyPixel[0],
    `the body's centre is drawn in the body's slate blue (rgb ${bodyPixel}, the ground's ${ground})`);
  // The feet where gaitlab's kinematics put them (the page's data, recorded with the run).
  const foot0 = await page.evaluate(() => window.gaitlab.recordedFoot(0, 0, 0));
  const footBlock = await pixels(project(foot0), 2);
  const darkest = Math.min(...footBlock.map(luminance));
  const around = Math.max(...(await pixels(project(foot0), 12)).map(luminance));
  check(darkest < 90 && around > 120,
    `${legs[0]}'s foot sphere is drawn dark where its foot is, on lighter ground (darkest ${darkest.toFixed(0)}, lightest within 12 px ${around.toFixed(0)} of 255)`);

  // A slipping foot's friction arrow, red on the canvas: the slipping record of a foot on the
  // camera's side of the body (not hidden behind it) whose force, so arrow, is largest, its
  // head where the recorded force draws it.
  {
    const bodyAt = (k) => body(k);
    let best = null;
    for (const [l, name] of legs.entries()) {
      const slipping = column(`${name}_slipping`);
      const force = (k) => ['x', 'y', 'z'].map((a) => column(`${name}_friction_${a}`)[k]);
      for (let k = 0; k < rows.length; ++k) {
        if (slipping[k] < 0.5) continue;
        const size = Math.hypot(...force(k));
        if (best && size <= best.size) continue;
        const foot = await page.evaluate(([k, l]) => window.gaitlab.recordedFoot(0, k, l), [k, l]);
        const b = bodyAt(k), toCamera = cam.position.map((v, i) => v - b[i]);
        if (dot(foot.map((v, i) => v - b[i]), toCamera) <= 0) continue;
        best = { l, name, k, size, f: force(k), foot };
      }
    }
    check(best !== null, 'a foot slips on the camera\'s side of the body');
    if (best) {
      await page.evaluate((t) => window.gaitlab.seek(t), time[best.k]);
      const scale = await page.evaluate(() => window.gaitlab.forceScale);
      const radius = await page.evaluate((l) => window.gaitlab.footRadius(0, l), best.l);
      const length = Math.max(best.size * scale, 0.02);
      const head = best.foot.map((v, i) => v + (best.f[i] / best.size) * (length - 0.0075) - (i === 2 ? radius : 0));
      const red = (await pixels(project(head), 4)).filter(([r, g, b]) => r > 150 && g < 100 && b < 100);
      check(red.length > 0,
        `${best.name}'s friction arrow (${best.size.toFixed(2)} N, slipping at ${time[best.k]} s) is drawn red on the canvas (${red.length} red pixels at its head)`);
    }
  }

  if (screenshot) {
    await page.evaluate(() => { window.gaitlab.setFollow(true); window.gaitlab.seek(window.gaitlab.start + window.gaitlab.duration * 0.45); });
    await page.screenshot({ path: screenshot });
    console.log(`screenshot ${screenshot}`);
  }
  // Two runs side by side on one timeline (`gaitlab replay RUN_A RUN_B`), when given.
  if (process.env.TWO_RUN_PAGE) {
    await page.goto(pathToFileURL(resolve(process.env.TWO_RUN_PAGE)).href);
    await page.waitForFunction(() => window.gaitlab && window.gaitlab.ready, null, { timeout: 60000 });
    const both = await page.evaluate(() => window.gaitlab.frames);
    check(both.length === 2 && both[0] === rows.length,
      `the two-run page plays two runs (${both.join(', ')} frames)`);
    const apart = await page.evaluate(() => [window.gaitlab.bodyScreen(0)[0], window.gaitlab.bodyScreen(1)[0]]);
    check(apart[0] < 640 && apart[1] > 640, `each in its half of the page (${apart.map((v) => v.toFixed(0))} px)`);
  }
  // A robot drawn from its URDF's visuals (a kinematic run of tests/robots/quadruped_visuals.urdf):
  // its mesh trunk's 12 triangles are drawn, when given.
  if (process.env.VISUALS_PAGE) {
    await page.goto(pathToFileURL(resolve(process.env.VISUALS_PAGE)).href);
    await page.waitForFunction(() => window.gaitlab && window.gaitlab.ready, null, { timeout: 60000 });
    const triangles = await page.evaluate(() => window.gaitlab.meshTriangles(0));
    check(triangles === 12, `the URDF's visual mesh is drawn (${triangles} triangles)`);
  }
  check(errors.length === 0, `no console or page error${errors.length ? `: ${errors.join(' | ')}` : ''}`);
  check(offFile.length === 0, `no request off file://${offFile.length ? `: ${offFile.join(' ')}` : ''}`);
} finally {
  await browser.close();
}
if (failures.length) {
  console.error(`${failures.length} check(s) failed`);
  process.exit(1);
}
