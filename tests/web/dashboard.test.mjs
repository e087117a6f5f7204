// End-to-end tests of the dashboard: the real `sigel serve` and `sigel` CLI, Debian's chromium.
// Screenshots go to the build tree's test-artifacts/web/ (docs/images/ holds copies).
import { test, describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  missing, tempDir, tinyExperiment, runExperiment, startRun, status, startServer, launchBrowser, newPage,
  screenshot, pixelStats, waitFor, cleanup, cli, sleep,
} from './harness.mjs';

const why = missing();

// a program that swings every leg of the quadruped back and forth: something in the
// population always moves
const twitch = `# swing all legs
LOAD 0,120
LOAD 1,0
MOVE 1
LOAD 1,2
MOVE 1
LOAD 1,4
MOVE 1
LOAD 1,6
MOVE 1
LOAD 0,-120
LOAD 1,0
MOVE 1
LOAD 1,2
MOVE 1
LOAD 1,4
MOVE 1
LOAD 1,6
MOVE 1
`;

describe('dashboard', { skip: why || false }, () => {
  let tmp; let server; let browser; let walkDir;

  before(async () => {
    tmp = tempDir();
    walkDir = join(tmp, 'walk-crossover');
    writeFileSync(join(tmp, 'twitch.txt'), twitch);
    const seeded = `
[init]
import = "twitch.txt"
import_fraction = 0.25
`;
    // two small finished experiments, side by side on the Watch page (the paper's Figure 3)
    const crossover = tinyExperiment('walk-crossover', { runs: 2, generations: 10, duration: 1.0, seed: 11 }) + seeded;
    const mutation = tinyExperiment('walk-mutation', { runs: 2, generations: 10, duration: 1.0, seed: 11 })
      .replace('max_length = 60\n', 'max_length = 60\nreproduction = 15\nmutation = 80\ncrossover = 5\n') + seeded;
    await Promise.all([runExperiment(walkDir, crossover), runExperiment(join(tmp, 'walk-mutation'), mutation)]);
    server = await startServer({ dirs: [walkDir, join(tmp, 'walk-mutation')], experiments: join(tmp, 'created') });
    browser = await launchBrowser();
  });

  after(async () => {
    if (browser) await browser.close();
    if (server) await server.stop();
    if (tmp) cleanup(tmp);
  });

  test('the page loads: experiments with their status and fitness curves', async (t) => {
    const page = await newPage(browser, t);
    await page.goto(`${server.base}/#/watch`);
    const row = page.locator('#experiments tr[data-id="walk-crossover"]');
    await row.waitFor();
    assert.equal(await row.locator('[data-status]').getAttribute('data-status'), 'finished');
    assert.match(await row.innerText(), /10 \/ 10/);
    await page.locator('#experiments tr[data-id="walk-mutation"]').waitFor();
    // both experiments on one chart: 11 generations each
    await page.waitForFunction(() => Number(document.querySelector('#fitness-chart')?.dataset.points) >= 22);
    assert.equal(await page.locator('#fitness-chart').getAttribute('data-series'), '2');
    await page.locator('#live.on').waitFor();
    await screenshot(page, 'watch');
    assert.doesNotMatch(await page.locator('#view').innerText(), /\bnull\b|undefined|NaN/);
    await screenshot(page, 'fitness-curves', { element: '#fitness-card' });
    assert.deepEqual(page.errors, []);
  });

  test('a chart gains points while a small run is in progress', async (t) => {
    const dir = join(tmp, 'live');
    const run = startRun(dir, tinyExperiment('live', { runs: 1, generations: 80, duration: 1.0, seed: 3 }));
    t.after(() => run.kill('SIGTERM'));
    // the store exists once generation 0 is stored; then a second server watches it
    await waitFor('generation 0 of the live run', async () => (await status(dir)).runs[0].generation >= 0, { timeout: 60000, interval: 300 });
    const live = await startServer({ dirs: [dir] });
    t.after(() => live.stop());
    const page = await newPage(browser, t);
    await page.goto(`${live.base}/#/watch?sel=live`);
    await page.locator('#experiments tr[data-id="live"]').waitFor();
    const points = () => page.evaluate(() => Number(document.querySelector('#fitness-chart')?.dataset.points || 0));
    await page.waitForFunction(() => Number(document.querySelector('#fitness-chart')?.dataset.points) >= 1);
    const first = await points();
    await page.waitForFunction((n) => Number(document.querySelector('#fitness-chart')?.dataset.points) > n + 1, first, { timeout: 60000 });
    assert.equal(run.exitCode, null, 'the run was still in progress');
    assert.equal(await page.locator('#experiments tr[data-id="live"] [data-status]').getAttribute('data-status'), 'running');
    await screenshot(page, 'watch-live');
    assert.deepEqual(page.errors, []);
  });

  test('browse: population by generation and sort key; an individual with introns, parents, lineage', async (t) => {
    const page = await newPage(browser, t);
    await page.goto(`${server.base}/#/browse/walk-crossover/0?sort=fitness&order=desc`);
    const rows = page.locator('#population tbody tr');
    await rows.first().waitFor();
    assert.equal(await rows.count(), 16);
    await screenshot(page, 'population', { fullPage: true });
    // sort by length
    await page.locator('#population th[data-sort="length"]').click();
    await page.waitForURL(/sort=length/);
    await page.locator('#population tbody tr').first().waitFor();
    const lengths = await page.locator('#population tbody tr td:nth-child(5)').allInnerTexts();
    const sorted = [...lengths].map(Number).sort((a, b) => b - a);
    assert.deepEqual(lengths.map(Number), sorted);
    // generation 0
    await page.selectOption('#generation', '0');
    await page.waitForURL(/generation=0/);
    await page.locator('#population tbody tr').first().waitFor();
    assert.match(await page.locator('.meta').first().innerText(), /generation 0/);
    // an individual made by variation: program, parents, lineage
    await page.goto(`${server.base}/#/browse/walk-crossover/0?sort=fitness&order=desc`);
    await page.locator('#population tbody tr').first().waitFor();
    const withParents = page.locator('#population tbody tr:has(td:nth-child(9) a)').first();
    await withParents.locator('td:nth-child(3) a').click();
    await page.locator('#program li').first().waitFor();
    assert.ok(await page.locator('#program li').count() >= 10);
    assert.ok(await page.locator('#program li.effective').count() >= 1);
    assert.ok(await page.locator('#lineage tbody tr').count() >= 1);
    const download = page.locator('a[download$=".txt"]');
    const href = await download.getAttribute('href');
    const res = await fetch(server.base + href);
    assert.equal(res.status, 200);
    assert.match(await res.text(), /MOVE|SENSE|LOAD|ADD|COPY/);
    await screenshot(page, 'individual', { fullPage: true });
    assert.doesNotMatch(await page.locator('#view').innerText(), /\bnull\b|undefined|NaN/);
    assert.deepEqual(page.errors, []);
  });

  test('replay: a non-blank 3D picture that changes between frames, with traces', async (t) => {
    const pop = await server.api('/api/experiments/walk-crossover/runs/0/population?sort=fitness&order=desc');
    assert.equal(pop.status, 200);
    const best = pop.body.individuals[0];
    const page = await newPage(browser, t);
    await page.goto(`${server.base}/#/replay/walk-crossover/0/${best.id}?duration=2`);
    await page.locator('#replay-stage[data-ready="1"]').waitFor({ timeout: 60000 });
    await sleep(300);
    const a = await screenshot(page, 'replay-frame-0', { element: '#replay-stage' });
    const frames = Number(await page.locator('#replay-slider').getAttribute('max')) + 1;
    assert.ok(frames >= 30, `frames: ${frames}`);
    await page.locator('#replay-slider').evaluate((el, v) => { el.value = v; el.dispatchEvent(new Event('input')); }, Math.floor(frames * 0.7));
    await page.waitForFunction(() => Number(document.querySelector('#replay-stage').dataset.frame) > 0);
    await sleep(200);
    const b = await screenshot(page, 'replay-frame-later', { element: '#replay-stage' });
    const s = await pixelStats(page, a.buf, b.buf);
    t.diagnostic(`replay pixels: ${JSON.stringify(s)}`);
    assert.ok(s.colours > 100 && s.stddev > 8, `the canvas is not blank: ${JSON.stringify(s)}`);
    assert.ok(s.changed > 0.003, `the picture changes between frames: ${JSON.stringify(s)}`);
    // play, pause and step work
    await page.locator('#replay-slider').evaluate((el) => { el.value = 0; el.dispatchEvent(new Event('input')); });
    await page.locator('#replay-play').click();
    // playing advances on animation frames, which a loaded machine may deliver late: wait for one
    // rather than for a fixed time (a fixed 600 ms made this test fail now and then)
    await page.waitForFunction(() => Number(document.querySelector('#replay-stage').dataset.frame) > 0, null, { timeout: 30000 });
    // pause, unless a stalled browser let the 2 s replay play to its end meanwhile: the button
    // toggles, and play from the end starts again at frame 0. Checked and clicked in one turn of
    // the page's event loop, so that no animation frame comes in between.
    await page.evaluate(() => {
      const play = document.querySelector('#replay-play');
      if (play.textContent.includes('Pause')) play.click();
    });
    const f1 = Number(await page.locator('#replay-stage').getAttribute('data-frame'));
    assert.ok(f1 > 0, `playing moved on: frame ${f1}`);
    await page.locator('#replay-step').click();
    assert.equal(Number(await page.locator('#replay-stage').getAttribute('data-frame')), Math.min(frames - 1, f1 + 1));
    assert.ok(await page.locator('#sense-chart canvas').count() >= 1);
    assert.ok(await page.locator('#move-chart canvas').count() >= 1);
    assert.match(await page.locator('#video-link').getAttribute('href'), /video\.mp4/);
    await page.locator('#replay-slider').evaluate((el, v) => { el.value = v; el.dispatchEvent(new Event('input')); }, Math.floor(frames * 0.5));
    await sleep(200);
    await screenshot(page, 'replay');
    await screenshot(page, 'replay-card', { element: '#replay-card' });
    assert.deepEqual(page.errors, []);
  });

  // a small robot with every geom type the replay draws; its mesh is given inline (MuJoCo takes
  // the convex hull of the vertices), so the test needs no model files
  const allGeoms = `<mujoco model="allgeoms">
  <compiler autolimits="true"/>
  <asset>
    <mesh name="hull" vertex="-0.15 -0.1 -0.03  0.15 -0.1 -0.03  0.15 0.1 -0.03  -0.15 0.1 -0.03  -0.1 -0.06 0.05  0.1 -0.06 0.05  0.1 0.06 0.05  -0.1 0.06 0.05"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" rgba="0.8 0.85 0.9 1"/>
    <body name="torso" pos="0 0 0.2">
      <freejoint/>
      <geom type="mesh" mesh="hull" rgba="0.3 0.5 0.8 1"/>
      <geom type="sphere" size="0.04" pos="0.17 0 0.02" rgba="0.9 0.8 0.2 1"/>
      <geom type="box" size="0.03 0.03 0.02" pos="-0.16 0 0.03" rgba="0.8 0.3 0.3 1"/>
      <body name="front" pos="0.12 0 -0.03">
        <joint name="front_hip" type="hinge" axis="0 1 0" range="-1 1"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.12" size="0.02" rgba="0.9 0.6 0.3 1"/>
        <geom type="ellipsoid" size="0.04 0.05 0.015" pos="0 0 -0.13" rgba="0.4 0.4 0.4 1"/>
      </body>
      <body name="back" pos="-0.12 0 -0.03">
        <joint name="back_hip" type="hinge" axis="0 1 0" range="-1 1"/>
        <geom type="cylinder" fromto="0 0 0 0 0 -0.12" size="0.02" rgba="0.9 0.6 0.3 1"/>
        <geom type="ellipsoid" size="0.04 0.05 0.015" pos="0 0 -0.13" rgba="0.4 0.4 0.4 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="front_hip" ctrlrange="-1 1"/>
    <motor joint="back_hip" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
`;
  test('replay draws every geom type: plane, sphere, capsule, ellipsoid, cylinder, box, mesh', async (t) => {
    const model = join(tmp, 'allgeoms.xml');
    writeFileSync(model, allGeoms);
    const dir = join(tmp, 'allgeoms');
    await runExperiment(dir, tinyExperiment('allgeoms', { runs: 1, generations: 1, population: 4, duration: 0.5, robot: model }));
    const served = await startServer({ dirs: [dir] });
    t.after(() => served.stop());
    const pop = await served.api('/api/experiments/allgeoms/runs/0/population?sort=fitness&order=desc');
    const iid = pop.body.individuals[0].id;
    const page = await newPage(browser, t);
    await page.goto(`${served.base}/#/replay/allgeoms/0/${iid}?duration=1`);
    await page.locator('#replay-stage[data-ready="1"]').waitFor({ timeout: 60000 });
    const types = JSON.parse(await page.locator('#replay-stage').getAttribute('data-types'));
    for (const type of ['plane', 'sphere', 'capsule', 'ellipsoid', 'cylinder', 'box', 'mesh']) {
      assert.ok(types[type] >= 1, `a ${type} is drawn: ${JSON.stringify(types)}`);
    }
    await sleep(300);
    const a = await screenshot(page, 'replay-all-geoms', { element: '#replay-stage' });
    const s = await pixelStats(page, a.buf);
    assert.ok(s.colours > 100 && s.stddev > 8, `the canvas is not blank: ${JSON.stringify(s)}`);
    assert.deepEqual(page.errors, []);
  });

  test('steer: a broken program upload and an invalid value show their errors next to the field', async (t) => {
    const page = await newPage(browser, t);
    await page.goto(`${server.base}/#/steer`);
    await page.locator('#experiment-form input[name="evolution.population"]').waitFor();
    await page.locator('#seed-files').setInputFiles({ name: 'broken.txt', mimeType: 'text/plain', buffer: Buffer.from('ADD 1,2\nFROB 3,4\nMOVE 1\n') });
    const seedError = page.locator('#seed-error');
    await page.waitForFunction(() => document.querySelector('#seed-error').textContent.length > 0);
    const text = await seedError.innerText();
    assert.match(text, /broken\.txt/);
    assert.match(text, /line 2/);
    // an out-of-range value: the error is next to its field
    await page.locator('#experiment-form input[name="evolution.population"]').fill('0');
    const fieldError = page.locator('.field-error[data-field="evolution.population"]');
    await page.waitForFunction(() => document.querySelector('.field-error[data-field="evolution.population"]').textContent.length > 0);
    assert.match(await fieldError.innerText(), /2\.\.|population/);
    assert.match(await page.locator('#toml-preview').innerText(), /population = 0/);
    await screenshot(page, 'steer-errors', { fullPage: true });
    await screenshot(page, 'steer-errors-top', { fullPage: true, clip: { x: 0, y: 0, width: 1360, height: 1080 } });
    await screenshot(page, 'steer-errors-form', { element: '#experiment-form fieldset[data-section="evolution"]' });
    // a value the server cannot read as the key's type: the error is next to its field too, and
    // there is no experiment file to show
    await page.locator('#experiment-form input[name="evolution.population"]').fill('12a');
    await page.waitForFunction(() => /expected an integer/.test(document.querySelector('.field-error[data-field="evolution.population"]').textContent));
    assert.equal(await page.locator('#toml-preview').innerText(), '');
    await screenshot(page, 'steer-type-error', { fullPage: true, clip: { x: 0, y: 0, width: 1360, height: 1080 } });
    // the upload's error stays while the form is checked, until the next upload
    assert.match(await seedError.innerText(), /broken\.txt/);
    // a good program is accepted as a seed
    await page.locator('#seed-files').setInputFiles({ name: 'good.txt', mimeType: 'text/plain', buffer: Buffer.from(twitch) });
    await page.locator('#seed-list li:has-text("good.txt")').waitFor();
    assert.deepEqual(page.errors.filter((e) => !/status of 400/.test(e)), []);
  });

  test('steer: a key type the page does not know is an error at its key, not a guess', async (t) => {
    const page = await newPage(browser, t);
    // a server newer than the page: one key of a type this page was not built for
    await page.route('**/api/schema', async (route) => {
      const res = await route.fetch();
      const schema = await res.json();
      const evolution = schema.sections.find((sec) => sec.name === 'evolution');
      evolution.keys.find((k) => k.key === 'population').type = 'int';
      await route.fulfill({ response: res, json: schema });
    });
    await page.goto(`${server.base}/#/steer`);
    const row = page.locator('#experiment-form .field[data-field="evolution.population"]');
    await row.locator('.schema-error').waitFor();
    assert.match(await row.innerText(), /"int" for evolution\.population/);
    assert.equal(await row.locator('input').count(), 0);
    assert.match(await page.locator('#schema-error').innerText(), /evolution\.population/);
    await screenshot(page, 'steer-unknown-type', { element: '#experiment-form fieldset[data-section="evolution"]' });
    // the rest of the form still works, without that key
    await page.waitForFunction(() => document.querySelector('#check-summary').classList.contains('ok'));
    assert.doesNotMatch(await page.locator('#toml-preview').innerText(), /population/);
    assert.deepEqual(page.errors, []);
  });

  test('steer: create, start, stop and resume an experiment; the same digest as the CLI', async (t) => {
    const page = await newPage(browser, t);
    await page.goto(`${server.base}/#/steer`);
    const form = page.locator('#experiment-form');
    await form.locator('input[name="evolution.population"]').waitFor();
    const set = async (name, value) => form.locator(`[name="${name}"]`).fill(value);
    await set('name', 'steered');
    await set('seed', '5');
    await set('robot.settle_time', '0');
    await set('simulation.duration', '0.5');
    await set('evolution.population', '16');
    await set('evolution.generations', '40');
    await set('evolution.min_length', '10');
    await set('evolution.max_length', '60');
    await page.waitForFunction(() => document.querySelector('#check-summary').classList.contains('ok') && /generations = 40/.test(document.querySelector('#toml-preview').textContent));
    await screenshot(page, 'steer', { fullPage: true });
    await page.locator('#create').click();
    const row = page.locator('#mine tr[data-id]').filter({ hasText: 'steered' });
    await row.waitFor();
    const id = await row.getAttribute('data-id');
    const info = async () => (await server.api(`/api/experiments/${id}`)).body;
    assert.equal((await info()).status, 'new');

    await row.locator('[data-action="start"]').click();
    await waitFor('the steered run to store generation 1', async () => {
      const e = await info();
      return e.status === 'running' && e.generation >= 1;
    }, { timeout: 60000, interval: 100 });
    await row.locator('[data-action="stop"]').click();
    const stopped = await waitFor('the steered run to stop', async () => { const e = await info(); return e.status === 'stopped' ? e : null; }, { timeout: 60000 });
    assert.ok(stopped.generation < 40, `stopped before the end: generation ${stopped.generation}`);
    await row.locator('[data-action="resume"]').waitFor();
    await row.locator('[data-action="resume"]').click();
    const done = await waitFor('the steered run to finish', async () => { const e = await info(); return e.status === 'finished' ? e : null; }, { timeout: 180000, interval: 300 });
    await page.locator('#mine tr[data-id] [data-status="finished"]').first().waitFor();
    await page.goto(`${server.base}/#/experiment/${encodeURIComponent(id)}`);
    await page.waitForFunction(() => Number(document.querySelector('#fitness-chart')?.dataset.points) >= 41);
    assert.match(await page.locator('#runs tbody').innerText(), /finished/);
    await screenshot(page, 'experiment', { fullPage: true });
    assert.doesNotMatch(await page.locator('#view').innerText(), /\bnull\b|undefined|NaN/);
    // a run's seed is 64 bits, sent as a string of its digits, shown as it is
    assert.match(done.runs[0].seed, /^\d+$/);
    assert.ok(BigInt(done.runs[0].seed) > BigInt(Number.MAX_SAFE_INTEGER), `seed ${done.runs[0].seed} is past 2^53`);
    assert.match(await page.locator('#runs tbody').innerText(), new RegExp(`\\b${done.runs[0].seed}\\b`));

    // the same experiment by the CLI
    const cliDir = join(tmp, 'steered-cli');
    writeFileSync(`${cliDir}.toml`, done.source);
    await cli(['run', `${cliDir}.toml`, '--out', cliDir, '--threads', '2', '--force']);
    const a = await status(done.dir);
    const b = await status(cliDir);
    assert.deepEqual(a.runs.map((r) => [r.generation, r.digest]), b.runs.map((r) => [r.generation, r.digest]));
    t.diagnostic(`digest ${a.runs.map((r) => r.digest).join(',')} (stopped at generation ${stopped.generation})`);
    assert.deepEqual(page.errors, []);
  });

  test('steer: seed a new experiment with individuals picked on another run\'s population page', async (t) => {
    const page = await newPage(browser, t);
    await page.goto(`${server.base}/#/browse/walk-crossover/0?sort=fitness&order=desc`);
    const rows = page.locator('#population tbody tr');
    await rows.first().waitFor();
    const picked = [await rows.nth(0).getAttribute('data-iid'), await rows.nth(1).getAttribute('data-iid')];
    await rows.nth(0).locator('input[type=checkbox]').check();
    await rows.nth(1).locator('input[type=checkbox]').check();
    await page.goto(`${server.base}/#/steer`);
    const form = page.locator('#experiment-form');
    await form.locator('input[name="evolution.population"]').waitFor();
    for (const iid of picked) await page.locator(`#seed-list li:has-text("walk-crossover run 0 #${iid}")`).waitFor();
    await form.locator('[name="name"]').fill('seeded');
    await form.locator('[name="robot.settle_time"]').fill('0');
    await form.locator('[name="simulation.duration"]').fill('0.5');
    await form.locator('[name="evolution.population"]').fill('8');
    await form.locator('[name="evolution.generations"]').fill('1');
    await form.locator('[name="evolution.min_length"]').fill('10');
    await form.locator('[name="evolution.max_length"]').fill('60');
    await page.waitForFunction(() => document.querySelector('#check-summary').classList.contains('ok') && /generations = 1\n/.test(document.querySelector('#toml-preview').textContent));
    await page.locator('#create').click();
    const row = page.locator('#mine tr[data-id]').filter({ hasText: 'seeded' });
    await row.waitFor();
    const id = await row.getAttribute('data-id');
    // the picks are used up
    await page.locator('#seed-list li.empty').waitFor();
    await row.locator('[data-action="start"]').click();
    await waitFor('the seeded run to finish', async () => (await server.api(`/api/experiments/${id}`)).body.status === 'finished', { timeout: 120000, interval: 300 });
    const pop = await server.api(`/api/experiments/${id}/runs/0/population?generation=0`);
    assert.equal(pop.status, 200);
    const imported = pop.body.individuals.filter((i) => i.origin === 'imported');
    assert.ok(imported.length >= 2, `generation 0 holds the picked individuals: ${JSON.stringify(pop.body.individuals.map((i) => i.origin))}`);
    assert.deepEqual(page.errors, []);
  });

  test('a token from the URL goes on every request and on the event stream', async (t) => {
    // a host other than loopback makes the server require a token (it has no flag to ask for
    // one on loopback); the test still talks to it through 127.0.0.1 only
    const guarded = await startServer({ dirs: [walkDir], host: '0.0.0.0' });
    t.after(() => guarded.stop());
    assert.ok(guarded.token, `sigel serve printed a token: ${guarded.output.slice(0, 300)}`);
    const bare = await fetch(`${guarded.base}/api/experiments`);
    assert.equal(bare.status, 401);
    const page = await newPage(browser, t);
    await page.goto(`${guarded.base}/?token=${guarded.token}#/watch`);
    await page.locator('#experiments tr[data-id="walk-crossover"]').waitFor();
    await page.locator('#live.on').waitFor();
    await page.waitForFunction(() => Number(document.querySelector('#fitness-chart')?.dataset.points) >= 11);
    assert.deepEqual(page.errors, []);
  });
});
