// Seeds of generation 0 (the paper's experiment 5): program files uploaded here, checked by the
// server as the experiment being written reads them, and individuals picked on the Browse pages.
import { api, paths } from './api.js';
import { h, fmt, clear } from './util.js';
import { picks, setPicks } from './browse.js';
import { withoutSite } from './steer_errors.js';

// a program file as a seed, or a line saying why it is not one
async function checkedFile(file, compat) {
  const text = await file.text();
  try {
    const r = await api.post(paths.checkPrograms(), { text, compat });
    const count = r.programs > 1 ? `${r.programs} programs, ` : '';
    return { seed: { name: file.name, text, info: `${count}${r.length} lines, ${r.effective_length} effective` } };
  } catch (err) {
    return { error: `${file.name}${err.line ? `, line ${err.line}` : ''}: ${withoutSite(err.message)}` };
  }
}

function seedItem(s) {
  return h(
    'li',
    {},
    h('span', { class: 'mono' }, s.name),
    ' ',
    h('span', { class: 'sub' }, s.info),
    ' ',
    h('button', { type: 'button', class: 'link', onclick: s.remove, title: 'remove' }, '×'),
  );
}

// compat(): the profile the experiment being written reads programs by ("none", "sigel-1.3").
// {element, error, requests(): the `seed` of POST /api/experiments, clear(): after a create}
export function seedCard(compat) {
  const files = [];
  const list = h('ul', { class: 'seeds', id: 'seed-list' });
  const error = h('div', { class: 'field-error', 'data-field': 'seed', id: 'seed-error' });
  const input = h('input', {
    type: 'file',
    multiple: true,
    id: 'seed-files',
    name: 'seed-files',
    accept: '.txt,.prog,.sigel,text/plain',
  });

  function draw() {
    clear(list);
    const picked = picks();
    const items = [
      ...files.map((s, i) => ({
        ...s,
        remove: () => {
          files.splice(i, 1);
          draw();
        },
      })),
      ...picked.map((p, i) => ({
        name: `${p.experiment} run ${p.run} #${p.individual}`,
        info: `fitness ${fmt(p.fitness, 4)}`,
        remove: () => {
          picked.splice(i, 1);
          setPicks(picked);
          draw();
        },
      })),
    ];
    if (!items.length) list.append(h('li', { class: 'empty' }, 'No seeds: generation 0 is random.'));
    for (const s of items) list.append(seedItem(s));
  }

  input.addEventListener('change', async () => {
    clear(error);
    const chosen = [...input.files];
    input.value = '';
    for (const file of chosen) {
      const r = await checkedFile(file, compat());
      if (r.seed) files.push(r.seed);
      else error.append(h('div', {}, r.error));
    }
    draw();
  });

  const element = h(
    'section',
    { class: 'card' },
    h('h3', {}, 'Seeds for generation 0'),
    h('p', { class: 'note' }, "Program files, and individuals ticked on a population page (the paper's experiment 5)."),
    h(
      'div',
      { class: 'field', 'data-field': 'seed' },
      h('label', {}, h('span', { class: 'key' }, 'program files'), input),
      error,
    ),
    list,
  );
  draw();

  const requests = () => [
    ...files.map((s) => ({ text: s.text })),
    ...picks().map((p) => ({ experiment: p.experiment, run: p.run, individual: p.individual })),
  ];
  const clearAll = () => {
    if (picks().length) setPicks([]);
    files.length = 0;
    draw();
  };
  return { element, error, requests, clear: clearAll };
}
