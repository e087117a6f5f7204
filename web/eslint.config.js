// ESLint (flat config) for the dashboard's JavaScript: `npm run lint` (lint.mjs), which the ctest
// test sigel_web_lint runs. The packages are where npm put them: web/node_modules after an `npm
// install` here, or the build tree's (SIGEL_WEB_NODE_MODULES, as lint.mjs sets it), as build.mjs
// finds esbuild.
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const modules = resolve(process.env.SIGEL_WEB_NODE_MODULES || join(here, 'node_modules'));
const require = createRequire(join(modules, 'package.json'));
const js = require('@eslint/js');
const globals = require('globals');

export default [
  { ignores: ['dist/', 'node_modules/'] },
  js.configs.recommended,
  {
    linterOptions: { reportUnusedDisableDirectives: 'error' },
    rules: {
      eqeqeq: 'error',
      'no-var': 'error',
      'prefer-const': 'error',
      'no-shadow': 'error',
      'no-unused-vars': ['error', { caughtErrors: 'none' }],
    },
  },
  // the page: a browser module bundled by esbuild
  { files: ['src/**/*.js'], languageOptions: { globals: globals.browser } },
  // the build and this file run in node
  { files: ['*.js', '*.mjs'], languageOptions: { globals: globals.node } },
];
