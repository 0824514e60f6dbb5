// End to end: the built viewer (web/dist) in Debian's headless Chromium against a real
// `graspga serve` (test/serve_fixture.py) over a database of real graspga-offline runs, with
// client/python/tests/fake_plan.py as the plan command. Fails on any console error; waits for
// the page's data-rendered signal; checks the data contract (window.__graspga against the API,
// the start form against GET /api/schema) and the pixels; screenshots go to
// $GRASPGA_WEB_ARTIFACTS (default web/test-artifacts/).
//
//   GRASPGA_PYTHONPATH=build/python node --test test/e2e.test.mjs     (from web/, after npm run build)

import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { randomUUID } from 'node:crypto';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { createInterface } from 'node:readline';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { countPixels, decodePng } from './png.js';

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
    if (message.type() === 'error') errors.push(`console: ${message.text()}`);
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
  assert.equal(rows.length, 3);
  assert.match(rows.find((r) => r.startsWith(String(main.runs['duck-random']))), /duck\s*random\s*succeeded/);
  assert.equal((await state(page)).runCount, 3);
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
  assert.deepEqual(named.get('object').options, schema.objects, 'object: options are /api/schema objects');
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
  assert.equal(new URL(page.url()).hash, `#run=${main.runs['duck-ga']}&compare=${other}`);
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
  assert.equal(await page.locator('#run-list tbody tr').count(), 3);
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
