// End to end: the built viewer (web/dist) in Debian's headless Chromium against a real
// `graspga serve` (test/serve_fixture.py) over a database of real graspga-offline runs, with
// client/python/tests/fake_plan.py as the plan command. Fails on any console error; waits for
// the page's data-rendered signal; checks the data contract (window.__graspga against the API,
// the start form against GET /api/schema) and the pixels; screenshots go to
// $GRASPGA_WEB_ARTIFACTS (default web/test-artifacts/).
//
//   GRASPGA_PYTHONPATH=build/python node --test test/e2e.test.mjs     (from web/, after npm run build)

import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { randomUUID } from 'node:crypto';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, join, resolve } from 'node:path';
import { createInterface } from 'node:readline';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { countPixels, decodePng } from './png.js';
import * as T from '../src/transforms.js';

const WEB = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const REPO = resolve(WEB, '..');
const DIST = join(WEB, 'dist');
const ARTIFACTS = resolve(process.env.GRASPGA_WEB_ARTIFACTS ?? join(WEB, 'test-artifacts'));
const PYTHON = process.env.GRASPGA_PYTHON ?? '/usr/bin/python3';
const PYTHONPATH = process.env.GRASPGA_PYTHONPATH ?? join(REPO, 'build', 'python');
const CHROMIUM = process.env.GRASPGA_CHROMIUM ?? '/usr/bin/chromium';
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const BACKGROUND = [0x1b, 0x1d, 0x21];
const VIEWPORT = { width: 1440, height: 900 };
const STEP_MS = 15000; // any single wait
/** A real mesh to upload: Debian's assimp-testmodels' Wuson (2117 vertices, 3732 faces), else
 * the repository's fuzz-corpus cube. */
const MESH = process.env.GRASPGA_TEST_MESH ?? [
  '/usr/share/assimp/models/OBJ/WusonOBJ.obj',
  join(REPO, 'fuzz', 'corpus', 'mesh_file_fuzzer', 'cube.obj'),
].find((path) => existsSync(path));
/** The one server fake_plan.py's `ping --json` and `monitor --json` report. */
const FAKE_SERVER_ID = '01020304-0506-0708-090a-0b0c00000000';

const scratch = mkdtempSync(join(tmpdir(), 'graspga-web-e2e-'));
const children = new Set();
const contexts = new Set();

function pythonEnv(extra = {}) {
  const path = [PYTHONPATH, process.env.PYTHONPATH].filter(Boolean).join(':');
  // GRASPGA_PYTHON_ENV: "NAME=VALUE;..." for the Python children only (a sanitizer build's
  // LD_PRELOAD, which the browser must not get).
  const sanitizer = Object.fromEntries((process.env.GRASPGA_PYTHON_ENV ?? '').split(';')
    .filter((entry) => entry.includes('=')).map((entry) => [entry.slice(0, entry.indexOf('=')),
      entry.slice(entry.indexOf('=') + 1)]));
  return { ...process.env, ...sanitizer, PYTHONPATH: path, ...extra };
}

/** Starts test/serve_fixture.py; resolves to {url, db, runs, stop} once it serves. */
async function startServer(name, { empty = false, env = {} } = {}) {
  const db = join(scratch, `${name}.sqlite`);
  const child = spawn(PYTHON, [join(WEB, 'test', 'serve_fixture.py'), '--db', db, '--web-root', DIST,
    ...(empty ? ['--empty'] : [])], { env: pythonEnv(env), stdio: ['pipe', 'pipe', 'pipe'] });
  children.add(child);
  let stderr = '';
  child.stderr.on('data', (data) => { stderr += data; });
  const line = await new Promise((resolveLine, reject) => {
    const timer = setTimeout(() => reject(new Error(`serve_fixture did not start:\n${stderr}`)), 60000);
    createInterface({ input: child.stdout }).once('line', (text) => {
      clearTimeout(timer);
      resolveLine(text);
    });
    child.once('exit', (code) => reject(new Error(`serve_fixture exited (${code}):\n${stderr}`)));
  });
  const info = JSON.parse(line);
  return { ...info, stderr: () => stderr, stop: () => stopChild(child) };
}

/** Ends a child we started: stdin closed (the fixture's signal), SIGTERM, SIGKILL at last. */
async function stopChild(child) {
  if (child.exitCode === null && child.signalCode === null) {
    const exited = new Promise((done) => child.once('exit', done));
    child.stdin?.end();
    const term = setTimeout(() => child.kill('SIGTERM'), 5000);
    const kill = setTimeout(() => child.kill('SIGKILL'), 10000);
    await exited;
    clearTimeout(term);
    clearTimeout(kill);
  }
  children.delete(child);
}

/** A browser with a fresh profile and a page that records console errors and page errors. */
async function openBrowser(name, extraArgs = []) {
  const context = await chromium.launchPersistentContext(join(scratch, `profile-${name}`), {
    executablePath: CHROMIUM, headless: true, args: [...CHROMIUM_ARGS, ...extraArgs], viewport: VIEWPORT,
  });
  contexts.add(context);
  const page = context.pages()[0] ?? await context.newPage();
  const errors = [];
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(`console: ${message.text()} @ ${message.location().url}`);
  });
  page.on('pageerror', (error) => errors.push(`pageerror: ${error.message}`));
  return { context, page, errors };
}

async function screenshot(page, name, locator) {
  const path = join(ARTIFACTS, `${name}.png`);
  const png = await (locator ? page.locator(locator).screenshot({ path }) : page.screenshot({ path }));
  return decodePng(png);
}

const state = (page) => page.evaluate(() => ({ ...window.__graspga }));
const waitState = (page, predicate, arg) => page.waitForFunction(predicate, arg, { timeout: STEP_MS });
const getJson = async (server, path) => (await fetch(new URL(path, server.url))).json();
const formReady = (page) => waitState(page, () => window.__graspga.formFields !== null);
/** The start form's parameter controls (everything but its buttons), as plain data. */
const formControls = (page) => page.$eval('#start-form', (form) => [...form.elements]
  .filter((node) => node.tagName !== 'BUTTON' && node.tagName !== 'FIELDSET')
  .map((node) => ({ name: node.name, tag: node.tagName, type: node.type, value: node.value,
    step: node.step ?? '', disabled: node.disabled, placeholder: node.placeholder ?? '',
    maxLength: node.maxLength ?? -1,
    options: node.tagName === 'SELECT' ? [...node.options].map((option) => option.value) : null })));

let main;
let browser;

before(async () => {
  assert.ok(existsSync(join(DIST, 'index.html')), `${DIST} is not built: run npm run build in web/`);
  mkdirSync(ARTIFACTS, { recursive: true });
  main = await startServer('main', { env: { FAKE_PLAN_DELAY: '0.15' } });
  browser = await openBrowser('main');
  await browser.page.goto(main.url);
  await browser.page.waitForSelector('#run-list tbody tr', { timeout: STEP_MS });
});

after(async () => {
  for (const context of contexts) await context.close().catch(() => {});
  await Promise.all([...children].map(stopChild));
  rmSync(scratch, { recursive: true, force: true });
});

test('the page loads without console errors and lists the recorded runs', async () => {
  const { page, errors } = browser;
  const rows = await page.locator('#run-list tbody tr').allTextContents();
  assert.equal(rows.length, 4);
  assert.match(rows.find((r) => r.startsWith(String(main.runs['duck-random']))), /duck\s*random\s*succeeded/);
  assert.equal((await state(page)).runCount, 4);
  assert.equal(await page.locator('#empty-hint').isHidden(), true);
  await waitState(page, () => window.__graspga.serverAvailable === true);
  await waitState(page, () => window.__graspga.servers === 1);
  const server = await page.locator('#server-list tbody tr').allTextContents();
  assert.equal(server.length, 1);
  assert.match(server[0], /^[0-9a-f]{8}-[0-9a-f]{4}/);
  await formReady(page);
  assert.equal(await page.locator('#start-button').isEnabled(), true);
  await screenshot(page, '01-loaded');
  assert.deepEqual(errors, []);
});

test("the API still answers with the fields of transforms.test.js's fixture", async () => {
  const fixture = JSON.parse(readFileSync(join(WEB, 'test', 'fixtures', 'api-duck-ga.json')));
  const id = main.runs['duck-ga'];
  const [rows, record, points] = await Promise.all([getJson(main, '/api/runs'),
    getJson(main, `/api/runs/${id}`), getJson(main, `/api/runs/${id}/points`)]);
  const keys = (object) => Object.keys(object).sort();
  const hint = 'recapture with test/fixtures/capture.py';
  assert.deepEqual(keys(rows[0]), keys(fixture.run_row), hint);
  assert.deepEqual(keys(points), keys(fixture.points), hint);
  for (const part of [null, 'object', 'contact_model', 'search', 'hand', 'frame']) {
    assert.deepEqual(keys(part ? record[part] : record), keys(part ? fixture.record[part] : fixture.record), hint);
  }
  assert.deepEqual(keys(record.generations[0]), keys(fixture.record.generations[0]), hint);
  assert.deepEqual(keys(record.grasps[0]), keys(fixture.record.grasps[0]), hint);
  assert.deepEqual(keys(record.grasps[0].pose), keys(fixture.record.grasps[0].pose), hint);

  // The issue #20 endpoints: the keys of fixtures/api-{objects,surface,domain}.json (written from
  // the API contract; the uploaded entries' and goals' keys are checked where there are some).
  const fixtureOf = (name) => JSON.parse(readFileSync(join(WEB, 'test', 'fixtures', `api-${name}.json`)));
  const newHint = 'update test/fixtures/api-*.json and transforms.js';
  const objects = await getJson(main, '/api/objects');
  assert.deepEqual(keys(objects), keys(fixtureOf('objects')), newHint);
  assert.deepEqual(objects.extensions, fixtureOf('objects').extensions, newHint);
  const surface = await getJson(main, `/api/runs/${id}/surface`);
  assert.deepEqual(keys(surface), keys(fixtureOf('surface')), newHint);
  assert.equal(surface.kind, 'mesh');
  const domain = await getJson(main, '/api/domain');
  assert.deepEqual(keys(domain), keys(fixtureOf('domain')), newHint);

  // GET /api/schema: the same keys as fixtures/api-schema.json (its fields may differ: the form
  // follows them), and only field types the form draws as selects, number and text inputs.
  const schemaFixture = JSON.parse(readFileSync(join(WEB, 'test', 'fixtures', 'api-schema.json')));
  const schema = await getJson(main, '/api/schema');
  const schemaHint = 'update test/fixtures/api-schema.json and transforms.js';
  assert.deepEqual(keys(schema), keys(schemaFixture), schemaHint);
  assert.ok(schema.objects.includes('duck') && schema.objects.includes('torus'), `objects: ${schema.objects}`);
  for (const field of schema.fields) {
    assert.deepEqual(keys(field), keys(schemaFixture.fields[0]), `${field.name}: ${schemaHint}`);
    assert.ok(['integer', 'real', 'choice', 'text', 'tuples'].includes(field.type),
      `${field.name}: type ${field.type} would be an unchecked text input (${schemaHint})`);
  }
});

test('the start form has one control per /api/schema field, and no other', async () => {
  const { page, errors } = browser;
  const schema = await getJson(main, '/api/schema');
  await formReady(page);
  const controls = await formControls(page);
  const named = new Map(controls.map((control) => [control.name, control]));
  assert.equal(named.size, controls.length, `controls share a name: ${controls.map((c) => c.name)}`);
  assert.ok(named.has('object'), 'no start-form control for object');
  assert.equal(named.get('object').tag, 'SELECT');
  const objects = await getJson(main, '/api/objects');
  assert.deepEqual(named.get('object').options, [...schema.objects, ...objects.uploaded.map((entry) => entry.object)],
    'object: options are /api/schema objects, then the uploaded ones');
  for (const field of schema.fields) {
    const control = named.get(field.name);
    assert.ok(control, `no start-form control for schema field ${field.name}`);
    if (field.type === 'choice') {
      assert.equal(control.tag, 'SELECT', `${field.name}: not a select`);
      assert.deepEqual(control.options, field.choices, `${field.name}: options are not its choices`);
      assert.equal(control.value, field.default, `${field.name}: not its default`);
    } else if (field.type === 'text') {
      assert.equal(control.type, 'text', `${field.name}: not a text input`);
      assert.equal(control.value, field.default, `${field.name}: not its default`);
      assert.equal(control.maxLength, field.max_items, `${field.name}: maxLength`);
    } else if (field.type === 'tuples') {
      assert.equal(control.type, 'text', `${field.name}: not a text input`);
      assert.equal(control.value, '', `${field.name}: its default is no tuple`);
      assert.ok(control.placeholder.startsWith(field.syntax), `${field.name}: placeholder ${control.placeholder}`);
    } else {
      assert.equal(control.type, 'number', `${field.name}: not a number input`);
      assert.equal(control.step, field.type === 'integer' ? '1' : 'any', `${field.name}: step`);
      assert.equal(Number(control.value), field.default, `${field.name}: not its default`);
    }
  }
  const expected = ['object', ...schema.fields.map((field) => field.name)];
  const extra = controls.map((control) => control.name || '(unnamed)').filter((name) => !expected.includes(name));
  assert.deepEqual(extra, [], `start-form controls that are not /api/schema fields: ${extra.join(', ')}`);
  assert.deepEqual((await state(page)).formFields, expected);
  await screenshot(page, '01-start-form', '#start-panel');
  assert.deepEqual(errors, []);
});

test('selecting a run renders its cloud and the four contacts of its best grasp', async () => {
  const { page, errors } = browser;
  const id = main.runs['duck-ga'];
  const record = await getJson(main, `/api/runs/${id}`);
  await page.click(`#run-list tr[data-run-id="${id}"]`);
  await page.waitForSelector(`#view[data-rendered="${id}"]`, { timeout: STEP_MS });
  const shown = await state(page);
  assert.equal(shown.runId, id);
  assert.equal(shown.rendered, true);
  assert.equal(shown.pointCount, 300);
  assert.equal(shown.contactCount, 4);
  assert.deepEqual(shown.grasp.indices, record.grasps[0].indices);
  assert.equal(shown.grasp.epsilon, record.grasps[0].epsilon);
  assert.equal(new URL(page.url()).hash, `#run=${id}`);
  // The built-in duck is a mesh: its surface is drawn under the points.
  const surface = await getJson(main, `/api/runs/${id}/surface`);
  assert.equal(surface.kind, 'mesh');
  assert.deepEqual([shown.surfaceShown, shown.surfaceFaces, shown.pointsShown], [true, surface.face_count, true]);
  await assertLayout(page);
  assert.equal(await page.locator('#grasp-list li').count(), record.grasps.length);

  const view = await screenshot(page, '02-duck-ga', '#view');
  const background = countPixels(view, BACKGROUND, 6);
  assert.ok(background.matching / background.total < 0.97, 'the 3D view is (nearly) blank');
  assert.ok(background.matching / background.total > 0.3, 'the background is not the dark one');
  const red = countPixels(view, [0xff, 0x6b, 0x6b], 60); // the first contact's color
  assert.ok(red.matching > 30, `first contact not visible (${red.matching} pixels)`);

  await page.reload();
  await page.waitForSelector(`#view[data-rendered="${id}"]`, { timeout: STEP_MS });
  assert.equal((await state(page)).runId, id, 'a reload keeps the selected run');
  assert.deepEqual(errors, []);
});

test('clicking a top grasp shows it', async () => {
  const { page, errors } = browser;
  const record = await getJson(main, `/api/runs/${main.runs['duck-ga']}`);
  await page.click('#grasp-list li[data-rank="2"]');
  const shown = await state(page);
  assert.deepEqual(shown.grasp.indices, record.grasps[2].indices);
  assert.equal(shown.contactCount, 4);
  assert.match(await page.locator('#view-caption').textContent(), /top grasp #3/);
  assert.equal(new URL(page.url()).hash, `#run=${main.runs['duck-ga']}&grasp=3`, 'the URL names the grasp');
  assert.deepEqual(errors, []);
});

test('the charts have one point per generation and overlay a second run', async () => {
  const { page, errors } = browser;
  const record = await getJson(main, `/api/runs/${main.runs['duck-ga']}`);
  assert.equal((await state(page)).chartPoints, record.generations.length);
  const other = main.runs['duck-random'];
  await page.selectOption('#compare-select', String(other));
  await waitState(page, (n) => window.__graspga.compareChartPoints === n, record.generations.length);
  assert.equal((await state(page)).compareRunId, other);
  // The grasp clicked before stays selected, and named in the URL.
  assert.equal(new URL(page.url()).hash, `#run=${main.runs['duck-ga']}&grasp=3&compare=${other}`);
  assert.match(await page.locator('#chart-legend').textContent(), /duck · ga.*duck · random/);
  await screenshot(page, '03-compare');
  await page.selectOption('#compare-select', '');
  await waitState(page, () => window.__graspga.compareChartPoints === 0);
  assert.deepEqual(errors, []);
});

test("the generation slider replays each generation's best grasp", async () => {
  const { page, errors } = browser;
  const record = await getJson(main, `/api/runs/${main.runs['duck-ga']}`);
  const shownIndices = [];
  for (const generation of record.generations) {
    await page.locator('#generation-slider').fill(String(generation.generation));
    const shown = await state(page);
    assert.equal(shown.generation, generation.generation);
    assert.equal(shown.view, 'generation');
    assert.deepEqual(shown.grasp.indices, generation.best_grasp);
    assert.equal(shown.contactCount, 4);
    shownIndices.push(shown.grasp.indices.join(' '));
  }
  assert.ok(new Set(shownIndices).size > 1, 'the best grasp never changed');
  await page.locator('#generation-slider').fill('0');
  await screenshot(page, '04-generation-0');
  assert.match(await page.locator('#generation-label').textContent(), /generation 0 \/ 5/);
  assert.deepEqual(errors, []);
});

test('the run list filters', async () => {
  const { page, errors } = browser;
  await page.fill('#run-filter', 'random');
  assert.equal(await page.locator('#run-list tbody tr').count(), 1);
  await page.fill('#run-filter', 'duck ga');
  assert.equal(await page.locator('#run-list tbody tr').count(), 1);
  await page.fill('#run-filter', 'torus');
  assert.equal(await page.locator('#run-list tbody tr').count(), 1);
  await page.fill('#run-filter', '');
  assert.equal(await page.locator('#run-list tbody tr').count(), 4);
  assert.deepEqual(errors, []);
});

test('a run being recorded elsewhere updates the page live, without a reload', { timeout: 45000 }, async () => {
  const { page, errors } = browser;
  await page.evaluate(() => { window.__sameDocument = true; });
  const goalId = randomUUID();
  const writer = spawn(PYTHON, [join(REPO, 'client', 'python', 'tests', 'fake_plan.py'), 'plan',
    'ellipsoid42', '--db', main.db, '--goal-id', goalId, '--points', '300', '--population', '20',
    '--generations', '10', '--quiet'], { env: pythonEnv({ FAKE_PLAN_DELAY: '0.4' }), stdio: 'ignore' });
  children.add(writer);
  const row = await page.waitForSelector('#run-list tbody tr:has-text("ellipsoid42")', { timeout: STEP_MS });
  await row.click();
  await waitState(page, () => window.__graspga.live && window.__graspga.status === 'running' &&
    window.__graspga.rendered && window.__graspga.chartPoints >= 1);
  const early = (await state(page)).chartPoints;
  await waitState(page, (n) => window.__graspga.chartPoints > n && window.__graspga.status === 'running', early);
  assert.equal((await state(page)).contactCount, 4);
  await screenshot(page, '05-live-running');
  await waitState(page, () => window.__graspga.status === 'succeeded' && !window.__graspga.live);
  const shown = await state(page);
  assert.equal(shown.chartPoints, 11);
  assert.equal(shown.view, 'grasp', 'the result grasps replace the per-generation view');
  assert.equal(await page.evaluate(() => window.__sameDocument), true, 'the page was reloaded');
  assert.match(await page.locator(`#run-list tr[data-run-id="${shown.runId}"]`).textContent(), /succeeded/);
  await screenshot(page, '06-live-finished');
  await new Promise((done) => (writer.exitCode !== null ? done() : writer.once('exit', done)));
  children.delete(writer);
  assert.equal(writer.exitCode, 0);
  assert.deepEqual(errors, []);
});

/** Fills the start form (field name -> text) and starts; resolves to the new run's id and the
 * body the page posted to /api/runs. */
async function startFromPage(page, values) {
  await formReady(page);
  for (const [name, value] of Object.entries(values)) {
    const field = page.locator(`#start-form [name="${name}"]`);
    assert.equal(await field.count(), 1, `no start-form control named ${name}`);
    if (await field.evaluate((e) => e.tagName === 'SELECT')) await field.selectOption(value);
    else await field.fill(value);
  }
  const before = (await state(page)).runId;
  const posted = page.waitForRequest((request) => request.method() === 'POST' &&
    new URL(request.url()).pathname === '/api/runs', { timeout: STEP_MS });
  await page.click('#start-button');
  const body = (await posted).postDataJSON();
  await waitState(page, (old) => window.__graspga.runId !== old && window.__graspga.rendered, before);
  return { id: (await state(page)).runId, body };
}

test('a run started from the page completes', { timeout: 45000 }, async () => {
  const { page, errors } = browser;
  const schema = await getJson(main, '/api/schema');
  const { id, body } = await startFromPage(page, { object: 'torus', method: 'random', points: '300',
    population: '20', generations: '6', seed: '5', friction_half_angle_deg: '12', cone_edges: '6',
    metric: 'Linf' });
  // Every schema field is posted by its name, numbers as JSON numbers, tuples as lists.
  assert.deepEqual(Object.keys(body).sort(), ['object', ...schema.fields.map((f) => f.name)].sort());
  assert.equal(body.population, 20);
  assert.deepEqual([body.fingers, body.exclude_halfspace, body.frame_id], [4, [], 'object']);
  assert.equal(body.friction_half_angle_deg, 12);
  assert.equal(body.metric, 'Linf');
  assert.match(await page.locator('#start-message').textContent(), new RegExp(`Started run #${id}`));
  await waitState(page, () => window.__graspga.status === 'succeeded' && !window.__graspga.live);
  const record = await getJson(main, `/api/runs/${id}`);
  assert.equal(record.object.name, 'torus');
  assert.equal(record.search.method, 'random');
  assert.equal(record.contact_model.cone_edges, 6);
  assert.equal(record.contact_model.friction_half_angle_deg, 12);
  assert.equal(record.contact_model.metric, 'Linf');
  const shown = await state(page);
  assert.equal(shown.chartPoints, 7);
  assert.equal(shown.pointCount, 300);
  assert.equal(new URL(page.url()).hash, `#run=${id}`);
  await screenshot(page, '07-started-from-page');
  assert.deepEqual(errors, []);
});

test('a climb run with its volume and robust epsilon, sorted by robust p10, shows the measures',
  { timeout: 45000 }, async () => {
    const { page, errors } = browser;
    const { id, body } = await startFromPage(page, { object: 'torus', method: 'climb', points: '300',
      population: '20', generations: '6', seed: '2', metric: 'L1', fingers: '4', volume_quality: 'on',
      robust_samples: '8', robust_radius: '0.08', sort_by: 'robust_p10' });
    assert.deepEqual([body.method, body.volume_quality, body.robust_samples, body.robust_radius, body.sort_by],
      ['climb', 'on', 8, 0.08, 'robust_p10']);
    await waitState(page, () => window.__graspga.status === 'succeeded' && !window.__graspga.live);
    const record = await getJson(main, `/api/runs/${id}`);
    assert.equal(record.search.method, 'climb');
    assert.ok(record.grasps.length > 1, 'the run found too few grasps');
    const p10 = record.grasps.map((g) => g.robust_p10);
    assert.deepEqual(p10, [...p10].sort((a, b) => b - a));
    for (const grasp of record.grasps) assert.ok(grasp.volume > 0 && grasp.robust_mean >= grasp.robust_p10);
    const first = await page.locator('#grasp-list li[data-rank="0"] .measures').textContent();
    assert.equal(first, T.formatMeasures(record.grasps[0]));
    assert.match(first, /^V \d\.\d{3}e-\d+ · robust /);
    assert.match(await page.locator('#view-caption .measures').textContent(), /^V /);
    assert.deepEqual(errors, []);
  });

test('a 3-finger run with an excluded half-space, started from the form, shows 3 contacts and the pose',
  { timeout: 45000 }, async () => {
    const { page, errors } = browser;
    await formReady(page);
    // A tuple of the wrong length is refused as it is typed and when Start is pressed.
    const halfspace = page.locator('#start-form [name="exclude_halfspace"]');
    await halfspace.fill('0,0,-1');
    assert.match(await page.locator('#start-message').textContent(),
      /^exclude_halfspace: '0,0,-1' has 3 numbers, expected 4 \(NX,NY,NZ,D\)/);
    assert.equal(await halfspace.getAttribute('aria-invalid'), 'true');
    await page.click('#start-button');
    assert.equal(await page.evaluate(() => document.activeElement?.name), 'exclude_halfspace');
    const { id, body } = await startFromPage(page, { object: 'duck', method: 'ga', points: '300',
      population: '20', generations: '8', seed: '1', friction_half_angle_deg: '20', cone_edges: '8',
      metric: 'L1', mutation_scheme: 'galib', fingers: '3', exclude_halfspace: ' 0,0,-1,0.3 ',
      frame_id: 'duck_base', unit: 'mm' });
    assert.equal(await halfspace.getAttribute('aria-invalid'), 'false');
    assert.deepEqual([body.fingers, body.exclude_halfspace, body.approach, body.frame_id, body.unit],
      [3, [[0, 0, -1, 0.3]], [], 'duck_base', 'mm']);
    await waitState(page, () => window.__graspga.status === 'succeeded' && !window.__graspga.live);
    const record = await getJson(main, `/api/runs/${id}`);
    assert.equal(record.hand.fingers, 3);
    assert.deepEqual(record.hand.exclude_halfspace, [[0, 0, -1, 0.3]]);
    assert.deepEqual(record.frame, { frame_id: 'duck_base', unit: 'mm' });
    assert.ok(record.grasps.length > 0, 'the run found no grasp');
    for (const grasp of record.grasps) {
      assert.equal(grasp.indices.length, 3);
      assert.ok(grasp.contacts.every((p) => -p[2] <= 0.3), 'a contact in the excluded half-space');
    }
    const shown = await state(page);
    assert.equal(shown.view, 'grasp');
    assert.equal(shown.contactCount, 3);
    assert.deepEqual(shown.grasp.indices, record.grasps[0].indices);
    assert.deepEqual(shown.grasp.pose, record.grasps[0].pose);
    assert.equal(shown.poseShown, true);
    const info = await page.locator('#run-info').textContent();
    assert.match(info, /Hand3 fingers · 1 excluded half-space/);
    assert.match(info, /Frameduck_base · mm/);
    assert.match(await page.locator('#view-legend').textContent(), /point \d+.*point \d+.*point \d+\s*xyz pose$/);
    assert.equal(await page.locator('#view-legend .swatch').count(), 3);
    await page.waitForSelector(`#view[data-rendered="${id}"]`, { timeout: STEP_MS });
    const view = await screenshot(page, '07-three-fingers-pose', '#view');
    for (const [name, color] of [['x', [0xff, 0x3b, 0x30]], ['y', [0x34, 0xc7, 0x59]], ['z', [0x0a, 0x84, 0xff]]]) {
      const axis = countPixels(view, color, 40);
      assert.ok(axis.matching > 5, `the pose's ${name} axis is not visible (${axis.matching} pixels)`);
    }
    await page.click('#grasp-list li[data-rank="1"]');
    const second = await state(page);
    assert.deepEqual(second.grasp.pose, record.grasps[1].pose);
    assert.equal(second.contactCount, 3);
    // A generation records indices only: 3 contacts, no pose.
    await page.locator('#generation-slider').fill('0');
    const generation = await state(page);
    assert.deepEqual([generation.view, generation.contactCount, generation.poseShown], ['generation', 3, false]);
    assert.deepEqual(errors, []);
  });

test('a running run is canceled from the page', { timeout: 45000 }, async () => {
  const { page, errors } = browser;
  const { id } = await startFromPage(page, { object: 'duck', method: 'ga', points: '300',
    population: '20', generations: '60', seed: '1', friction_half_angle_deg: '10', cone_edges: '8',
    metric: 'L1', mutation_scheme: 'gene' });
  await waitState(page, () => window.__graspga.status === 'running' && window.__graspga.chartPoints >= 2);
  assert.equal(await page.locator('#cancel-button').isEnabled(), true);
  await page.click('#cancel-button');
  await waitState(page, () => window.__graspga.status === 'canceled' && !window.__graspga.live);
  const record = await getJson(main, `/api/runs/${id}`);
  assert.equal(record.status, 'canceled');
  assert.equal(record.search.mutation_scheme, 'gene', 'a field the old form did not have reaches the run');
  assert.ok(record.generations.length < 61);
  assert.equal((await state(page)).chartPoints, record.generations.length);
  assert.equal(await page.locator('#cancel-button').isDisabled(), true);
  await screenshot(page, '08-canceled');
  assert.deepEqual(errors, []);
});

/** Sets `path` on the upload input; resolves to window.__graspga.upload once it settled. */
async function uploadFromPage(page, path) {
  await page.evaluate(() => { window.__graspga.upload = null; });
  await page.setInputFiles('#upload-input', path);
  await waitState(page, () => ['done', 'refused', 'error'].includes(window.__graspga.upload?.status));
  return (await state(page)).upload;
}

/** Drags a file of `bytes` named `name` over the view and drops it there. */
async function dropOnView(page, name, bytes) {
  await page.evaluate(() => { window.__graspga.upload = null; });
  const transfer = await page.evaluateHandle(({ fileName, base64 }) => {
    const data = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
    const dataTransfer = new DataTransfer();
    dataTransfer.items.add(new File([data], fileName));
    return dataTransfer;
  }, { fileName: name, base64: Buffer.from(bytes).toString('base64') });
  await page.dispatchEvent('#view', 'dragenter', { dataTransfer: transfer });
  assert.equal(await page.locator('#drop-zone').isVisible(), true, 'the drop zone is not shown');
  await page.dispatchEvent('#view', 'dragover', { dataTransfer: transfer });
  await page.dispatchEvent('#view', 'drop', { dataTransfer: transfer });
  assert.equal(await page.locator('#drop-zone').isHidden(), true, 'the drop zone stays after the drop');
  await waitState(page, () => ['done', 'refused', 'error'].includes(window.__graspga.upload?.status));
  return (await state(page)).upload;
}

/** The 3D views stay inside the center column and the page does not scroll: a canvas drawn
 * over the side panels would take their clicks. */
async function assertLayout(page) {
  const box = (selector) => page.locator(selector).boundingBox();
  const [center, details, sidebar] = await Promise.all([box('#center'), box('#details'), box('#sidebar')]);
  assert.ok(center.x + center.width <= details.x + 0.5 && center.x >= sidebar.x + sidebar.width - 0.5,
    `the center column overlaps a side panel: ${JSON.stringify({ center, details, sidebar })}`);
  for (const canvas of await page.locator('#views canvas').all()) {
    if (!(await canvas.isVisible())) continue;
    const b = await canvas.boundingBox();
    assert.ok(b.x >= center.x - 0.5 && b.x + b.width <= center.x + center.width + 0.5,
      `a canvas reaches out of the center column: ${JSON.stringify({ canvas: b, center })}`);
  }
  const scroll = await page.evaluate(() => [document.documentElement.scrollHeight, window.innerHeight,
    document.documentElement.scrollWidth, window.innerWidth]);
  assert.ok(scroll[0] <= scroll[1] && scroll[2] <= scroll[3], `the page scrolls: ${scroll}`);
}

/** Waits until the view drew a frame after `frames`. */
const nextFrame = (page, frames) => waitState(page, (n) => window.__graspga.frames > n, frames);

/** Chromium logs every 4xx answer itself ("Failed to load resource: ... @ <url>"); these are
 * taken out of `errors` when they are the expected answers to `url`. Anything else stays. */
function takeNetworkErrors(errors, status, url) {
  const expected = (e) => e.startsWith(`console: Failed to load resource: the server responded with a status of ${status} `) &&
    e.includes(` @ ${url}`);
  const taken = errors.filter(expected);
  errors.splice(0, errors.length, ...errors.filter((e) => !expected(e)));
  return taken.length;
}

test('an uploaded mesh is offered by the form, planned on, and drawn as a surface under its points',
  { timeout: 60000 }, async () => {
    const { page, errors } = browser;
    assert.ok(MESH, 'no mesh file to upload (set GRASPGA_TEST_MESH)');
    await formReady(page);
    const upload = await uploadFromPage(page, MESH);
    assert.equal(upload.status, 'done', upload.message);
    const objects = await getJson(main, '/api/objects');
    const entry = objects.uploaded.find((candidate) => candidate.object === upload.object);
    assert.ok(entry, `${upload.object} is not in GET /api/objects`);
    assert.deepEqual([entry.file_name, entry.kind], [basename(MESH), 'mesh']);
    const entryKeys = Object.keys(JSON.parse(readFileSync(join(WEB, 'test', 'fixtures', 'api-objects.json'))).uploaded[0]);
    assert.deepEqual(Object.keys(entry).sort(), entryKeys.sort(), 'update test/fixtures/api-objects.json');
    assert.ok(entry.faces >= 12 && entry.vertices >= 8, `${entry.faces} faces, ${entry.vertices} vertices`);
    const select = page.locator('#start-form [name="object"]');
    assert.equal(await select.inputValue(), entry.object, 'the upload is not selected');
    assert.equal(await select.locator('option:checked').textContent(),
      `${entry.name} (uploaded mesh, ${entry.faces} faces)`);
    const message = page.locator('#start-message');
    assert.equal(await message.textContent(), `Uploaded ${entry.file_name}: a mesh of ${entry.vertices} vertices ` +
      `and ${entry.faces} faces (normals: ${entry.normals_origin}). Selected for the next run.`);
    assert.equal(await message.evaluate((node) => node.classList.contains('error')), false);
    assert.deepEqual((await state(page)).objectOptions, [...objects.builtin, ...objects.uploaded.map((e) => e.object)]);

    // The same bytes dropped on the view are the same object again.
    await select.selectOption('duck');
    const again = await dropOnView(page, entry.file_name, readFileSync(MESH));
    assert.deepEqual([again.status, again.object], ['done', entry.object]);
    assert.match(await message.textContent(), new RegExp(`^${entry.file_name.replace('.', '\\.')} was uploaded before`));
    assert.equal(await select.inputValue(), entry.object);
    assert.equal((await getJson(main, '/api/objects')).uploaded.length, objects.uploaded.length);

    const { id, body } = await startFromPage(page, { object: entry.object, method: 'ga', points: '500',
      population: '20', generations: '6', seed: '2', fingers: '4', exclude_halfspace: '', frame_id: 'object',
      unit: 'm' });
    assert.equal(body.object, entry.object);
    assert.match(await message.textContent(), new RegExp(`Started run #${id}`));
    await waitState(page, () => window.__graspga.status === 'succeeded' && !window.__graspga.live);
    const record = await getJson(main, `/api/runs/${id}`);
    assert.equal(record.object.num_points, 500);
    assert.ok(record.grasps.length > 0, 'no grasp on the uploaded mesh');
    const surface = await getJson(main, `/api/runs/${id}/surface`);
    assert.equal(surface.kind, 'mesh');
    assert.ok(surface.face_count > 0);
    const shown = await state(page);
    assert.deepEqual([shown.surfaceShown, shown.surfaceFaces, shown.pointsShown, shown.pointCount, shown.contactCount],
      [true, surface.face_count, true, 500, 4]);
    assert.match(await page.locator('#view-caption').textContent(), new RegExp(`#${id} ${record.object.name} · ga · succeeded`));
    await page.waitForSelector(`#view[data-rendered="${id}"]`, { timeout: STEP_MS });
    await screenshot(page, '12-uploaded-mesh', '#view');
    await screenshot(page, '12-uploaded-mesh-page');
    await assertLayout(page);

    // Points and surface are toggled each on its own; the surface covers the object.
    let frames = (await state(page)).frames;
    await page.uncheck('#show-points');
    await nextFrame(page, frames);
    assert.deepEqual([(await state(page)).pointsShown, (await state(page)).surfaceShown], [false, true]);
    const onlySurface = countPixels(await screenshot(page, '12-uploaded-mesh-surface-only', '#view'), BACKGROUND, 6);
    frames = (await state(page)).frames;
    await page.uncheck('#show-surface');
    await nextFrame(page, frames);
    assert.deepEqual([(await state(page)).pointsShown, (await state(page)).surfaceShown], [false, false]);
    const neither = countPixels(await screenshot(page, '12-uploaded-mesh-grasp-only', '#view'), BACKGROUND, 6);
    assert.ok(neither.matching - onlySurface.matching > 0.05 * neither.total,
      `the surface covers ${neither.matching - onlySurface.matching} of ${neither.total} pixels`);
    await page.check('#show-points');
    await page.check('#show-surface');
    assert.deepEqual([(await state(page)).pointsShown, (await state(page)).surfaceShown], [true, true]);
    assert.deepEqual(errors, []);
  });

test('a file the readers refuse, or of a type they do not know, shows its error in the page', async () => {
  const { page, errors } = browser;
  const stored = (await getJson(main, '/api/objects')).uploaded.length;
  const message = page.locator('#start-message');
  const isError = () => message.evaluate((node) => node.classList.contains('error'));

  const garbage = join(scratch, 'garbage.obj');
  writeFileSync(garbage, 'this is not a mesh\nv 1 2\nf 7 8 9\n\u0000\u0001\u0002\n');
  const refused = await uploadFromPage(page, garbage);
  assert.equal(refused.status, 'error');
  const direct = await fetch(new URL('/api/objects?name=garbage.obj', main.url), { method: 'POST',
    body: readFileSync(garbage) });
  assert.equal(direct.status, 400);
  const answer = await direct.json();
  assert.equal(answer.field, 'file');
  assert.match(answer.error, /garbage\.obj/, 'the message names the file as uploaded');
  assert.equal(refused.message, answer.error, "the page shows the server's message");
  assert.equal(await message.textContent(), answer.error);
  assert.equal(await isError(), true);
  await screenshot(page, '15-bad-file', '#start-panel');

  // An extension the readers do not know is refused before it is sent, in the server's words.
  const exe = join(scratch, 'notes.exe');
  writeFileSync(exe, 'MZ not an object\n');
  const wrong = await uploadFromPage(page, exe);
  assert.equal(wrong.status, 'refused');
  const unsupported = await fetch(new URL('/api/objects?name=notes.exe', main.url), { method: 'POST',
    body: readFileSync(exe) });
  assert.equal(unsupported.status, 415);
  assert.equal(wrong.message, (await unsupported.json()).error);
  assert.equal(await message.textContent(), wrong.message);
  assert.equal(await isError(), true);
  const dropped = await dropOnView(page, 'scan.pcd', Buffer.from('# .PCD v0.7\n'));
  assert.equal(dropped.status, 'refused');
  assert.match(await message.textContent(), /^scan\.pcd: unsupported file type; expected one of \.obj, /);
  assert.equal((await getJson(main, '/api/objects')).uploaded.length, stored, 'a refused file was stored');

  // The page logs nothing; Chromium logs the one 400 answer it got itself.
  assert.equal(takeNetworkErrors(errors, 400, new URL('/api/objects?name=garbage.obj', main.url).href), 1);
  assert.deepEqual(errors, []);
});

test('hovering a point tells it; clicking a contact selects the best grasp using its point, kept in the URL',
  { timeout: 60000 }, async () => {
    const { page, errors } = browser;
    const id = main.runs['duck-ga'];
    await page.goto(`${main.url}#run=${id}`);
    await page.reload();
    await page.waitForSelector(`#view[data-rendered="${id}"]`, { timeout: STEP_MS });
    const record = await getJson(main, `/api/runs/${id}`);
    const points = await getJson(main, `/api/runs/${id}/points`);
    assert.equal((await state(page)).grasp.rank, 0);
    const bestWith = (index) => record.grasps.findIndex((grasp) => grasp.indices.includes(index));
    // Contacts of lower-ranked grasps whose point the best grasp does not use; first those whose
    // best grasp is better than their own, so that the click changes the selection.
    const candidates = record.grasps.flatMap((grasp, rank) => grasp.indices
      .filter((index) => rank > 0 && !record.grasps[0].indices.includes(index))
      .map((index) => ({ rank, index, best: bestWith(index) })))
      .sort((a, b) => (b.rank - b.best) - (a.rank - a.best));
    assert.ok(candidates.length > 0, 'every grasp shares the best one\'s points');
    const canvas = await page.locator('#view canvas').boundingBox();
    const clear = ({ x, y }) => x > canvas.x + 4 && x < canvas.x + canvas.width - 4 && y > canvas.y + 4 &&
      y < canvas.y + canvas.height - 4;
    let chosen = null;
    for (const candidate of candidates) {
      await page.click(`#grasp-list li[data-rank="${candidate.rank}"]`);
      const at = await page.evaluate((index) => window.__graspga.screenOf(index), candidate.index);
      if (!at || !clear(at)) continue;
      const hit = await page.evaluate(({ x, y }) => window.__graspga.pickAt(x, y), at);
      if (hit?.index === candidate.index && hit.contact) {
        chosen = { ...candidate, at };
        break;
      }
    }
    assert.ok(chosen, 'no contact of a lower-ranked grasp can be clicked on its own');
    assert.equal((await state(page)).grasp.rank, chosen.rank);

    // Hovering it shows its index, position and normal to 4 significant digits.
    await page.mouse.move(chosen.at.x, chosen.at.y);
    await waitState(page, (index) => window.__graspga.hoveredPoint === index, chosen.index);
    const digits = (values) => values.map((v) => String(Number(Math.fround(v).toPrecision(4)))).join(', ');
    const at = (array) => digits(array.slice(3 * chosen.index, 3 * chosen.index + 3));
    const tip = await page.locator('#point-tooltip').innerText();
    assert.ok(tip.includes(`point ${chosen.index}\n`), tip);
    assert.ok(tip.includes(`position ${at(points.positions)}`), `${tip}\nexpected position ${at(points.positions)}`);
    assert.ok(tip.includes(`normal ${at(points.normals)}`), `${tip}\nexpected normal ${at(points.normals)}`);
    assert.ok(tip.includes('a contact of the shown grasp'), tip);
    await screenshot(page, '16-hover-contact', '#view');

    // Clicking it selects the best grasp using that point.
    await page.mouse.click(chosen.at.x, chosen.at.y);
    await waitState(page, (rank) => window.__graspga.grasp?.rank === rank, chosen.best);
    const shown = await state(page);
    assert.deepEqual(shown.grasp.indices, record.grasps[chosen.best].indices);
    assert.equal(shown.view, 'grasp');
    assert.equal(new URL(page.url()).hash, `#run=${id}&grasp=${chosen.best + 1}`);
    const caption = await page.locator('#view-caption').textContent();
    assert.match(caption, new RegExp(`top grasp #${chosen.best + 1} ·`));
    assert.match(caption, new RegExp(`point ${chosen.index}: top grasp #${chosen.best + 1} is the best one using it`));
    await screenshot(page, '16-clicked-contact', '#view');

    // A point no top grasp uses: said so, and the selection stays.
    const used = new Set(record.grasps.flatMap((grasp) => grasp.indices));
    let unused = null;
    for (let index = 0; index < points.count && !unused; ++index) {
      if (used.has(index)) continue;
      const where = await page.evaluate((i) => window.__graspga.screenOf(i), index);
      if (!where || !clear(where)) continue;
      const hit = await page.evaluate(({ x, y }) => window.__graspga.pickAt(x, y), where);
      if (hit?.index === index) unused = { index, at: where };
    }
    assert.ok(unused, 'no point outside the top grasps can be clicked');
    await page.mouse.click(unused.at.x, unused.at.y);
    await page.waitForSelector(`#view-note:text("no top grasp uses point ${unused.index}")`, { timeout: STEP_MS });
    assert.equal((await state(page)).grasp.rank, chosen.best);
    assert.equal(new URL(page.url()).hash, `#run=${id}&grasp=${chosen.best + 1}`);

    // The URL gives the same view.
    await page.mouse.move(1, 1);
    await page.reload();
    await page.waitForSelector(`#view[data-rendered="${id}"]`, { timeout: STEP_MS });
    const reloaded = await state(page);
    assert.deepEqual([reloaded.grasp.rank, reloaded.grasp.indices], [chosen.best, record.grasps[chosen.best].indices]);
    assert.equal(reloaded.hoveredPoint, null);
    assert.equal(await page.locator('#grasp-list li.selected').getAttribute('data-rank'), String(chosen.best));
    assert.deepEqual(errors, []);
  });

test('the PNG button saves the 3D view at its canvas pixel size', async () => {
  const { page, errors } = browser;
  const id = (await state(page)).runId;
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: STEP_MS }), page.click('#save-png')]);
  assert.equal(download.suggestedFilename(), `graspga-run-${id}.png`);
  const bytes = readFileSync(await download.path());
  writeFileSync(join(ARTIFACTS, '17-saved-view.png'), bytes);
  const png = decodePng(bytes);
  const canvas = await page.$eval('#view canvas', (node) => ({ width: node.width, height: node.height }));
  assert.deepEqual({ width: png.width, height: png.height }, canvas);
  assert.deepEqual((await state(page)).screenshot, { runId: id, bytes: bytes.length, ...canvas });
  const background = countPixels(png, BACKGROUND, 6);
  assert.ok(background.matching / background.total < 0.97, 'the saved view is (nearly) blank');
  assert.ok(background.matching / background.total > 0.3, 'the saved view has not the dark background');
  assert.ok(countPixels(png, [0xff, 0x6b, 0x6b], 60).matching > 30, 'the first contact is not in the saved view');
  assert.deepEqual(errors, []);
});

test('the export links download exactly what graspga export prints', async () => {
  const { page, errors } = browser;
  const id = (await state(page)).runId;
  for (const [label, format] of [['CSV', 'csv'], ['JSON', 'json'], ['PLY', 'ply'], ['YAML', 'yaml'], ['MCAP', 'mcap']]) {
    const link = page.locator(`#export-links a:text-is("${label}")`);
    assert.equal(await link.getAttribute('href'), `/api/runs/${id}/export?format=${format}`);
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: STEP_MS }), link.click()]);
    assert.equal(download.suggestedFilename(), `graspga-run-${id}.${format}`);
    const bytes = readFileSync(await download.path());
    const cli = spawnSync(PYTHON, ['-m', 'graspga', 'export', String(id), '--format', format, '--db', main.db],
      { env: pythonEnv() });
    assert.equal(cli.status, 0, `graspga export failed: ${cli.stderr}`);
    assert.ok(bytes.length > 0);
    assert.ok(bytes.equals(cli.stdout), `${format}: the download (${bytes.length} bytes) is not what graspga ` +
      `export prints (${cli.stdout.length} bytes)`);
  }
  assert.deepEqual(errors, []);
});

test("a run with a hand draws the Allegro hand at the grasp from its URDF, and its pre-grasp", async () => {
  const { page, errors } = browser;
  const id = main.runs['duck-hand'];
  const record = await getJson(main, `/api/runs/${id}`);
  assert.equal(record.grasps[0].hand.hand, 'allegro4');
  const hand = await getJson(main, '/api/hands/allegro4');
  assert.equal(hand.palm, 'palm');
  assert.match(hand.urdf, /<robot name="allegro4">/);
  await page.click(`#run-list tr[data-run-id="${id}"]`);
  await page.waitForSelector(`#view[data-rendered="${id}"]`, { timeout: STEP_MS });
  await waitState(page, () => window.__graspga.handJoints === 16);
  const shown = await state(page);
  assert.deepEqual([shown.handName, shown.handPreGrasp, shown.contactCount], ['allegro4', false, 4]);
  // urdf-loader's kinematics of the URDF put each fingertip where the record says.
  assert.ok(shown.handTipError < 1e-6, `a fingertip is ${shown.handTipError} from its reported centre`);
  const before = await screenshot(page, '03-duck-hand', '#view');
  await page.check('#show-pre-grasp');
  await waitState(page, () => window.__graspga.handPreGrasp === true);
  const after = await screenshot(page, '03-duck-hand-pre-grasp', '#view');
  assert.notDeepEqual(before, after, 'the pre-grasp looks like the grasp');
  await page.uncheck('#show-pre-grasp');
  await waitState(page, () => window.__graspga.handPreGrasp === false);
  // A run without a hand shows none.
  await page.click(`#run-list tr[data-run-id="${main.runs['duck-ga']}"]`);
  await page.waitForSelector(`#view[data-rendered="${main.runs['duck-ga']}"]`, { timeout: STEP_MS });
  await waitState(page, () => window.__graspga.handJoints === 0);
  const missing = await fetch(new URL('/api/hands/shadow', main.url));
  assert.equal(missing.status, 404);
  assert.match((await missing.json()).error, /no bundled hand 'shadow' \(allegro4 or barrett3\)/);
  assert.deepEqual(errors, []);
});

test("the MCAP view draws a run's export as Foxglove reads it: cloud, markers, the hand, the fitness topic",
  async () => {
    const { context } = browser;
    const id = main.runs['duck-hand'];
    const record = await getJson(main, `/api/runs/${id}`);
    assert.equal(await browser.page.locator('#mcap-view-link').count(), 1);
    const page = await context.newPage();
    const errors = [];
    page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
    page.on('pageerror', (error) => errors.push(error.message));
    try {
      await page.goto(new URL(T.mcapViewUrl(id), main.url).href);
      await page.waitForFunction(() => window.__mcap.loaded || window.__mcap.error, null, { timeout: STEP_MS });
      const mcap = await page.evaluate(() => ({ ...window.__mcap }));
      assert.equal(mcap.error, null);
      const viz = '/graspga/plan_grasps/viz';
      const generations = record.generations.length;
      assert.deepEqual(mcap.topics, { [`${viz}/cloud`]: 1, [`${viz}/markers`]: generations + 1,
        [`${viz}/fitness`]: generations, [`${viz}/poses`]: 1 });
      assert.equal(mcap.cloudPoints, record.object.num_points);
      assert.equal(mcap.markerMessages, generations + 1);
      // At the end: every grasp's 4 markers, and the best grasp's hand, one marker a shape.
      const hand = await getJson(main, '/api/hands/allegro4');
      assert.ok(record.grasps.length >= 1 && record.grasps[0].hand);
      assert.ok(mcap.markersShown > 4 * record.grasps.length, `${mcap.markersShown} markers: no hand`);
      const png = await screenshot(page, 'mcap-markers', '#mcap-view');
      assert.ok(countPixels(png, [0xff, 0x6b, 0x14], 40).matching > 20, 'no contact sphere in the view');
      assert.ok(countPixels(png, [0x9e, 0xa3, 0xad], 30).matching > 200, 'no hand in the view');
      assert.ok(hand.palm);
      // The slider replays the run: at its first marker message, the first generation's best only.
      await page.locator('#mcap-time').fill('0');
      await page.waitForFunction(() => window.__mcap.markersShown === 4, null, { timeout: STEP_MS });
      assert.match(await page.locator('#mcap-at').textContent(), /generation 0 · best ε/);
      assert.deepEqual(errors, []);
    } finally {
      await page.close();
    }
  });

test('the MCAP view names a file it cannot read', async () => {
  const page = await browser.context.newPage();
  try {
    await page.goto(new URL('mcap.html?src=/api/runs/999999/export%3Fformat%3Dmcap', main.url).href);
    await page.waitForFunction(() => window.__mcap.error, null, { timeout: STEP_MS });
    assert.match(await page.locator('#mcap-status').textContent(), /404/);
    await page.locator('#mcap-file').setInputFiles({ name: 'junk.mcap', mimeType: 'application/octet-stream',
      buffer: Buffer.from('not an mcap file at all') });
    await page.waitForFunction(() => /junk\.mcap: /.test(document.querySelector('#mcap-status').textContent),
      null, { timeout: STEP_MS });
    assert.ok(await page.locator('#mcap-status.error').count() === 1);
  } finally {
    await page.close();
  }
});

test('the compare view shows a second run beside the first, cameras linked on the same object',
  { timeout: 45000 }, async () => {
    const { page, errors } = browser;
    const id = main.runs['duck-ga'];
    const other = main.runs['duck-random'];
    const torus = main.runs['torus-ga'];
    await page.waitForSelector(`#view[data-rendered="${id}"]`, { timeout: STEP_MS });
    await page.selectOption('#compare-select', String(other));
    await waitState(page, (n) => window.__graspga.compareView?.runId === n && window.__graspga.compareView.rendered, other);
    assert.deepEqual((await state(page)).compareView, { runId: other, rendered: true, linked: true });
    assert.equal((await state(page)).rendered, true);
    assert.match(new URL(page.url()).hash, new RegExp(`^#run=${id}(&grasp=\\d+)?&compare=${other}$`));
    const first = await page.locator('#view canvas').boundingBox();
    const second = await page.locator('#compare-view canvas').boundingBox();
    assert.ok(Math.abs(first.width - second.width) <= 2 && second.x >= first.x + first.width - 1,
      `not side by side: ${JSON.stringify([first, second])}`);
    assert.match(await page.locator('#compare-caption').textContent(), new RegExp(`#${other} duck · random · succeeded`));
    assert.match(await page.locator('#compare-caption').textContent(), new RegExp(`camera linked to #${id}`));
    await assertLayout(page);

    const camera = (which) => page.evaluate((w) => window.__graspga.camera(w), which);
    const drag = async (box, dx, dy) => {
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down();
      await page.mouse.move(box.x + box.width / 2 + dx, box.y + box.height / 2 + dy, { steps: 6 });
      await page.mouse.up();
    };
    const same = (a, b) => a.position.every((v, k) => Math.abs(v - b.position[k]) < 1e-9) &&
      a.target.every((v, k) => Math.abs(v - b.target[k]) < 1e-9);
    assert.ok(same(await camera('main'), await camera('compare')), 'linked views start with one camera');
    const before = await camera('main');
    await drag(first, 90, 30);
    const moved = await camera('main');
    assert.ok(!same(before, moved), 'dragging did not orbit the first view');
    assert.ok(same(moved, await camera('compare')), 'the second view did not follow the first');
    await drag(second, -60, 20);
    const back = await camera('compare');
    assert.ok(!same(moved, back), 'dragging did not orbit the second view');
    assert.ok(same(back, await camera('main')), 'the first view did not follow the second');
    await page.waitForSelector(`#compare-view[data-rendered="${other}"]`, { timeout: STEP_MS });
    const views = await screenshot(page, '13-compare-view', '#views');
    const half = (image, right) => {
      const width = Math.floor(image.width / 2);
      const data = new Uint8Array(width * image.height * image.channels);
      for (let y = 0; y < image.height; ++y) {
        const start = (y * image.width + (right ? image.width - width : 0)) * image.channels;
        data.set(image.data.subarray(start, start + width * image.channels), y * width * image.channels);
      }
      return { width, height: image.height, channels: image.channels, data };
    };
    for (const right of [false, true]) {
      const background = countPixels(half(views, right), BACKGROUND, 6);
      assert.ok(background.matching / background.total < 0.97, `the ${right ? 'second' : 'first'} view is blank`);
    }
    await screenshot(page, '13-compare-page');

    // Another object: each view keeps its own camera.
    await page.selectOption('#compare-select', String(torus));
    await waitState(page, (n) => window.__graspga.compareView?.runId === n && window.__graspga.compareView.rendered, torus);
    assert.equal((await state(page)).compareView.linked, false);
    assert.match(await page.locator('#compare-caption').textContent(), /own camera/);
    const alone = await camera('compare');
    await drag(first, -70, 0);
    assert.ok(same(alone, await camera('compare')), 'the unlinked view moved with the first');
    await screenshot(page, '13-compare-unlinked', '#views');

    await page.selectOption('#compare-select', '');
    await waitState(page, () => window.__graspga.compareView === null);
    assert.equal(await page.locator('#compare-view').isHidden(), true);
    assert.deepEqual(errors, []);
  });

test('the Domain page lists the servers and a goal started here while it runs; Cancel ends it',
  { timeout: 60000 }, async () => {
    const { page, context, errors } = browser;
    const { id } = await startFromPage(page, { object: 'duck', method: 'ga', points: '300', population: '20',
      generations: '60', seed: '4', fingers: '4', exclude_halfspace: '' });
    const goalId = (await getJson(main, `/api/runs/${id}`)).goal_id;
    await page.click('#tabs button[data-page="domain"]');
    await page.waitForSelector('#domain-page:not([hidden])', { timeout: STEP_MS });
    assert.equal(new URL(page.url()).hash, `#run=${id}&domain`);
    await waitState(page, (server) => window.__graspga.domain?.servers.includes(server), FAKE_SERVER_ID);
    assert.match(await page.locator('#domain-server-list tbody').textContent(), /01020304-0506fake/);
    const row = page.locator(`#domain-goal-list tr[data-goal-id="${goalId}"]`);
    await row.waitFor({ timeout: STEP_MS });
    await waitState(page, (g) => window.__graspga.domain.goals.find((x) => x.goalId === g)?.generation >= 2, goalId);
    const goal = (await state(page)).domain.goals.find((x) => x.goalId === goalId);
    const fixture = JSON.parse(readFileSync(join(WEB, 'test', 'fixtures', 'api-domain.json')));
    const live = await getJson(main, '/api/domain');
    const keys = (object) => Object.keys(object).sort();
    assert.deepEqual(keys(live.goals.find((x) => x.goal_id === goalId)), keys(fixture.goals[0]),
      'update test/fixtures/api-domain.json');
    assert.deepEqual(keys(live.servers[0]), keys(fixture.servers[0]), 'update test/fixtures/api-domain.json');
    assert.deepEqual([goal.startedHere, goal.runId, goal.generations, goal.status], [true, id, 60, 'executing']);
    assert.match(await row.locator('.progress .text').textContent(), /^\d+ \/ 60$/);
    assert.match(await row.textContent(), /duck.*ga.*executing/);
    assert.equal(await row.locator('button.cancel-goal').count(), 1);
    await screenshot(page, '14-domain');
    await assertLayout(page);
    const first = Number((await row.locator('.progress .text').textContent()).split(' ')[0]);
    await waitState(page, ([g, n]) => window.__graspga.domain.goals.find((x) => x.goalId === g)?.generation > n,
      [goalId, first]);

    // The row opens its run; the Domain tab brings the page back.
    await row.locator('td.object').click();
    await waitState(page, () => window.__graspga.page === 'runs');
    assert.equal(new URL(page.url()).hash, `#run=${id}`);
    assert.equal(await page.locator('#domain-page').isHidden(), true);
    await page.click('#tabs button[data-page="domain"]');
    await row.waitFor({ timeout: STEP_MS });

    // A 409 is shown as the server words it.
    const refusal = 'goal x was not started by this viewer; cancel it where it was started';
    await context.route('**/api/goals/*/cancel', (route) => route.fulfill({ status: 409,
      contentType: 'application/json', body: JSON.stringify({ error: refusal }) }));
    await row.locator('button.cancel-goal').click();
    await page.waitForSelector('#domain-message.error', { timeout: STEP_MS });
    assert.equal(await page.locator('#domain-message').textContent(), refusal);
    await context.unroute('**/api/goals/*/cancel');
    const cancelUrl = new URL(`/api/goals/${goalId}/cancel`, main.url).href;
    assert.ok(takeNetworkErrors(errors, 409, cancelUrl) <= 1);

    await row.locator('button.cancel-goal').click();
    await waitState(page, (g) => !window.__graspga.domain.goals.some((x) => x.goalId === g), goalId);
    assert.match(await page.locator('#domain-message').textContent(), new RegExp(`^Cancel sent to goal ${goalId.slice(0, 8)}`));
    await row.waitFor({ state: 'detached', timeout: STEP_MS });
    let record = await getJson(main, `/api/runs/${id}`);
    for (let i = 0; i < 50 && record.status === 'running'; ++i) {
      await new Promise((done) => setTimeout(done, 200));
      record = await getJson(main, `/api/runs/${id}`);
    }
    assert.equal(record.status, 'canceled');
    assert.ok(record.generations.length < 61);

    // A goal this viewer did not start cannot be canceled here.
    const foreign = await fetch(new URL(`/api/goals/${randomUUID()}/cancel`, main.url), { method: 'POST' });
    assert.equal(foreign.status, 409);
    assert.match((await foreign.json()).error, /was not started by this viewer; cancel it where it was started/);
    await screenshot(page, '14-domain-after-cancel');
    await page.click('#tabs button[data-page="runs"]');
    await waitState(page, () => window.__graspga.page === 'runs');
    assert.deepEqual(errors, []);
  });

test('an empty database shows how to make runs; no service disables starting', { timeout: 45000 }, async () => {
  const empty = await startServer('empty', { empty: true, env: { FAKE_PING_EXIT: '3' } });
  const { page, errors } = await openBrowser('empty');
  await page.goto(empty.url);
  await page.waitForSelector('#empty-hint:not([hidden])', { timeout: STEP_MS });
  assert.match(await page.locator('#empty-hint').textContent(), /graspga plan duck.*graspga demo/s);
  await waitState(page, () => window.__graspga.serverAvailable === false);
  await formReady(page);
  assert.equal(await page.locator('#start-button').isDisabled(), true);
  const enabled = (await formControls(page)).filter((control) => !control.disabled).map((c) => c.name);
  assert.deepEqual(enabled, [], `start-form controls enabled without a service: ${enabled.join(', ')}`);
  assert.match(await page.locator('#service-message').textContent(), /no grasp-planning server/);
  assert.match(await page.locator('#server-status').textContent(), /no planning service/);
  assert.equal((await state(page)).runCount, 0);
  await screenshot(page, '09-empty');
  assert.deepEqual(errors, []);
  await page.context().close();
  await empty.stop();
});

test('without WebGL the page says so instead of going blank', { timeout: 45000 }, async () => {
  const { page, errors } = await openBrowser('no-webgl', ['--disable-3d-apis', '--disable-webgl']);
  const id = main.runs['torus-ga'];
  await page.goto(`${main.url}#run=${id}`);
  await page.waitForSelector('#view-message:not([hidden])', { timeout: STEP_MS });
  assert.match(await page.locator('#view-message').textContent(), /WebGL 2 is not available/);
  await waitState(page, (n) => window.__graspga.chartPoints === n, 13);
  const shown = await state(page);
  assert.equal(shown.webgl, false);
  assert.equal(shown.rendered, false);
  assert.ok((await page.locator('#run-list tbody tr').count()) >= 3);
  assert.ok((await page.locator('#grasp-list li').count()) > 0);
  await screenshot(page, '10-no-webgl');
  assert.deepEqual(errors, []);
  await page.context().close();
});

test('without /api/schema the start panel says so and the rest of the page works', { timeout: 45000 }, async () => {
  const { context, page, errors } = await openBrowser('no-schema');
  await context.route('**/api/schema', (route) => route.fulfill({ status: 404,
    contentType: 'application/json', body: JSON.stringify({ error: 'no such endpoint' }) }));
  const id = main.runs['duck-ga'];
  await page.goto(`${main.url}#run=${id}`);
  await page.waitForSelector('#start-fields .message.error', { timeout: STEP_MS });
  assert.match(await page.locator('#start-fields').textContent(),
    /No run form: GET \/api\/schema failed \(no such endpoint\)/);
  await page.waitForSelector(`#view[data-rendered="${id}"]`, { timeout: STEP_MS });
  await waitState(page, () => window.__graspga.serverAvailable === true);
  const shown = await state(page);
  assert.equal(shown.formFields, null);
  assert.equal(shown.contactCount, 4);
  assert.deepEqual(await formControls(page), []);
  assert.equal(await page.locator('#start-button').isDisabled(), true);
  assert.ok((await page.locator('#run-list tbody tr').count()) >= 3);
  await screenshot(page, '11-no-schema');
  // Chromium logs the refused request itself (once per retry); nothing else may be logged.
  assert.deepEqual(errors.filter((e) => !/Failed to load resource: .*404/.test(e)), []);
  await page.context().close();
});
