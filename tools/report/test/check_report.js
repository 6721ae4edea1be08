// The e2e test of quad-report (ctest label e2e): meshes a model, writes its
// report, opens it in headless Chromium (Debian's chromium, driven by
// playwright-core) and checks that the page loads with no console error and
// no network request, that the WebGL canvas shows a rendered mesh (many
// distinct colours), that a toggle changes it, and that the stats table is
// what quad-stats prints. Exit 77 (ctest's skip) when the model is absent.
//   node check_report.js --bin DIR --model PATH --work DIR [--size-rel R] [--screenshot PNG]
'use strict';
const { execFileSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { chromium } = require('playwright-core');

const CHROMIUM = '/usr/bin/chromium';
// Headless on a closed network: no sandbox (root, containers), no GPU but
// SwiftShader's software WebGL, and none of the background traffic.
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader'];
const MIN_COLOURS = 200;  // a shaded, sj-coloured mesh has thousands; a blank or flat canvas a handful

function option(name, fallback) {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1] : fallback;
}

function fail(message) {
  console.error(`check_report: ${message}`);
  process.exit(1);
}

// Distinct RGB colours and the share of pixels that differ from the top-left
// one (the background), decoded from the PNG by the page's own 2D canvas.
async function canvasPixels(page, png) {
  return page.evaluate(async (base64) => {
    const image = new Image();
    image.src = `data:image/png;base64,${base64}`;
    await image.decode();
    const canvas = document.createElement('canvas');
    canvas.width = image.width;
    canvas.height = image.height;
    const g = canvas.getContext('2d');
    g.drawImage(image, 0, 0);
    const pixels = g.getImageData(0, 0, image.width, image.height).data;
    const colours = new Set();
    let covered = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      const rgb = (pixels[i] << 16) | (pixels[i + 1] << 8) | pixels[i + 2];
      colours.add(rgb);
      covered += rgb !== ((pixels[0] << 16) | (pixels[1] << 8) | pixels[2]);
    }
    return { colours: colours.size, covered: covered / (pixels.length / 4) };
  }, png.toString('base64'));
}

async function main() {
  const bin = option('--bin'), model = option('--model'), work = option('--work');
  if (!bin || !model || !work) fail('usage: --bin DIR --model PATH --work DIR [--size-rel R] [--screenshot PNG]');
  if (!fs.existsSync(model)) {
    console.log(`skipped: ${model} is absent`);
    process.exit(77);
  }
  if (!fs.existsSync(CHROMIUM)) fail(`${CHROMIUM} not found: install Debian's chromium (scripts/setup does)`);
  fs.mkdirSync(work, { recursive: true });
  const mesh = path.join(work, `${path.parse(model).name}.obj`), report = path.join(work, 'report.html');
  fs.rmSync(report, { force: true });
  let started = Date.now();
  execFileSync(path.join(bin, 'quadmesh'), [model, '-o', mesh, '-q', '--size-rel', option('--size-rel', '0.01')]);
  execFileSync(path.join(bin, 'quad-report'), [mesh, '--ref', model, '-o', report, '-q']);
  const table = execFileSync(path.join(bin, 'quad-stats'), [mesh, '--ref', model, '-q'], { encoding: 'utf8' });
  console.log(`meshed and reported in ${(Date.now() - started) / 1000} s: ${fs.statSync(report).size} bytes`);

  started = Date.now();
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'lq-report-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: 1280, height: 800 },
  });
  const problems = [];
  try {
    const page = context.pages()[0] ?? await context.newPage();
    page.on('console', (message) => message.type() === 'error' && problems.push(`console error: ${message.text()}`));
    page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
    const pageUrl = `file://${path.resolve(report)}`;
    page.on('request', (request) => {
      const url = request.url();
      if (url !== pageUrl && !/^(data|blob):/.test(url)) problems.push(`request to ${url}: the page must be self-contained`);
    });
    await page.goto(pageUrl);
    await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 });
    const webgl = await page.evaluate(() => {
      const gl = document.querySelector('#lq-view canvas').getContext('webgl2');
      return gl ? gl.getParameter(gl.VERSION) : null;
    });
    if (!webgl) problems.push('no WebGL context on the canvas');

    const canvas = page.locator('#lq-view canvas');
    const shot = await canvas.screenshot();
    const pixels = await canvasPixels(page, shot);
    console.log(`${webgl}: ${pixels.colours} colours, ${(100 * pixels.covered).toFixed(1)}% covered`);
    if (pixels.colours < MIN_COLOURS) problems.push(`the canvas shows ${pixels.colours} colours: blank, not rendered`);
    if (pixels.covered < 0.05) problems.push(`the mesh covers ${(100 * pixels.covered).toFixed(1)}% of the canvas`);

    await page.locator('input[data-layer="edges"]').uncheck();
    if (Buffer.compare(shot, await canvas.screenshot()) === 0) problems.push('hiding the edges changed nothing');

    // Hiding every surface leaves the curves and little else.
    await page.locator('details.lq-surfaces summary').click();
    await page.locator('button[data-surfaces="none"]').click();
    const bare = await canvasPixels(page, await canvas.screenshot());
    if (!(bare.covered < pixels.covered / 2)) problems.push(`hiding every surface left ${(100 * bare.covered).toFixed(1)}% covered`);
    await page.locator('button[data-surfaces="all"]').click();
    await page.locator('details.lq-surfaces summary').click();

    const shown = await page.locator('pre.lq-table').textContent();
    if (shown !== table) problems.push('the stats table differs from quad-stats\'s');
    const screenshot = option('--screenshot');
    if (screenshot) {
      await page.locator('input[data-layer="edges"]').check();
      await page.screenshot({ path: screenshot });
    }
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(`checked in Chromium in ${(Date.now() - started) / 1000} s`);
  if (problems.length) fail(problems.join('\n'));
}

main().catch((error) => fail(error.stack || String(error)));
