// Start / stop / resume buttons of an experiment this server created.
import { api, paths } from './api.js';
import { h, notify } from './util.js';

export function controlButtons(e, after) {
  const wrap = h('span', { class: 'controls' });
  async function act(kind, btn) {
    btn.disabled = true;
    try {
      await api.post(kind === 'stop' ? paths.stop(e.id) : paths.start(e.id), {});
      notify(
        `${e.id}: ${kind === 'stop' ? 'stopping at the next generation boundary' : kind === 'resume' ? 'resumed' : 'started'}`,
        'info',
      );
    } catch (err) {
      notify(`${e.id}: ${err.message}`);
    }
    if (after) setTimeout(after, 300);
  }
  if (e.status === 'new')
    wrap.append(
      h(
        'button',
        { class: 'btn primary', 'data-action': 'start', onclick: (ev) => act('start', ev.target) },
        '▶ Start',
      ),
    );
  if (e.status === 'stopped')
    wrap.append(
      h(
        'button',
        { class: 'btn primary', 'data-action': 'resume', onclick: (ev) => act('resume', ev.target) },
        '▶ Resume',
      ),
    );
  if (e.status === 'running')
    wrap.append(
      h('button', { class: 'btn danger', 'data-action': 'stop', onclick: (ev) => act('stop', ev.target) }, '■ Stop'),
    );
  return wrap;
}
