// Watch: the experiments with their status, and their fitness curves side by side, live.
import { api, paths, onEvent } from './api.js';
import { h, fmt, fmtDuration, statusBadge, link, clear, notify } from './util.js';
import { FitnessChart } from './chart.js';
import { controlButtons } from './controls.js';

// Keeps a set of experiments' statistics fresh: refetches one when a progress event names it,
// at most every 400 ms.
export class StatsFeed {
  constructor(onChange) {
    this.onChange = onChange;
    this.stats = new Map();
    this.pending = new Set();
    this.timer = null;
    this.off = onEvent('progress', (ev) => {
      if (this.stats.has(ev.experiment)) this.schedule(ev.experiment);
    });
  }

  async set(ids) {
    for (const id of [...this.stats.keys()]) if (!ids.includes(id)) this.stats.delete(id);
    await Promise.all(
      ids.map(async (id) => {
        if (!this.stats.has(id))
          this.stats.set(id, await api.get(paths.stats(id)).catch(() => ({ runs: [], summary: [] })));
      }),
    );
    this.onChange();
  }

  schedule(id) {
    this.pending.add(id);
    if (this.timer) return;
    this.timer = setTimeout(async () => {
      this.timer = null;
      const ids = [...this.pending];
      this.pending.clear();
      await Promise.all(
        ids.map(async (i) => {
          try {
            this.stats.set(i, await api.get(paths.stats(i)));
          } catch {
            /* gone */
          }
        }),
      );
      this.onChange();
    }, 400);
  }

  close() {
    this.off();
    clearTimeout(this.timer);
  }
}

export async function watchView(root, params) {
  const list = await api.get(paths.experiments());
  let selected = params.get('sel')
    ? params
        .get('sel')
        .split(',')
        .filter((id) => list.some((e) => e.id === id))
    : null;
  if (!selected || selected.length === 0) {
    const running = list.filter((e) => e.status === 'running').map((e) => e.id);
    selected = (running.length ? running : list.map((e) => e.id)).slice(0, 4);
  }

  const tbody = h('tbody');
  const chartEl = h('div', { id: 'fitness-chart' });
  const legendNote = h('p', { class: 'note' });
  const chart = new FitnessChart(chartEl, { height: 360 });
  const feed = new StatsFeed(() => {
    chart.update(
      selected
        .filter((id) => feed.stats.has(id))
        .map((id) => ({ id, stats: feed.stats.get(id), generations: rows.get(id)?.e.generations })),
    );
    legendNote.textContent = selected.length
      ? 'Solid: best fitness, dashed: mean fitness; shaded: ± standard error across runs. Drag to zoom, double-click to reset.'
      : 'Select experiments in the table to draw their curves.';
  });

  const rows = new Map();
  function row(e) {
    const box = h('input', {
      type: 'checkbox',
      title: 'draw on the chart',
      checked: selected.includes(e.id),
      onchange: () => {
        selected = box.checked ? [...selected, e.id] : selected.filter((i) => i !== e.id);
        history.replaceState(null, '', `#/watch?sel=${selected.map(encodeURIComponent).join(',')}`);
        feed.set(selected);
      },
    });
    const cells = {
      status: h('td', {}, statusBadge(e.status)),
      generation: h('td', { class: 'num' }, generationText(e)),
      best: h('td', { class: 'num' }, fmt(e.best, 4)),
      eta: h('td', { class: 'num' }, e.status === 'running' ? fmtDuration(e.eta_s) : '–'),
      controls: h('td', {}, e.writable ? controlButtons(e, refresh) : null),
    };
    const tr = h(
      'tr',
      { 'data-id': e.id },
      h('td', {}, box),
      h(
        'td',
        {},
        link(`#/experiment/${encodeURIComponent(e.id)}`, h('strong', {}, e.id)),
        e.name && e.name !== e.id ? h('div', { class: 'sub' }, e.name) : null,
      ),
      h('td', {}, e.robot),
      cells.status,
      h('td', { class: 'num' }, e.runs),
      cells.generation,
      cells.best,
      cells.eta,
      h('td', {}, link(`#/browse/${encodeURIComponent(e.id)}/0`, 'population')),
      cells.controls,
    );
    rows.set(e.id, { e, cells });
    return tr;
  }

  function fill(items) {
    clear(tbody);
    rows.clear();
    if (items.length === 0) {
      tbody.append(
        h(
          'tr',
          {},
          h(
            'td',
            { colspan: 10, class: 'empty' },
            'No experiments yet. Serve an output folder (sigel serve out/NAME) or create one on the Steer page.',
          ),
        ),
      );
    }
    for (const e of items) tbody.append(row(e));
  }

  async function refresh() {
    try {
      const items = await api.get(paths.experiments());
      fill(items);
      feed.set(selected.filter((id) => items.some((e) => e.id === id)));
    } catch (err) {
      notify(err.message);
    }
  }

  const offProgress = onEvent('progress', (ev) => {
    const r = rows.get(ev.experiment);
    if (!r) return;
    // the row shows the least generation over runs; refresh the whole row soon
    scheduleRefresh();
  });
  const offStatus = onEvent('status', () => scheduleRefresh());
  let refreshTimer = null;
  function scheduleRefresh() {
    if (refreshTimer) return;
    refreshTimer = setTimeout(() => {
      refreshTimer = null;
      refresh();
    }, 1000);
  }

  fill(list);
  root.append(
    h(
      'section',
      { class: 'card' },
      h('h2', {}, 'Experiments'),
      h(
        'table',
        { class: 'grid', id: 'experiments' },
        h(
          'thead',
          {},
          h(
            'tr',
            {},
            h('th', { title: 'draw on the chart' }, 'chart'),
            h('th', {}, 'experiment'),
            h('th', {}, 'robot'),
            h('th', {}, 'status'),
            h('th', { class: 'num' }, 'runs'),
            h('th', { class: 'num' }, 'generation'),
            h('th', { class: 'num' }, 'best'),
            h('th', { class: 'num' }, 'ETA'),
            h('th', {}, ''),
            h('th', {}, ''),
          ),
        ),
        tbody,
      ),
    ),
    h('section', { class: 'card', id: 'fitness-card' }, h('h2', {}, 'Fitness'), chartEl, legendNote),
  );
  await feed.set(selected);

  return () => {
    feed.close();
    chart.destroy();
    offProgress();
    offStatus();
    clearTimeout(refreshTimer);
  };
}

async function openBest(id, run) {
  try {
    const pop = await api.get(paths.population(id, run), { sort: 'fitness', order: 'desc' });
    if (!pop.individuals.length) throw new Error('no individuals stored yet');
    location.hash = `#/replay/${encodeURIComponent(id)}/${run}/${pop.individuals[0].id}`;
  } catch (err) {
    notify(err.message);
  }
}

function generationText(e) {
  if (e.generation === null || e.generation === undefined) return `– / ${e.generations}`;
  return `${e.generation} / ${e.generations}`;
}

// One experiment: parameters, runs, curves.
export async function experimentView(root, params, id) {
  let e = await api.get(paths.experiment(id));
  const chartEl = h('div', { id: 'fitness-chart' });
  const chart = new FitnessChart(chartEl, { height: 320 });
  const feed = new StatsFeed(() => {
    if (feed.stats.has(id)) chart.update([{ id, stats: feed.stats.get(id), generations: e.generations }]);
  });
  const head = h('div');
  const runsBody = h('tbody');

  function drawHead() {
    clear(head).append(
      ...[
        h(
          'div',
          { class: 'title-row' },
          h('h2', {}, e.id, ' ', statusBadge(e.status)),
          h('div', { class: 'actions' }, e.writable ? controlButtons(e, reload) : null),
        ),
        e.error ? h('div', { class: 'run-error', id: 'run-error' }, `The last run failed: ${e.error}`) : null,
        h(
          'p',
          { class: 'meta' },
          `robot ${e.robot} · ${e.runs} run${e.runs === 1 ? '' : 's'} · generation ${e.generation ?? '–'} of ${e.generations} · best ${fmt(e.best, 4)}`,
          e.status === 'running' && e.eta_s !== null ? ` · ETA ${fmtDuration(e.eta_s)}` : '',
          ' · ',
          h('span', { class: 'mono' }, e.dir),
        ),
      ].filter(Boolean),
    );
    clear(runsBody);
    for (const r of e.runs_detail) {
      runsBody.append(
        h(
          'tr',
          { 'data-run': r.run },
          h('td', { class: 'num' }, r.run),
          h('td', { class: 'num' }, r.seed),
          h('td', {}, statusBadge(r.status)),
          h('td', { class: 'num' }, `${r.generation ?? '–'} / ${r.generations}`),
          h('td', { class: 'num' }, fmt(r.best, 4)),
          h('td', { class: 'num' }, fmt(r.mean, 4)),
          h('td', { class: 'num' }, r.evaluations),
          h('td', { class: 'num' }, r.cache_hits),
          h('td', { class: 'mono digest', title: r.digest || '' }, r.digest ? String(r.digest).slice(0, 16) : '–'),
          h('td', { class: 'num' }, r.status === 'running' ? fmtDuration(r.eta_s) : '–'),
          h(
            'td',
            {},
            link(`#/browse/${encodeURIComponent(id)}/${r.run}`, 'population'),
            ' · ',
            h(
              'a',
              {
                href: '#',
                'data-best': r.run,
                onclick: (ev) => {
                  ev.preventDefault();
                  openBest(id, r.run);
                },
              },
              '▶ best',
            ),
          ),
        ),
      );
    }
  }
  function normalise(x) {
    x.runs_detail = Array.isArray(x.runs) ? x.runs : [];
    x.runs = x.runs_detail.length || x.runs;
    return x;
  }
  e = normalise(e);

  async function reload() {
    try {
      e = normalise(await api.get(paths.experiment(id)));
      drawHead();
    } catch (err) {
      notify(err.message);
    }
  }
  let t = null;
  const offP = onEvent('progress', (ev) => {
    if (ev.experiment === id && !t)
      t = setTimeout(() => {
        t = null;
        reload();
      }, 1000);
  });
  const offS = onEvent('status', (ev) => {
    if (ev.experiment === id) reload();
  });

  drawHead();
  root.append(
    h(
      'section',
      { class: 'card' },
      head,
      h(
        'table',
        { class: 'grid', id: 'runs' },
        h(
          'thead',
          {},
          h(
            'tr',
            {},
            ...[
              'run',
              'seed',
              'status',
              'generation',
              'best',
              'mean',
              'evaluations',
              'cache hits',
              'digest',
              'ETA',
              '',
            ].map((c, i) => h('th', { class: [0, 1, 3, 4, 5, 6, 7, 9].includes(i) ? 'num' : '' }, c)),
          ),
        ),
        runsBody,
      ),
    ),
    h(
      'section',
      { class: 'card' },
      h('h2', {}, 'Fitness'),
      chartEl,
      h('p', { class: 'note' }, 'Solid: best, dashed: mean, over the runs; shaded: ± standard error.'),
    ),
    h(
      'section',
      { class: 'card' },
      h('details', {}, h('summary', {}, 'Experiment file'), h('pre', { class: 'code' }, e.source || '')),
      h('details', {}, h('summary', {}, 'Every parameter (resolved)'), h('pre', { class: 'code' }, e.resolved || '')),
    ),
  );
  await feed.set([id]);
  return () => {
    feed.close();
    chart.destroy();
    offP();
    offS();
    clearTimeout(t);
  };
}
