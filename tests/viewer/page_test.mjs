// Headless-Chromium tests of the replay viewer (docs/viewer.md), run by CTest:
//   node page_test.mjs CASE --drnsim BIN --work DIR [--run-dir DIR] [--chromium PATH]
// CASE: fixture (makes the small run), grid, flight, errors, perf (--run-dir: a large run;
// prints the time to ready, fails above --limit-ms). Pages are opened from file://, as a user
// opens index.html from disk. Each check prints one line; any failure exits 1.
import { spawnSync } from 'node:child_process';
import { cpSync, existsSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { inflateSync } from 'node:zlib';

const args = process.argv.slice(2);
const kase = args[0];
const opt = (name, def) => {
  const i = args.indexOf('--' + name);
  return i >= 0 ? args[i + 1] : def;
};
const drnsim = resolve(opt('drnsim', 'build/release/drnsim'));
const work = resolve(opt('work', '/tmp/drnsim-viewer-test'));
const chromiumPath = opt('chromium', '/usr/bin/chromium');
const webDir = resolve(opt('web', new URL('../../src/viewer/web', import.meta.url).pathname));
const smallRun = join(work, 'run_small');

let failures = 0, passes = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (ok) ++passes;
  else ++failures;
  return ok;
}

function run(cmd, argv, expectCode = 0) {
  const r = spawnSync(cmd, argv, { encoding: 'utf8' });
  if (expectCode !== null && r.status !== expectCode)
    throw new Error(`${cmd} ${argv.join(' ')}: exit ${r.status}, expected ${expectCode}\n${r.stdout}\n${r.stderr}`);
  return r;
}

// ---- small helpers: CSV, PGM, PNG ---------------------------------------------------------
function readCsv(path) {
  const lines = readFileSync(path, 'utf8').trim().split('\n');
  const head = lines[0].split(',');
  return lines.slice(1).map((l) => Object.fromEntries(l.split(',').map((v, i) => [head[i], Number(v)])));
}

function readPgm(path) {
  const b = readFileSync(path);
  const tokens = [];
  let i = 0;
  while (tokens.length < 4) {
    while (/\s/.test(String.fromCharCode(b[i]))) ++i;
    let s = '';
    while (!/\s/.test(String.fromCharCode(b[i]))) s += String.fromCharCode(b[i++]);
    tokens.push(s);
  }
  ++i;
  const [magic, w, h] = [tokens[0], Number(tokens[1]), Number(tokens[2])];
  if (magic !== 'P5') throw new Error(`${path}: not a binary PGM`);
  return { width: w, height: h, pixels: b.subarray(i, i + w * h) };
}

// ROS thresholds, as the ROS map YAML says (occupied_thresh 0.65, free_thresh 0.196).
const pgmClass = (v) => {
  const p = (255 - v) / 255;
  return p > 0.65 ? 1 : p < 0.196 ? 0 : 2;
};

function decodePng(buf) {
  let pos = 8, width = 0, height = 0, ctype = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('ascii', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) throw new Error('PNG: only 8-bit, non-interlaced');
      ctype = data[9];
    } else if (type === 'IDAT') idat.push(data);
    pos += 12 + len;
  }
  const bpp = ctype === 6 ? 4 : ctype === 2 ? 3 : 0;
  if (!bpp) throw new Error('PNG: colour type ' + ctype);
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)];
    for (let x = 0; x < stride; ++x) {
      const r = raw[y * (stride + 1) + 1 + x];
      const a = x >= bpp ? out[y * stride + x - bpp] : 0;
      const b = y > 0 ? out[(y - 1) * stride + x] : 0;
      const c = x >= bpp && y > 0 ? out[(y - 1) * stride + x - bpp] : 0;
      let v;
      if (f === 0) v = r;
      else if (f === 1) v = r + a;
      else if (f === 2) v = r + b;
      else if (f === 3) v = r + ((a + b) >> 1);
      else {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v = r + (pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
      }
      out[y * stride + x] = v & 255;
    }
  }
  return { width, height, bpp, pixels: out };
}

// Not blank: many colours, no single colour covering almost everything, some contrast.
function blankness(png) {
  const counts = new Map();
  let sum = 0, sum2 = 0;
  const n = png.width * png.height;
  for (let i = 0; i < n; ++i) {
    const o = i * png.bpp;
    const key = (png.pixels[o] >> 3) << 10 | (png.pixels[o + 1] >> 3) << 5 | png.pixels[o + 2] >> 3;
    counts.set(key, (counts.get(key) || 0) + 1);
    const l = 0.3 * png.pixels[o] + 0.59 * png.pixels[o + 1] + 0.11 * png.pixels[o + 2];
    sum += l;
    sum2 += l * l;
  }
  const top = Math.max(...counts.values()) / n;
  const sd = Math.sqrt(Math.max(0, sum2 / n - (sum / n) ** 2));
  return { colours: counts.size, top, sd };
}

// ---- the browser -------------------------------------------------------------------------
const require = createRequire(join(webDir, 'package.json'));
const { chromium } = require('playwright-core');

async function withPage(fn) {
  // Playwright gives every launch a fresh temporary profile (--user-data-dir of its own).
  const browser = await chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const logs = [];
    page.on('console', (m) => logs.push(`${m.type()}: ${m.text()}`));
    page.on('pageerror', (e) => logs.push(`pageerror: ${e.message}`));
    return await fn(page, logs);
  } finally {
    await browser.close();
  }
}

async function openSite(page, site) {
  const t0 = Date.now();
  await page.goto(pathToFileURL(join(site, 'index.html')).href);
  await page.waitForFunction(() => window.drnsimReady === true || window.drnsimError !== undefined,
                             null, { timeout: 30000 });
  const seen = Date.now();
  const origin = await page.evaluate(() => performance.timeOrigin);
  return { wallMs: seen - t0, navStartMs: origin - t0, readyMs: await page.evaluate(() => window.drnsimReadyMs),
           error: await page.evaluate(() => window.drnsimError) };
}

async function setSlider(page, value) {
  await page.evaluate((v) => {
    const s = document.getElementById('slider');
    s.value = String(v);
    s.dispatchEvent(new Event('input', { bubbles: true }));
  }, value);
  return page.evaluate(() => window.drnsimTest.markerScreenPositions());
}

// The overlay rendered top-down against the PGM, cell by cell.
async function checkOverlay(page, site, runDir, mapName) {
  const man = JSON.parse(readFileSync(join(site, 'manifest.json'), 'utf8'));
  const m = man.maps.find((x) => x.name === mapName);
  const got = await page.evaluate((i) => window.drnsimTest.overlayTopDown(i), m.index);
  const pgm = readPgm(join(runDir, mapName + '.pgm'));
  let agree = 0;
  const frac = (cls) => [0, 1, 2].map((k) => cls.filter((c) => c === k).length / cls.length);
  const want = new Array(pgm.width * pgm.height);
  for (let y = 0; y < pgm.height; ++y)
    for (let x = 0; x < pgm.width; ++x)
      want[x + y * pgm.width] = pgmClass(pgm.pixels[(pgm.height - 1 - y) * pgm.width + x]);
  for (let c = 0; c < want.length; ++c) agree += want[c] === got.classes[c];
  const fw = frac(want), fg = frac(got.classes);
  const fmt = (f) => f.map((v) => v.toFixed(3)).join('/');
  check(got.width === pgm.width && got.height === pgm.height, `${mapName}: overlay is ${got.width} x ${got.height} cells like the PGM`);
  check(agree === want.length,
        `${mapName}: overlay pixels match the PGM's free/occupied/unknown split cell by cell ` +
        `(${agree}/${want.length}; fractions page ${fmt(fg)}, PGM ${fmt(fw)})`);
  check(fw[0] > 0 && fw[1] > 0, `${mapName}: the map has free and occupied cells (a meaningful comparison)`);
}

function makeSite(runDir, out, extra = []) {
  rmSync(out, { recursive: true, force: true });
  return run(drnsim, ['view', runDir, '--out', out, ...extra]);
}

// ---- cases -------------------------------------------------------------------------------
async function caseFixture() {
  mkdirSync(work, { recursive: true });
  rmSync(smallRun, { recursive: true, force: true });
  run(drnsim, ['run', 'paper-single', '--set', 'mc_runs=2', '--set', 'episodes=3', '--set', 'steps=40',
               '--out', smallRun, '--quiet', '--threads', '1']);
  check(existsSync(join(smallRun, 'scans.npy')), 'drnsim run wrote scans.npy');
}

async function caseGrid() {
  const site = join(work, 'site_grid');
  makeSite(smallRun, site);
  const traj = readCsv(join(smallRun, 'trajectories.csv'));
  const K = Math.max(...traj.map((r) => r.step));
  await withPage(async (page, logs) => {
    const r = await openSite(page, site);
    if (!check(!r.error, `page ready without error (${r.error || 'ok'}), ready at ${r.readyMs.toFixed(0)} ms`)) {
      console.log(logs.join('\n'));
      return;
    }
    check(await page.evaluate(() => document.body.dataset.ready === '1'), 'ready flag set on <body>');
    const shotPath = join(work, 'grid.png');
    const shot = await page.screenshot({ path: shotPath });
    const b = blankness(decodePng(shot));
    check(b.colours > 50 && b.top < 0.8 && b.sd > 10,
          `screenshot ${shotPath} is not blank (${b.colours} colours, top colour ${(100 * b.top).toFixed(1)} %, sd ${b.sd.toFixed(1)})`);
    for (const name of ['belief_team', 'belief_uav0', 'ground_truth']) await checkOverlay(page, site, smallRun, name);

    const p0 = await setSlider(page, 0);
    const w0 = await page.evaluate(() => window.drnsimTest.markerWorldPositions());
    const pK = await setSlider(page, K);
    const wK = await page.evaluate(() => window.drnsimTest.markerWorldPositions());
    const state = await page.evaluate(() => window.drnsimTest.state());
    check(state.step === K, `slider at ${K}: step ${state.step}`);
    const moved = p0.map((p, i) => Math.hypot(p[0] - pK[i][0], p[1] - pK[i][1]));
    check(moved.some((d) => d > 2), `moving the slider moves the UAV markers on screen (${moved.map((d) => d.toFixed(1)).join(', ')} px)`);
    let worst = 0;
    for (const [k, w] of [[0, w0], [K, wK]])
      w.forEach((p, i) => {
        const row = traj.find((t) => t.uav === i && t.step === k);
        worst = Math.max(worst, Math.hypot(p[0] - row.x_m, p[1] - row.y_m));
      });
    check(worst < 1e-4, `markers sit at trajectories.csv's cell centres at steps 0 and ${K} (worst ${worst.toExponential(2)} m)`);
    await setSlider(page, Math.floor(K / 2));
    const beams = await page.evaluate(() => document.getElementById('beams').disabled === false);
    check(beams, 'radar beams available (scans.npy)');
    await page.screenshot({ path: join(work, 'grid_mid.png') });
  });
}

// A synthetic flight trajectory over the grid run's cells: 12 samples per step, positions
// eased between cell centres, z bobbing around the altitude, yaw along the move.
function writeFlight(runDir) {
  const traj = readCsv(join(runDir, 'trajectories.csv'));
  const M = Math.max(...traj.map((r) => r.uav)) + 1, K = Math.max(...traj.map((r) => r.step));
  const per = 12, dt = 1 / 24, stepS = per * dt;
  const rows = ['t_s,uav,x_m,y_m,z_m,yaw_deg'];
  const at = (i, k) => traj.find((t) => t.uav === i && t.step === k);
  const samples = [];
  for (let s = 0; s <= K * per; ++s) {
    const t = s * dt, k = Math.min(K - 1, Math.floor(s / per)), f = s / per - k;
    for (let i = 0; i < M; ++i) {
      const a = at(i, k), b = at(i, k + 1);
      const e = f * f * (3 - 2 * f);
      const x = a.x_m + (b.x_m - a.x_m) * e, y = a.y_m + (b.y_m - a.y_m) * e;
      const z = 1.5 + 0.1 * Math.sin(t);
      const yaw = (Math.atan2(b.y_m - a.y_m, b.x_m - a.x_m) * 180) / Math.PI;
      rows.push(`${t.toFixed(6)},${i},${x.toFixed(6)},${y.toFixed(6)},${z.toFixed(6)},${yaw.toFixed(3)}`);
      samples.push({ t, i, x, y, z });
    }
  }
  writeFileSync(join(runDir, 'flight_trajectory.csv'), rows.join('\n') + '\n');
  const steps = ['step,t_s'];
  for (let k = 0; k <= K; ++k) steps.push(`${k},${(k * stepS).toFixed(6)}`);
  writeFileSync(join(runDir, 'flight_steps.csv'), steps.join('\n') + '\n');
  return { M, K, dt, per, samples };
}

async function caseFlight() {
  const dir = join(work, 'run_flight');
  rmSync(dir, { recursive: true, force: true });
  cpSync(smallRun, dir, { recursive: true });
  const f = writeFlight(dir);
  const site = join(work, 'site_flight');
  makeSite(dir, site);
  await withPage(async (page, logs) => {
    const r = await openSite(page, site);
    if (!check(!r.error, `flight page ready without error (${r.error || 'ok'})`)) {
      console.log(logs.join('\n'));
      return;
    }
    const st = await page.evaluate(() => window.drnsimTest.state());
    check(st.mode === 'flight', `manifest mode ${st.mode}`);
    // Between two samples the marker is the linear interpolation of the two.
    const s = 5 * f.per + 4, t = (s + 0.5) * f.dt;
    await setSlider(page, t);
    const w = await page.evaluate(() => window.drnsimTest.markerWorldPositions());
    const st2 = await page.evaluate(() => window.drnsimTest.state());
    let worst = 0;
    for (let i = 0; i < f.M; ++i) {
      const a = f.samples[s * f.M + i], b = f.samples[(s + 1) * f.M + i];
      const want = [(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2];
      worst = Math.max(worst, Math.hypot(w[i][0] - want[0], w[i][1] - want[1], w[i][2] - want[2]));
    }
    check(worst < 2e-3, `flight: marker at t = ${t.toFixed(4)} s interpolates between samples (worst ${worst.toExponential(2)} m)`);
    check(st2.step === 5, `flight: slider time ${t.toFixed(3)} s is in step 5 (page: ${st2.step})`);
    const p1 = await setSlider(page, 0.5);
    const p2 = await setSlider(page, f.K * f.per * f.dt * 0.9);
    const moved = p1.map((p, i) => Math.hypot(p[0] - p2[i][0], p[1] - p2[i][1]));
    check(moved.some((d) => d > 2), `flight: the slider moves the markers (${moved.map((d) => d.toFixed(1)).join(', ')} px)`);
    await page.screenshot({ path: join(work, 'flight.png') });
  });
}

async function expectPageError(site, pattern, what) {
  await withPage(async (page) => {
    const r = await openSite(page, site);
    const box = await page.evaluate(() => {
      const e = document.getElementById('error');
      const s = getComputedStyle(e);
      return { text: e.textContent, visible: s.display !== 'none' && e.offsetHeight > 0 };
    });
    check(box.visible && pattern.test(box.text) && !(await page.evaluate(() => window.drnsimReady)),
          `${what}: the page shows a visible error (${JSON.stringify(box.text.slice(0, 160))})`);
    void r;
  });
}

async function caseErrors() {
  // Corrupt or missing result files: drnsim view exits 2 and leaves a page with the error.
  const cases = [
    ['trajectories.csv', (d) => writeFileSync(join(d, 'trajectories.csv'), 'uav,step,cell_x\n0,0,3\n'), /trajectories\.csv/],
    ['belief_team.pgm', (d) => rmSync(join(d, 'belief_team.pgm')), /belief_team\.pgm/],
    ['scans.npy', (d) => writeFileSync(join(d, 'scans.npy'), 'not an npy file'), /scans\.npy/],
    ['sr.csv', (d) => writeFileSync(join(d, 'sr.csv'), readFileSync(join(d, 'sr.csv'), 'utf8').replace(/\n2,/, '\nx,')), /sr\.csv/],
  ];
  for (const [file, spoil, pattern] of cases) {
    const dir = join(work, 'run_bad');
    rmSync(dir, { recursive: true, force: true });
    cpSync(smallRun, dir, { recursive: true });
    spoil(dir);
    const site = join(work, 'site_bad');
    rmSync(site, { recursive: true, force: true });
    const r = run(drnsim, ['view', dir, '--out', site], null);
    check(r.status === 2 && pattern.test(r.stderr), `bad ${file}: drnsim view exits ${r.status} with "${r.stderr.split('\n').find((l) => /error:/.test(l))}"`);
    await expectPageError(site, pattern, `bad ${file}`);
  }
  // Options naming what does not exist.
  for (const [o, v] of [['--episode', '1'], ['--run', '1']]) {
    const r = run(drnsim, ['view', smallRun, '--out', join(work, 'site_opt'), o, v], null);
    check(r.status === 2 && r.stderr.includes(o) && /only/.test(r.stderr), `${o} ${v}: exit ${r.status}, "${r.stderr.trim().split('\n')[0]}"`);
  }
  // A good site whose data files were lost or damaged afterwards: the page says which.
  const site = join(work, 'site_damaged');
  makeSite(smallRun, site);
  rmSync(join(site, 'data/poses.js'));
  await expectPageError(site, /poses\.js/, 'missing data/poses.js');
  makeSite(smallRun, site);
  const maps = readFileSync(join(site, 'data/maps.js'), 'utf8');
  const i = maps.indexOf('"', maps.indexOf('= "') + 3) - 5;
  writeFileSync(join(site, 'data/maps.js'), maps.slice(0, i) + (maps[i] === 'A' ? 'B' : 'A') + maps.slice(i + 1));
  await expectPageError(site, /maps\.js.*corrupt/, 'corrupt data/maps.js');
}

async function casePerf() {
  const runDir = resolve(opt('run-dir'));
  const limit = Number(opt('limit-ms', '2000'));
  const site = join(work, 'site_perf');
  const t0 = Date.now();
  const r = makeSite(runDir, site);
  console.log(`drnsim view: ${Date.now() - t0} ms: ${r.stdout.trim()}`);
  await withPage(async (page, logs) => {
    const times = [];
    for (let rep = 0; rep < 3; ++rep) {
      const o = await openSite(page, site);
      if (o.error) {
        check(false, `perf page error: ${o.error}\n${logs.join('\n')}`);
        return;
      }
      times.push(o.readyMs);
      const tm = await page.evaluate(() => window.drnsimTimings);
      console.log('  stages (ms after navigation start): ' +
                  Object.entries(tm).map(([k, v]) => `${k} ${v.toFixed(0)}`).join(', '));
      console.log(`time to ready: ${o.readyMs.toFixed(0)} ms after navigation start; from goto(): ` +
                  `navigation starts after ${o.navStartMs.toFixed(0)} ms, ready seen after ${o.wallMs} ms`);
    }
    await page.screenshot({ path: join(work, 'perf.png') });
    await setSlider(page, Math.floor((await page.evaluate(() => window.DRNSIM_MANIFEST.steps)) / 2));
    await page.screenshot({ path: join(work, 'perf_mid.png') });
    const best = Math.min(...times), med = times.sort((a, b) => a - b)[1];
    check(med < limit, `time to ready median ${med.toFixed(0)} ms (best ${best.toFixed(0)} ms) < ${limit} ms`);
  });
}

const cases = { fixture: caseFixture, grid: caseGrid, flight: caseFlight, errors: caseErrors, perf: casePerf };
if (!cases[kase]) {
  console.error(`usage: node page_test.mjs {${Object.keys(cases).join('|')}} --drnsim BIN --work DIR`);
  process.exit(2);
}
mkdirSync(work, { recursive: true });
try {
  await cases[kase]();
} catch (e) {
  check(false, `${kase}: ${e.stack || e}`);
}
console.log(`${passes} passed, ${failures} failed`);
process.exit(failures ? 1 : 0);
