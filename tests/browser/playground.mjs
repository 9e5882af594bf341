// The playground (`gridlore serve`) in a real browser: headless Chromium, driven by
// playwright-core, loads the page, waits for the first solve of the default map, edits the
// rules into an error and back, solves, compares the derived picture with what
// `gridlore solve` writes and a cell's explanation with `gridlore explain --cell`, uploads a
// broken map and checks the server still answers.
//
//   node tests/browser/playground.mjs [PATH/TO/gridlore]
//
// The binary defaults to $GRIDLORE_BIN, else $CARGO_TARGET_DIR/release/gridlore, else
// target/release/gridlore. Chromium is $CHROMIUM or /usr/bin/chromium (Debian's package).
// UPDATE_SCREENSHOT=1 writes docs/playground.png (the README's picture).
import { chromium } from 'playwright-core';
import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createInterface } from 'node:readline';
import assert from 'node:assert/strict';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const bin = resolve(process.argv[2] || process.env.GRIDLORE_BIN ||
  join(process.env.CARGO_TARGET_DIR || join(root, 'target'), 'release', 'gridlore'));
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
// Generous: the machine may be busy with other builds.
const WAIT = Number(process.env.WAIT || 60_000);
const started = Date.now();
const scratch = mkdtempSync(join(tmpdir(), 'gridlore-playground-'));
let server, context, passed = 0, failed = 0;

// The whole test ends within three minutes, whatever hangs.
const deadline = setTimeout(() => finish(new Error('the test took more than 170 s')), 170_000);

function gridlore(...args) {
  return execFileSync(bin, args, { cwd: root, encoding: 'utf8', maxBuffer: 64 << 20, stdio: ['ignore', 'pipe', 'pipe'] });
}

async function step(name, work) {
  const t = Date.now();
  try {
    await work();
    passed++;
    console.log(`ok   ${name} (${((Date.now() - t) / 1000).toFixed(1)} s)`);
  } catch (e) {
    failed++;
    console.log(`FAIL ${name}`);
    throw e;
  }
}

function startServer() {
  return new Promise((resolveUrl, reject) => {
    server = spawn(bin, ['serve', '--port', '0'], { cwd: root, stdio: ['ignore', 'pipe', 'inherit'] });
    server.on('error', reject);
    server.on('exit', (code) => reject(new Error(`gridlore serve exited (${code}) before printing its URL`)));
    const lines = createInterface({ input: server.stdout });
    lines.once('line', (line) => {
      const m = /^gridlore playground on (http:\/\/127\.0\.0\.1:\d+\/)$/.exec(line);
      if (m) resolveUrl(m[1]); else reject(new Error(`unexpected first line: ${line}`));
    });
  });
}

// The state of every cell of a text map as the paper's colours, top row first (as a picture is).
function colours(mapText) {
  const rgb = { '.': [255, 255, 255], '#': [0, 0, 0], '?': [128, 128, 128], '!': [255, 0, 0] };
  const rows = mapText.split('\n').filter((l) => l.length > 0 && !l.startsWith(';'));
  return { width: rows[0].length, height: rows.length, rows, rgb };
}

async function main() {
  const url = await startServer();
  console.log(`server: ${url}`);
  context = await chromium.launchPersistentContext(join(scratch, 'profile'), {
    executablePath: chromiumPath,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    viewport: { width: 1600, height: 1000 },
  });
  const page = context.pages()[0] || await context.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });
  page.setDefaultTimeout(WAIT);

  let firstSolve;
  await step('the page loads and solves the default map', async () => {
    await page.goto(url);
    await page.waitForSelector('body[data-state="solved"]');
    await page.waitForSelector('#derived[data-solve]');
    firstSolve = Number(await page.getAttribute('#derived', 'data-solve'));
    assert.equal(await page.inputValue('#map'), 'office.map');
    assert.equal(await page.inputValue('#rules'), gridlore('rules'));
    assert.equal(await page.locator('#per-rule tbody tr').count(), 4);
  });

  const good = await page.inputValue('#rules');
  const bad = good.replace('lines(wall_len)', 'lines(wall_lenn)');
  assert.notEqual(bad, good);
  const badLine = bad.split('\n').findIndex((l) => l.includes('wall_lenn')) + 1;

  await step('an unknown name in the rules shows its diagnostic, line marked', async () => {
    await page.fill('#rules', bad);
    const item = page.locator('#diagnostics li');
    await item.first().waitFor();
    const badFile = join(scratch, 'bad.rules');
    writeFileSync(badFile, bad);
    let report;
    try { gridlore('check', '--format', 'json', badFile); } catch (e) { report = JSON.parse(e.stdout); }
    assert.ok(report && report.errors === 1, 'gridlore check finds the error');
    const [d] = report.diagnostics;
    assert.equal(d.line, badLine);
    assert.equal(await item.count(), 1);
    assert.equal(await item.locator('.code').textContent(), d.code);
    assert.equal(await item.locator('.message').textContent(), d.message);
    assert.equal(await item.locator('.where').textContent(), `line ${d.line}:${d.column}`);
    assert.match(d.code, /unknown_name/);
    assert.equal(await page.getAttribute(`#gutter span:nth-child(${badLine})`, 'class'), 'err');
    assert.equal(await page.textContent('#check-state'), '1 error');
    assert.ok(await page.isDisabled('#solve'), 'no solve with errors');
  });

  await step('fixing it clears the diagnostics', async () => {
    await page.fill('#rules', good);
    await page.waitForSelector('#check-state.ok');
    assert.equal(await page.locator('#diagnostics li').count(), 0);
    assert.equal(await page.locator('#gutter span.err').count(), 0);
    assert.ok(await page.isEnabled('#solve'));
  });

  const rulesFile = join(scratch, 'page.rules');
  writeFileSync(rulesFile, good);
  const derivedMap = join(scratch, 'derived.map');
  const derivedPng = join(scratch, 'derived.png');
  gridlore('solve', 'examples/office.map', '--rules', rulesFile, '-o', derivedMap);
  gridlore('solve', 'examples/office.map', '--rules', rulesFile, '-o', derivedPng);

  await step('Solve shows the derived map that gridlore solve writes', async () => {
    await page.click('#solve');
    await page.waitForFunction((n) => Number(document.querySelector('#derived').dataset.solve) > n, firstSolve);
    // The bytes the page shows are those of `gridlore solve -o derived.png`.
    const src = await page.getAttribute('#derived', 'src');
    const served = Buffer.from(await (await page.request.get(new URL(src, url).href)).body());
    assert.ok(served.equals(readFileSync(derivedPng)), 'the derived PNG differs from gridlore solve -o X.png');
    // And the picture as drawn has every cell's state of `gridlore solve -o derived.map`.
    const m = colours(readFileSync(derivedMap, 'utf8'));
    const pixels = await page.evaluate(() => {
      const img = document.querySelector('#derived');
      const canvas = document.createElement('canvas');
      canvas.width = img.naturalWidth;
      canvas.height = img.naturalHeight;
      const g = canvas.getContext('2d');
      g.drawImage(img, 0, 0);
      return { w: canvas.width, h: canvas.height, data: Array.from(g.getImageData(0, 0, canvas.width, canvas.height).data) };
    });
    assert.deepEqual([pixels.w, pixels.h], [m.width, m.height]);
    let wrong = 0;
    for (let y = 0; y < m.height; y++) {
      for (let x = 0; x < m.width; x++) {
        const want = m.rgb[m.rows[y][x]];
        const i = 4 * (y * m.width + x);
        if (pixels.data[i] !== want[0] || pixels.data[i + 1] !== want[1] || pixels.data[i + 2] !== want[2]) wrong++;
      }
    }
    assert.equal(wrong, 0, `${wrong} cells of the derived picture differ from gridlore solve's map`);
    const rows = await page.locator('#per-rule tbody tr td:first-child').allTextContents();
    assert.deepEqual(rows, ['default', 'empty', 'wall', 'unexplored']);
  });

  await step('hovering a changed cell shows the text of gridlore explain --cell', async () => {
    // A cell the rules changed: the one nearest the middle of the map (the first in the text
    // map's order among equals), where the screenshot shows it well.
    const fused = colours(readFileSync(join(root, 'examples/office.map'), 'utf8'));
    const derived = colours(readFileSync(derivedMap, 'utf8'));
    let cell = null, best = Infinity;
    for (let row = 0; row < fused.height; row++) {
      for (let x = 0; x < fused.width; x++) {
        const d = Math.abs(x - fused.width / 2) + Math.abs(row - fused.height / 2);
        if (fused.rows[row][x] !== derived.rows[row][x] && d < best) {
          best = d;
          cell = [x, fused.height - 1 - row];
        }
      }
    }
    assert.ok(cell, 'the rules changed a cell');
    const [x, y] = cell;
    const box = await page.locator('#derived').boundingBox();
    const cw = box.width / fused.width, ch = box.height / fused.height;
    assert.ok(cw >= 1 && ch >= 1, `the picture is drawn at ${cw} pixels per cell`);
    // Chromium gives mouse events whole-pixel positions: aim at the first whole pixel inside the
    // cell. (0,0) is the bottom-left cell, so the cell is on row h−1−y from the top.
    const px = Math.ceil(box.x + x * cw + 0.01), py = Math.ceil(box.y + (fused.height - 1 - y) * ch + 0.01);
    assert.ok(px < box.x + (x + 1) * cw && py < box.y + (fused.height - y) * ch);
    await page.mouse.move(px, py);
    await page.waitForSelector(`#explanation[data-cell="${x},${y}"]`);
    const shown = await page.textContent('#explanation');
    const expected = gridlore('explain', 'examples/office.map', '--rules', rulesFile, '--cell', `${x},${y}`);
    assert.equal(shown, expected);
    assert.match(shown, new RegExp(`^cell \\(${x},${y}\\): fused \\w+, derived \\w+`));
    console.log(`     ${shown.split("\n")[0]}`);
    if (process.env.UPDATE_SCREENSHOT === '1') {
      // The editor from its first line, as a reader opens it.
      await page.evaluate(() => { const a = document.querySelector('#rules'); a.setSelectionRange(0, 0); a.scrollTop = 0; a.dispatchEvent(new Event('scroll')); });
      await page.screenshot({ path: join(root, 'docs', 'playground.png') });
      console.log('     wrote docs/playground.png');
    }
  });

  await step('a broken map upload shows an error, and the server goes on', async () => {
    await page.setInputFiles('#upload', { name: 'broken.png', mimeType: 'image/png', buffer: Buffer.from('not a picture') });
    await page.waitForSelector('#error:not([hidden])');
    const message = await page.textContent('#error');
    assert.match(message, /broken\.png/);
    assert.match(message, /PNG/);
    assert.equal(await page.getAttribute('body', 'data-state'), 'error');
    const before = Number(await page.getAttribute('#derived', 'data-solve') || 0);
    await page.selectOption('#map', 'chairs.map');
    await page.waitForFunction((n) => Number(document.querySelector('#derived').dataset.solve) > n, before);
    assert.equal(await page.isHidden('#error'), true);
    assert.match(await page.textContent('#map-info'), /^14 × 9 cells/);
    assert.equal(await page.inputValue('#rules-example'), '1', 'chairs.map comes with the furniture rules');
  });

  assert.deepEqual(pageErrors.filter((e) => !/status of 4\d\d/.test(e)), [], 'errors in the page');
}

async function finish(error) {
  clearTimeout(deadline);
  try { if (context) await context.close(); } catch { /* already gone */ }
  if (server) { server.removeAllListeners('exit'); server.kill(); }
  rmSync(scratch, { recursive: true, force: true });
  if (error) {
    console.error(error);
    if (failed === 0) failed = 1;
  }
  console.log(`playground in ${((Date.now() - started) / 1000).toFixed(1)} s`);
  console.log(`browser: ${passed} passed, ${failed} failed`);
  process.exit(failed === 0 ? 0 : 1);
}

main().then(() => finish(), finish);
