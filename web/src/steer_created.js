// "Created here": the experiments this server created, with their start/stop/resume buttons,
// redrawn as their status and progress events come.
import { api, paths, onEvent } from './api.js';
import { h, clear, statusBadge, link } from './util.js';
import { controlButtons } from './controls.js';

function experimentRow(e, highlight, redraw) {
  return h(
    'tr',
    { 'data-id': e.id, class: e.id === highlight ? 'highlight' : '' },
    h('td', {}, link(`#/experiment/${encodeURIComponent(e.id)}`, e.id)),
    h('td', {}, statusBadge(e.status)),
    h('td', { class: 'num' }, `${e.generation ?? '–'} / ${e.generations}`),
    h('td', {}, controlButtons(e, redraw)),
  );
}

// {element, draw(highlight): the table afresh, dispose()}
export function createdCard() {
  const body = h('tbody');
  async function draw(highlight) {
    const list = (await api.get(paths.experiments())).filter((e) => e.writable);
    clear(body);
    if (!list.length) body.append(h('tr', {}, h('td', { colspan: 4, class: 'empty' }, 'None yet.')));
    for (const e of list) body.append(experimentRow(e, highlight, () => draw()));
  }
  // a status change soon; progress at most once a second
  let timer = null;
  const later = (ms) => {
    timer = setTimeout(() => {
      timer = null;
      draw();
    }, ms);
  };
  const offStatus = onEvent('status', () => {
    clearTimeout(timer);
    later(200);
  });
  const offProgress = onEvent('progress', () => {
    if (!timer) later(1000);
  });
  const head = h(
    'tr',
    {},
    h('th', {}, 'experiment'),
    h('th', {}, 'status'),
    h('th', { class: 'num' }, 'generation'),
    h('th', {}, ''),
  );
  const element = h(
    'section',
    { class: 'card' },
    h('h3', {}, 'Created here'),
    h('table', { class: 'grid', id: 'mine' }, h('thead', {}, head), body),
  );
  const dispose = () => {
    offStatus();
    offProgress();
    clearTimeout(timer);
  };
  return { element, draw, dispose };
}
