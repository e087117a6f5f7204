// Browse: a run's population at any stored generation; an individual with its program, parents,
// lineage and fitness history.
import { api, paths, url } from './api.js';
import { h, fmt, link } from './util.js';
import { palette, generationSteps } from './chart.js';
import uPlot from 'uplot';

const columns = [
  { key: 'slot', label: 'slot' },
  { key: 'id', label: 'id', sort: false },
  { key: 'fitness', label: 'fitness' },
  { key: 'length', label: 'length' },
  { key: 'effective_length', label: 'effective' },
  { key: 'age', label: 'age' },
  { key: 'origin', label: 'origin', sort: false },
  { key: 'parents', label: 'parents', sort: false },
];

export function picks() {
  try {
    return JSON.parse(localStorage.getItem('sigel.picks') || '[]');
  } catch {
    return [];
  }
}
export function setPicks(list) {
  localStorage.setItem('sigel.picks', JSON.stringify(list));
}
export function togglePick(p) {
  const list = picks();
  const i = list.findIndex((q) => q.experiment === p.experiment && q.run === p.run && q.individual === p.individual);
  if (i >= 0) list.splice(i, 1);
  else list.push(p);
  setPicks(list);
  return i < 0;
}
function isPicked(p) {
  return picks().some((q) => q.experiment === p.experiment && q.run === p.run && q.individual === p.individual);
}

const indLink = (id, run, iid) => `#/individual/${encodeURIComponent(id)}/${run}/${iid}`;

export async function browseView(root, params, id, run) {
  run = Number(run);
  const e = await api.get(paths.experiment(id));
  const runs = Array.isArray(e.runs) ? e.runs : [];
  const sort = params.get('sort') || 'fitness';
  const order = params.get('order') || (sort === 'slot' ? 'asc' : 'desc');
  const generation = params.get('generation');
  const pop = await api.get(paths.population(id, run), { generation, sort, order });

  const go = (changes) => {
    const p = new URLSearchParams({ generation: pop.generation, sort, order, ...changes });
    location.hash = `#/browse/${encodeURIComponent(id)}/${changes.run ?? run}?${p}`;
  };

  const gens = pop.generations || [];
  const genSelect = h(
    'select',
    { id: 'generation', onchange: (ev) => go({ generation: ev.target.value }) },
    gens.map((g) => h('option', { value: g, selected: g === pop.generation }, `generation ${g}`)),
  );
  const gi = gens.indexOf(pop.generation);
  const slider = h('input', {
    type: 'range',
    min: 0,
    max: Math.max(0, gens.length - 1),
    value: Math.max(0, gi),
    class: 'gen-slider',
    onchange: (ev) => go({ generation: gens[Number(ev.target.value)] }),
  });
  const runSelect = h(
    'select',
    { id: 'run', onchange: (ev) => go({ run: ev.target.value, generation: '' }) },
    runs.map((r) => h('option', { value: r.run, selected: r.run === run }, `run ${r.run}`)),
  );

  const head = h(
    'tr',
    {},
    h('th', { title: 'pick for seeding a new experiment' }, 'pick'),
    columns.map((c) => {
      if (c.sort === false) return h('th', {}, c.label);
      const active = c.key === sort;
      const next = active && order === 'desc' ? 'asc' : 'desc';
      return h(
        'th',
        {
          class: `sortable ${['slot', 'fitness', 'length', 'effective_length', 'age'].includes(c.key) ? 'num' : ''} ${active ? 'active' : ''}`,
          'data-sort': c.key,
          onclick: () => go({ sort: c.key, order: active ? next : c.key === 'slot' ? 'asc' : 'desc' }),
        },
        c.label,
        active ? (order === 'desc' ? ' ▼' : ' ▲') : '',
      );
    }),
  );
  const body = h(
    'tbody',
    {},
    pop.individuals.map((ind) => {
      const p = { experiment: id, run, individual: ind.id, fitness: ind.fitness };
      return h(
        'tr',
        { 'data-iid': ind.id },
        h('td', {}, h('input', { type: 'checkbox', checked: isPicked(p), onchange: () => togglePick(p) })),
        h('td', { class: 'num' }, ind.slot),
        h('td', {}, link(indLink(id, run, ind.id), `#${ind.id}`)),
        h('td', { class: 'num' }, fmt(ind.fitness, 4)),
        h('td', { class: 'num' }, ind.length),
        h('td', { class: 'num' }, ind.effective_length),
        h('td', { class: 'num' }, ind.age),
        h('td', {}, h('span', { class: `origin origin-${ind.origin}` }, ind.origin)),
        h(
          'td',
          {},
          (ind.parents || []).map((pid, i) => [i ? ', ' : '', link(indLink(id, run, pid), `#${pid}`)]),
        ),
      );
    }),
  );

  root.append(
    h(
      'section',
      { class: 'card' },
      h(
        'div',
        { class: 'title-row' },
        h('h2', {}, link(`#/experiment/${encodeURIComponent(id)}`, id), ` · population`),
        h('div', { class: 'actions' }, runSelect, genSelect, slider),
      ),
      h(
        'p',
        { class: 'meta' },
        `${pop.individuals.length} individuals at generation ${pop.generation} (stored: ${gens.length ? `${gens[0]}–${gens[gens.length - 1]}` : 'none'}). Click a column to sort; tick individuals to seed a new experiment on the Steer page.`,
      ),
      h('table', { class: 'grid', id: 'population' }, h('thead', {}, head), body),
    ),
  );
}

export async function individualView(root, params, id, run, iid) {
  run = Number(run);
  const ind = await api.get(paths.individual(id, run, iid));
  const p = { experiment: id, run, individual: ind.id, fitness: ind.fitness };
  const pickBtn = h(
    'button',
    {
      class: 'btn',
      onclick: () => {
        const on = togglePick(p);
        pickBtn.textContent = on ? '✓ picked for seeding' : 'pick for seeding';
      },
    },
    isPicked(p) ? '✓ picked for seeding' : 'pick for seeding',
  );

  const listing = h(
    'ol',
    { class: 'program', id: 'program', start: 0 },
    ind.program.map((line) =>
      h(
        'li',
        {
          class: line.effective ? 'effective' : 'intron',
          title: line.effective ? 'effective' : 'intron: cannot influence a MOVE',
        },
        line.text,
      ),
    ),
  );
  const showIntrons = h('input', {
    type: 'checkbox',
    checked: true,
    onchange: (ev) => listing.classList.toggle('hide-introns', !ev.target.checked),
  });

  const lineage = [...(ind.lineage || [])].sort((a, b) => b.generation - a.generation || b.id - a.id);
  const historyEl = h('div', { id: 'history-chart' });

  root.append(
    h(
      'section',
      { class: 'card' },
      h(
        'div',
        { class: 'title-row' },
        h('h2', {}, link(`#/experiment/${encodeURIComponent(id)}`, id), ` · run ${run} · individual #${ind.id}`),
        h(
          'div',
          { class: 'actions' },
          h(
            'a',
            { class: 'btn primary', href: `#/replay/${encodeURIComponent(id)}/${run}/${ind.id}` },
            '▶ Replay in 3D',
          ),
          h(
            'a',
            { class: 'btn', href: url(paths.program(id, run, ind.id)), download: `${id}-run-${run}-${ind.id}.txt` },
            '⤓ Program file',
          ),
          pickBtn,
        ),
      ),
      h(
        'dl',
        { class: 'facts' },
        h('dt', {}, 'fitness'),
        h('dd', {}, fmt(ind.fitness, 5)),
        h('dt', {}, 'length'),
        h('dd', {}, `${ind.length} (${ind.effective_length} effective)`),
        h('dt', {}, 'origin'),
        h('dd', {}, ind.origin),
        h('dt', {}, 'made in'),
        h('dd', {}, `generation ${ind.generation}`),
        h('dt', {}, 'parents'),
        h(
          'dd',
          {},
          (ind.parents || []).length
            ? ind.parents.map((pid, i) => [i ? ', ' : '', link(indLink(id, run, pid), `#${pid}`)])
            : 'none (initial population)',
        ),
      ),
    ),
    h(
      'div',
      { class: 'columns' },
      h(
        'section',
        { class: 'card' },
        h(
          'div',
          { class: 'title-row' },
          h('h3', {}, 'Program'),
          h('label', { class: 'small' }, showIntrons, ' show introns'),
        ),
        h('p', { class: 'note' }, 'Greyed lines are introns: they cannot influence a MOVE.'),
        listing,
      ),
      h(
        'div',
        {},
        h(
          'section',
          { class: 'card' },
          h('h3', {}, 'Fitness history'),
          historyEl,
          h('p', { class: 'note' }, "Line: the run's best fitness per generation. Dots: this individual's ancestors."),
        ),
        h(
          'section',
          { class: 'card' },
          h('h3', {}, `Lineage (${lineage.length} ancestors)`),
          h(
            'div',
            { class: 'scroll' },
            h(
              'table',
              { class: 'grid', id: 'lineage' },
              h(
                'thead',
                {},
                h(
                  'tr',
                  {},
                  h('th', {}, 'id'),
                  h('th', { class: 'num' }, 'generation'),
                  h('th', { class: 'num' }, 'fitness'),
                  h('th', {}, 'origin'),
                  h('th', {}, 'parents'),
                ),
              ),
              h(
                'tbody',
                {},
                lineage.map((a) =>
                  h(
                    'tr',
                    {},
                    h('td', {}, link(indLink(id, run, a.id), `#${a.id}`)),
                    h('td', { class: 'num' }, a.generation),
                    h('td', { class: 'num' }, fmt(a.fitness, 4)),
                    h('td', {}, a.origin),
                    h(
                      'td',
                      {},
                      (a.parents || []).map((pid, i) => [i ? ', ' : '', link(indLink(id, run, pid), `#${pid}`)]),
                    ),
                  ),
                ),
              ),
            ),
          ),
        ),
      ),
    ),
  );

  // history: the run's best per generation, the ancestors as points, this individual as a big dot
  const hist = ind.history || [];
  const gens = [
    ...new Set([...hist.map((x) => x.generation), ...lineage.map((a) => a.generation), ind.generation]),
  ].sort((a, b) => a - b);
  const gi = new Map(gens.map((g, i) => [g, i]));
  const best = gens.map(() => null);
  const anc = gens.map(() => null);
  const self = gens.map(() => null);
  for (const x of hist) best[gi.get(x.generation)] = x.fitness;
  for (const a of lineage) {
    const i = gi.get(a.generation);
    anc[i] = anc[i] === null ? a.fitness : Math.max(anc[i], a.fitness);
  }
  self[gi.get(ind.generation)] = ind.fitness;
  const plot = new uPlot(
    {
      width: Math.max(300, historyEl.clientWidth || 500),
      height: 220,
      scales: { x: { time: false } },
      series: [
        { label: 'generation' },
        { label: 'run best', stroke: palette[0], width: 2, spanGaps: true },
        {
          label: 'ancestors',
          stroke: palette[2],
          width: 0,
          points: { show: true, size: 6, fill: palette[2] },
          paths: () => null,
        },
        {
          label: 'this one',
          stroke: palette[1],
          width: 0,
          points: { show: true, size: 10, fill: palette[1] },
          paths: () => null,
        },
      ],
      axes: [
        {
          label: 'generation',
          grid: { stroke: '#eef0f3' },
          incrs: generationSteps,
          values: (u, v) => v.map((x) => String(x)),
        },
        { grid: { stroke: '#eef0f3' }, size: 55 },
      ],
    },
    [gens, best, anc, self],
    historyEl,
  );
  const ro = new ResizeObserver(() => plot.setSize({ width: Math.max(300, historyEl.clientWidth), height: 220 }));
  ro.observe(historyEl);
  return () => {
    ro.disconnect();
    plot.destroy();
  };
}
