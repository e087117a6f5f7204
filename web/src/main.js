// The sigel dashboard: one page, hash routes.
import './style.css';
import { h, clear, notify } from './util.js';
import { onEvent } from './api.js';
import { watchView, experimentView } from './watch.js';
import { browseView, individualView } from './browse.js';
import { steerView } from './steer.js';

const routes = [
  [/^\/?$/, watchView, 'watch'],
  [/^\/watch$/, watchView, 'watch'],
  [/^\/experiment\/([^/]+)$/, experimentView, 'watch'],
  [/^\/browse\/([^/]+)\/(\d+)$/, browseView, 'browse'],
  [/^\/individual\/([^/]+)\/(\d+)\/(\d+)$/, individualView, 'browse'],
  // three.js is loaded only for the replay
  [/^\/replay\/([^/]+)\/(\d+)\/(\d+)$/, async (...a) => (await import('./replay.js')).replayView(...a), 'replay'],
  [/^\/steer$/, steerView, 'steer'],
];

let cleanup = null;
let generation = 0;

async function route() {
  const hash = location.hash.replace(/^#/, '') || '/';
  const [path, query] = hash.split('?');
  const params = new URLSearchParams(query || '');
  const main = document.getElementById('view');
  if (cleanup) {
    try {
      cleanup();
    } catch {
      /* ignore */
    }
    cleanup = null;
  }
  clear(main);
  const my = ++generation;
  for (const [re, view, tab] of routes) {
    const m = path.match(re);
    if (!m) continue;
    if (tab === 'browse' || tab === 'replay') localStorage.setItem(`sigel.last.${tab}`, `#${hash}`);
    document.querySelectorAll('nav a[data-tab]').forEach((a) => {
      a.classList.toggle('active', a.dataset.tab === tab);
      const last = localStorage.getItem(`sigel.last.${a.dataset.tab}`);
      if (last && (a.dataset.tab === 'browse' || a.dataset.tab === 'replay')) a.href = last;
    });
    document.body.dataset.view = tab;
    main.dataset.loading = '1';
    try {
      const c = await view(main, params, ...m.slice(1).map(decodeURIComponent));
      if (my === generation) cleanup = c || null;
      else if (c) c();
    } catch (err) {
      if (my === generation)
        main.append(
          h('section', { class: 'card error-card' }, h('h2', {}, 'Could not load this page'), h('p', {}, err.message)),
        );
    } finally {
      if (my === generation) delete main.dataset.loading;
    }
    return;
  }
  main.append(
    h(
      'section',
      { class: 'card' },
      h('h2', {}, 'Not found'),
      h('p', {}, h('a', { href: '#/watch' }, 'Back to the experiments')),
    ),
  );
}

function shell() {
  const live = h('span', { class: 'live', id: 'live', title: 'live updates (server-sent events)' }, '● connecting');
  document.body.append(
    h(
      'header',
      {},
      h('a', { class: 'brand', href: '#/watch' }, h('span', { class: 'logo' }, 'σ'), 'sigel'),
      h(
        'nav',
        {},
        h('a', { href: '#/watch', 'data-tab': 'watch' }, 'Watch'),
        h(
          'a',
          { href: '#/watch', 'data-tab': 'browse', title: "open an experiment's population from Watch" },
          'Browse',
        ),
        h('a', { href: '#/watch', 'data-tab': 'replay', title: 'open an individual and press Replay' }, 'Replay'),
        h('a', { href: '#/steer', 'data-tab': 'steer' }, 'Steer'),
      ),
      live,
    ),
    h('div', { id: 'messages' }),
    h('main', { id: 'view' }),
  );
  onEvent('open', () => {
    live.textContent = '● live';
    live.className = 'live on';
  });
  onEvent('error', () => {
    live.textContent = '● reconnecting';
    live.className = 'live off';
  });
}

window.addEventListener('hashchange', route);
window.addEventListener('unhandledrejection', (ev) =>
  notify(String(ev.reason && ev.reason.message ? ev.reason.message : ev.reason)),
);
shell();
route();
