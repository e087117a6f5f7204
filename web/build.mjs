// Bundles the dashboard: node build.mjs OUTDIR [NODE_MODULES_DIR]. Writes OUTDIR/index.html and
// OUTDIR/assets/{main.js,main.css}. Used by the CMake target sigel_web.
import { copyFileSync, mkdirSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = resolve(process.argv[2] || join(here, 'dist'));
// the packages live where `npm ci` put them (the build tree), not beside this file
const modules = resolve(process.argv[3] || join(here, 'node_modules'));
const { build } = createRequire(join(modules, 'package.json'))('esbuild');
const nodePaths = [modules];

rmSync(join(out, 'assets'), { recursive: true, force: true });
mkdirSync(join(out, 'assets'), { recursive: true });
await build({
  entryPoints: { main: join(here, 'src', 'main.js') },
  bundle: true,
  format: 'esm',
  splitting: true,
  chunkNames: '[name]-[hash]',
  target: ['es2020'],
  minify: true,
  sourcemap: false,
  legalComments: 'linked',
  outdir: join(out, 'assets'),
  nodePaths,
  logLevel: 'warning',
});
copyFileSync(join(here, 'src', 'index.html'), join(out, 'index.html'));
console.log(`sigel_web: wrote ${out}/index.html and assets/`);
