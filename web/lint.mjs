// Holds the dashboard's JavaScript to its ESLint (eslint.config.js) and Prettier (.prettierrc)
// configuration: node lint.mjs [NODE_MODULES_DIR] [--fix]. Used by `npm run lint` (`npm run
// format` fixes) and by the ctest test sigel_web_lint, which gives the build tree's packages
// (where `npm ci` put them, as for build.mjs). Exits 1 on a finding, 77 (ctest's skip) where the
// packages are not installed.
import { existsSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const SKIP = 77;
const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const fix = args.includes('--fix');
const given = args.find((a) => a !== '--fix');
// without one given: an `npm install` here, else the release build's
const found = [join(here, 'node_modules'), join(here, '..', 'build', 'release', 'web-npm', 'node_modules')].find(
  (dir) => existsSync(dir),
);
const modules = resolve(given || process.env.SIGEL_WEB_NODE_MODULES || found || join(here, 'node_modules'));
// what is checked: the page's JavaScript and the scripts beside it (not its HTML and CSS)
const files = ['src/**/*.js', '*.js', '*.mjs'];

const eslint = join(modules, 'eslint', 'bin', 'eslint.js');
const prettier = join(modules, 'prettier', 'bin', 'prettier.cjs');
const needed = { eslint, prettier, '@eslint/js': join(modules, '@eslint', 'js'), globals: join(modules, 'globals') };
const missing = Object.keys(needed).filter((name) => !existsSync(needed[name]));
if (missing.length) {
  console.log(
    `sigel_web_lint: skipped: ${missing.join(', ')} not in ${modules} (npm ci in web/, or build the target sigel_web)`,
  );
  process.exit(SKIP);
}

function run(name, script, scriptArgs) {
  const r = spawnSync(process.execPath, [script, ...scriptArgs], {
    cwd: here,
    stdio: 'inherit',
    env: { ...process.env, SIGEL_WEB_NODE_MODULES: modules },
  });
  if (r.error) throw r.error;
  if (r.status !== 0) console.log(`sigel_web_lint: ${name} failed (exit ${r.status})`);
  return r.status === 0;
}

const linted = run('eslint', eslint, ['--max-warnings', '0', ...(fix ? ['--fix'] : []), ...files]);
const formatted = run('prettier', prettier, [fix ? '--write' : '--check', '--log-level', 'warn', ...files]);
if (!linted || !formatted) process.exit(1);
console.log(`sigel_web_lint: eslint and prettier --check: ${files.join(' ')} clean`);
