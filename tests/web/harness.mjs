// Helpers of the dashboard's browser tests: the real `sigel` CLI and `sigel serve` on a free
// loopback port with a temporary folder, and Debian's chromium driven by playwright-core.
import { spawn, execFile } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { promisify } from 'node:util';

const here = dirname(fileURLToPath(import.meta.url));
export const sourceDir = resolve(here, '..', '..');
export const sigel = process.env.SIGEL_BIN || join(sourceDir, 'build', 'release', 'sigel');
export const nodeModules = process.env.SIGEL_WEB_NODE_MODULES || join(sourceDir, 'build', 'release', 'web-npm', 'node_modules');
export const artifacts = process.env.SIGEL_WEB_ARTIFACTS || join(sourceDir, 'build', 'release', 'test-artifacts', 'web');
export const chromiumPath = process.env.SIGEL_CHROMIUM || '/usr/bin/chromium';

// why the suite cannot run here, or null
export function missing() {
  if (!existsSync(sigel)) return `no sigel binary at ${sigel} (build it first)`;
  if (!existsSync(chromiumPath)) return `no chromium at ${chromiumPath} (scripts/install-deps installs it)`;
  if (!existsSync(join(nodeModules, 'playwright-core'))) return `no playwright-core in ${nodeModules} (the sigel_web target installs it)`;
  return null;
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const execFileP = promisify(execFile);

export function tempDir(prefix = 'sigel-web-') {
  return mkdtempSync(join(tmpdir(), prefix));
}

export async function freePort() {
  return new Promise((res, rej) => {
    const s = createServer();
    s.unref();
    s.on('error', rej);
    s.listen(0, '127.0.0.1', () => { const { port } = s.address(); s.close(() => res(port)); });
  });
}

// A tiny experiment: quick on two cores, even under AddressSanitizer.
export function tinyExperiment(name, { runs = 1, generations = 6, population = 16, duration = 0.5, seed = 7, robot = 'quadruped' } = {}) {
  return `name = "${name}"
seed = ${seed}
runs = ${runs}

[robot]
model = "${robot}"
settle_time = 0.0

[simulation]
duration = ${duration.toFixed(1)}

[evolution]
population = ${population}
generations = ${generations}
min_length = 10
max_length = 60
`;
}

export async function cli(args, opts = {}) {
  const { stdout } = await execFileP(sigel, args, { maxBuffer: 64 << 20, timeout: opts.timeout || 180000, cwd: opts.cwd });
  return stdout;
}

// runs an experiment file with the CLI into dir; returns when it is done
export async function runExperiment(dir, toml, extra = []) {
  const path = `${dir}.toml`;
  writeFileSync(path, toml);
  await cli(['run', path, '--out', dir, '--threads', '1', '--force', ...extra]);
  return path;
}

// starts a CLI run in the background; returns the child process
export function startRun(dir, toml) {
  const path = `${dir}.toml`;
  writeFileSync(path, toml);
  const child = spawn(sigel, ['run', path, '--out', dir, '--threads', '1', '--force'], { stdio: ['ignore', 'pipe', 'pipe'] });
  child.stdout.on('data', () => {});
  child.stderr.on('data', () => {});
  child.done = new Promise((res) => child.on('exit', (code) => res(code)));
  return child;
}

export async function status(dir) {
  return JSON.parse(await cli(['status', dir, '--json']));
}

export async function waitFor(what, fn, { timeout = 60000, interval = 200 } = {}) {
  const end = Date.now() + timeout;
  let last;
  for (;;) {
    try {
      last = await fn();
      if (last) return last;
    } catch (err) { last = err; }
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}${last instanceof Error ? `: ${last.message}` : ''}`);
    await sleep(interval);
  }
}

// `sigel serve DIR… --port P --experiments FOLDER [--host H]`; resolves once it answers.
export async function startServer({ dirs = [], experiments, host = '127.0.0.1', extra = [] } = {}) {
  const port = await freePort();
  const args = ['serve', ...dirs, '--host', host, '--port', String(port)];
  if (experiments) args.push('--experiments', experiments);
  args.push(...extra);
  const child = spawn(sigel, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let output = '';
  child.stdout.on('data', (d) => { output += d; });
  child.stderr.on('data', (d) => { output += d; });
  let exited = null;
  child.on('exit', (code) => { exited = code; });
  const base = `http://${host === '0.0.0.0' ? '127.0.0.1' : host}:${port}`;
  const server = { child, port, host, base, get output() { return output; }, token: null };
  await waitFor(`sigel serve on ${base} (output: ${output.slice(-400)})`, async () => {
    if (exited !== null) throw new Error(`sigel serve exited with ${exited}: ${output.slice(-2000)}`);
    // a whole line only: the pipe may deliver the token in pieces
    const m = output.match(/token[=:\s]+([A-Za-z0-9_-]{8,})\r?\n/i);
    if (m) server.token = m[1];
    const res = await fetch(`${base}/api/experiments`, { headers: server.token ? { Authorization: `Bearer ${server.token}` } : {} });
    // a server that wants a token answers 401 until its token line has come through the pipe
    return res.status === 200;
  }, { timeout: 30000 });
  server.api = async (path, init = {}) => {
    const headers = Object.assign({}, init.headers || {});
    if (server.token) headers.Authorization = `Bearer ${server.token}`;
    if (init.body && typeof init.body !== 'string') { init.body = JSON.stringify(init.body); headers['Content-Type'] = 'application/json'; }
    const res = await fetch(base + path, { ...init, headers });
    const text = await res.text();
    let body = text;
    try { body = JSON.parse(text); } catch { /* text */ }
    return { status: res.status, body };
  };
  server.stop = async () => {
    if (exited !== null) return;
    child.kill('SIGTERM');
    const t = setTimeout(() => child.kill('SIGKILL'), 5000);
    await new Promise((r) => child.on('exit', r));
    clearTimeout(t);
  };
  return server;
}

export async function launchBrowser() {
  const { chromium } = await import(pathToFileURL(join(nodeModules, 'playwright-core', 'index.mjs')).href);
  return chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    // CI runs as root; software WebGL (SwiftShader) for the replay
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--disable-dev-shm-usage'],
  });
}

// A page that fails the test on any page error and keeps its console for the report.
export async function newPage(browser, t) {
  const context = await browser.newContext({ viewport: { width: 1360, height: 860 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  page.errors = [];
  page.on('pageerror', (e) => page.errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') page.errors.push(`console: ${m.text()}`); });
  if (t) t.after?.(() => context.close());
  return page;
}

export async function screenshot(page, name, opts = {}) {
  mkdirSync(artifacts, { recursive: true });
  const path = join(artifacts, `${name}.png`);
  if (opts.fullPage) await page.evaluate(() => window.scrollTo(0, 0));
  const buf = await (opts.element ? page.locator(opts.element).screenshot({ path }) : page.screenshot({ path, fullPage: !!opts.fullPage, clip: opts.clip }));
  return { path, buf };
}

// Decodes a PNG (a screenshot) in the page and measures it: distinct colours and brightness spread;
// with a second PNG, the share of pixels that differ.
export async function pixelStats(page, png, other) {
  return page.evaluate(async ([a, b]) => {
    async function load(b64) {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width; c.height = img.height;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, c.width, c.height);
    }
    const A = await load(a);
    const colours = new Set();
    let sum = 0; let sum2 = 0;
    const n = A.width * A.height;
    for (let i = 0; i < A.data.length; i += 4) {
      const y = 0.299 * A.data[i] + 0.587 * A.data[i + 1] + 0.114 * A.data[i + 2];
      sum += y; sum2 += y * y;
      if (colours.size < 5000) colours.add((A.data[i] << 16) | (A.data[i + 1] << 8) | A.data[i + 2]);
    }
    const out = { width: A.width, height: A.height, colours: colours.size, stddev: Math.sqrt(Math.max(0, sum2 / n - (sum / n) ** 2)) };
    if (b) {
      const B = await load(b);
      let diff = 0;
      if (B.width === A.width && B.height === A.height) {
        for (let i = 0; i < A.data.length; i += 4) {
          if (Math.abs(A.data[i] - B.data[i]) + Math.abs(A.data[i + 1] - B.data[i + 1]) + Math.abs(A.data[i + 2] - B.data[i + 2]) > 24) diff++;
        }
      } else diff = n;
      out.changed = diff / n;
    }
    return out;
  }, [png.toString('base64'), other ? other.toString('base64') : null]);
}

export function cleanup(dir) {
  if (process.env.SIGEL_WEB_KEEP) return;
  rmSync(dir, { recursive: true, force: true });
}
