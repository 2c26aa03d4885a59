// Loads the cosmik-viz page in headless chromium (puppeteer-core, Debian's browser) and checks it
// drew what it received. Writes OUT/screenshot.png and OUT/result.json; exits 1 when the page
// stays blank, throws a JavaScript error or misses what --expect asks for, 2 on bad arguments.
//   node viewer_check.cjs --url http://127.0.0.1:8765/ --out DIR [--expect robot,human,plan[,rollouts]]
//        [--min-frames 20] [--timeout-s 30] [--chromium /usr/bin/chromium] [--seek-s S] [--viewport 1400x800]
// --seek-s (a viewer playing a log): pauses, moves the time slider to S and waits for frames from there.
// CommonJS so that NODE_PATH finds the build tree's node_modules.
'use strict';
const fs = require('fs');
const path = require('path');
const os = require('os');
const puppeteer = require('puppeteer-core');

// The page's counter each --expect item must find above 0.
const kDrawnKey = { robot: 'robot_capsules_drawn', human: 'human_capsules_drawn', plan: 'plan_points_drawn', rollouts: 'rollouts_drawn' };

function parseArgs(argv) {
  const args = { url: '', out: '', expect: ['robot', 'human', 'plan'], minFrames: 20, timeoutS: 30, chromium: '/usr/bin/chromium', seekS: null, viewport: '1400x800' };
  const known = { '--url': 'url', '--out': 'out', '--expect': 'expect', '--min-frames': 'minFrames', '--timeout-s': 'timeoutS', '--chromium': 'chromium', '--seek-s': 'seekS', '--viewport': 'viewport' };
  for (let i = 0; i < argv.length; i += 2) {
    const key = known[argv[i]];
    if (!key || argv[i + 1] === undefined) throw new Error(`${argv[i]}: unknown option or missing value (options: ${Object.keys(known).join(' ')})`);
    args[key] = argv[i + 1];
  }
  if (!args.url) throw new Error('--url: required');
  if (!args.out) throw new Error('--out: required');
  args.expect = typeof args.expect === 'string' ? args.expect.split(',').filter(Boolean) : args.expect;
  for (const e of args.expect) if (!(e in kDrawnKey)) throw new Error(`--expect: '${e}' is not robot, human, plan or rollouts`);
  args.minFrames = Number(args.minFrames);
  args.timeoutS = Number(args.timeoutS);
  if (!(args.minFrames >= 1)) throw new Error('--min-frames: must be a number >= 1');
  if (!(args.timeoutS > 0)) throw new Error('--timeout-s: must be a number > 0');
  const size = /^(\d+)x(\d+)$/.exec(args.viewport);
  if (!size || Number(size[1]) < 320 || Number(size[2]) < 240) throw new Error(`--viewport: '${args.viewport}': expected WIDTHxHEIGHT, at least 320x240`);
  args.viewport = { width: Number(size[1]), height: Number(size[2]) };
  if (args.seekS !== null) {
    args.seekS = Number(args.seekS);
    if (!(args.seekS >= 0)) throw new Error('--seek-s: must be a number >= 0');
  }
  if (!fs.existsSync(args.chromium)) throw new Error(`--chromium: ${args.chromium} does not exist (apt-get install chromium)`);
  return args;
}

// What the page says it received and drew, read from window.cosmikViz.
async function snapshot(page, withCanvas) {
  return page.evaluate((canvas) => {
    const v = window.cosmikViz;
    if (!v) return null;
    const s = v.state;
    return {
      frames_received: s.frames_received, robot_frames: s.robot_frames, plan_frames: s.plan_frames, human_frames: s.human_frames,
      robot_capsules_drawn: s.robot_capsules_drawn, human_capsules_drawn: s.human_capsules_drawn,
      plan_points_drawn: s.plan_points_drawn, scene_objects_drawn: s.scene_objects_drawn,
      rollout_frames: s.rollout_frames, rollouts_drawn: s.rollouts_drawn,
      frames_drawn: s.frames_drawn, page_errors_in_page: s.page_errors, scene_counts: v.sceneCounts(),
      canvas: canvas ? v.canvasStats() : null,
    };
  }, withCanvas);
}

function drawnEnough(snap, args) {
  if (!snap || snap.frames_received < args.minFrames) return false;
  return args.expect.every((e) => snap[kDrawnKey[e]] > 0);
}

const kSeekBudgetMs = 10000;

// Pauses the log and seeks it as the slider would; the log position the page then shows.
async function seekLog(page, seekS, deadline) {
  await page.evaluate((s) => { window.cosmikViz.request({ play: false }); window.cosmikViz.request({ seek_s: s }); }, seekS);
  let position = null;
  while (Date.now() < deadline) {
    position = await page.evaluate(() => {
      const f = window.cosmikViz.state.last_frame;
      return f && f.source.log ? f.source.log.position_s : null;
    });
    if (position !== null && Math.abs(position - seekS) < 0.05) break;
    await new Promise((r) => setTimeout(r, 100));
  }
  return { requested_s: seekS, position_s: position };
}

async function main() {
  let args;
  try {
    args = parseArgs(process.argv.slice(2));
  } catch (e) {
    console.error(`viewer_check: ${e.message}`);
    process.exit(2);
  }
  fs.mkdirSync(args.out, { recursive: true });
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'cosmik-viewer-check-'));
  const errors = [];
  const started = Date.now();
  // SwiftShader: WebGL without a GPU (CI, a headless robot PC). --no-sandbox: chromium's sandbox
  // refuses to run as root, which the tests are.
  const browser = await puppeteer.launch({
    executablePath: args.chromium,
    headless: true,
    userDataDir: profile,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
      '--disable-dev-shm-usage', '--no-first-run', `--window-size=${args.viewport.width},${args.viewport.height}`],
  });
  let snap = null;
  let seek = null;
  try {
    const page = await browser.newPage();
    await page.setViewport(args.viewport);
    page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
    page.on('console', (m) => { if (m.type() === 'error') errors.push(`console.error: ${m.text()}`); });
    page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} ${r.failure() ? r.failure().errorText : ''}`));
    await page.goto(args.url, { waitUntil: 'load', timeout: args.timeoutS * 1000 });
    const deadline = started + args.timeoutS * 1000;
    while (Date.now() < deadline) {
      snap = await snapshot(page, false);
      if (drawnEnough(snap, args)) break;
      await new Promise((r) => setTimeout(r, 250));
    }
    if (args.seekS !== null) seek = await seekLog(page, args.seekS, Date.now() + kSeekBudgetMs);
    snap = await snapshot(page, true);
    await page.screenshot({ path: path.join(args.out, 'screenshot.png') });
  } finally {
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }

  const failures = [];
  if (!snap) failures.push('the page never set window.cosmikViz (its script did not run)');
  const result = {
    url: args.url,
    elapsed_s: (Date.now() - started) / 1000,
    frames_received: snap ? snap.frames_received : 0,
    frames_drawn: snap ? snap.frames_drawn : 0,
    robot_capsules_drawn: snap ? snap.robot_capsules_drawn : 0,
    human_capsules_drawn: snap ? snap.human_capsules_drawn : 0,
    plan_points_drawn: snap ? snap.plan_points_drawn : 0,
    rollouts_drawn: snap ? snap.rollouts_drawn : 0,
    scene_objects_drawn: snap ? snap.scene_objects_drawn : 0,
    page_errors: errors.concat(snap ? snap.page_errors_in_page : []),
    frames_with: snap ? { robot: snap.robot_frames, human: snap.human_frames, plan: snap.plan_frames, rollouts: snap.rollout_frames } : {},
    scene_counts: snap ? snap.scene_counts : {},
    canvas: snap ? snap.canvas : {},
    seek,
  };
  if (snap) {
    if (snap.frames_received < args.minFrames) failures.push(`${snap.frames_received} frames received, fewer than --min-frames ${args.minFrames}`);
    for (const e of args.expect) {
      const key = kDrawnKey[e];
      if (!(result[key] > 0)) failures.push(`nothing drawn for ${e} (${key} = ${result[key]})`);
    }
    if (!(snap.canvas.lit_fraction >= 0.02 && snap.canvas.distinct_colors >= 8))
      failures.push(`blank canvas: ${(100 * snap.canvas.lit_fraction).toFixed(1)} % lit, ${snap.canvas.distinct_colors} colours`);
  }
  if (seek && !(seek.position_s !== null && Math.abs(seek.position_s - seek.requested_s) < 0.05))
    failures.push(`seek to ${seek.requested_s} s: the page shows ${seek.position_s} s`);
  if (result.page_errors.length > 0) failures.push(`${result.page_errors.length} JavaScript error(s): ${result.page_errors[0]}`);
  result.failures = failures;
  result.ok = failures.length === 0;
  fs.writeFileSync(path.join(args.out, 'result.json'), JSON.stringify(result, null, 2) + '\n');
  console.log(`viewer_check: ${result.ok ? 'ok' : 'FAILED'}: ${result.frames_received} frames, robot ${result.robot_capsules_drawn}, ` +
    `human ${result.human_capsules_drawn}, plan points ${result.plan_points_drawn}, rollouts ${result.rollouts_drawn}, scene ${result.scene_objects_drawn}, ` +
    `canvas ${(100 * (result.canvas.lit_fraction || 0)).toFixed(1)} % lit / ${result.canvas.distinct_colors} colours, ` +
    `${result.page_errors.length} page errors (${args.out}/result.json)`);
  for (const f of failures) console.log(`viewer_check: ${f}`);
  process.exit(result.ok ? 0 : 1);
}

main().catch((e) => {
  console.error(`viewer_check: ${e.stack || e}`);
  process.exit(1);
});
