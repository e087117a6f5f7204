// Steer: create an experiment from a form showing every key of the experiment file (from
// /api/schema, with default and unit). The form sends the values of the keys changed; the server
// writes the experiment file from them and checks it as `sigel check` would. Seed it with uploaded
// program files or individuals picked in another run; start, stop, resume.
import { api, paths } from './api.js';
import { h, notify } from './util.js';
import { experimentForm } from './steer_form.js';
import { seedCard } from './steer_seeds.js';
import { errorDisplay } from './steer_errors.js';
import { liveCheck } from './steer_check.js';
import { createdCard } from './steer_created.js';

// POST /api/experiments with the form's values and the seeds; `created` is redrawn with it
function createActions({ form, seeds, show, created }) {
  const button = h('button', { type: 'button', class: 'btn primary', id: 'create' }, 'Create experiment');
  const startToo = h('input', { type: 'checkbox', id: 'start-after' });
  button.addEventListener('click', async () => {
    button.disabled = true;
    try {
      const name = form.read('name').trim();
      const r = await api.post(paths.experiments(), { name, values: form.values(), seed: seeds.requests() });
      show(null);
      notify(`created ${r.id}`, 'info');
      seeds.clear();
      if (startToo.checked) await api.post(paths.start(r.id), {});
      await created.draw(r.id);
    } catch (err) {
      show(err);
    } finally {
      button.disabled = false;
    }
  });
  return h('div', { class: 'actions' }, button, h('label', { class: 'small' }, startToo, ' start it'));
}

// keys of the schema this page cannot show, said above the form
function schemaNotice(problems) {
  if (!problems.length) return null;
  return h(
    'div',
    { class: 'field-error', id: 'schema-error' },
    problems.map((p) => h('div', {}, p)),
  );
}

export async function steerView(root) {
  const schema = await api.get(paths.schema());
  const form = experimentForm(schema);
  const seeds = seedCard(() => form.read('controller.compat'));
  const created = createdCard();
  const preview = h('pre', { class: 'code', id: 'toml-preview' });
  const summary = h('p', { class: 'note', id: 'check-summary' });
  const formError = h('div', { class: 'field-error', id: 'form-error' });
  const show = errorDisplay(form.fields, { form: formError, seed: seeds.error });
  const check = liveCheck({ values: form.values, show, preview, summary });
  form.element.addEventListener('input', check.changed);
  form.element.addEventListener('change', check.changed);

  const formCard = h(
    'section',
    { class: 'card' },
    h('h2', {}, 'New experiment'),
    h(
      'p',
      { class: 'note' },
      'Every key of the experiment file with its default; only what you change is written. The server writes the file and checks it as sigel check does.',
    ),
    schemaNotice(form.problems),
    form.element,
  );
  const fileCard = h(
    'section',
    { class: 'card' },
    h('h3', {}, 'Experiment file'),
    preview,
    summary,
    formError,
    createActions({ form, seeds, show, created }),
  );
  root.append(
    h(
      'div',
      { class: 'columns steer' },
      formCard,
      h('div', { class: 'side' }, seeds.element, fileCard, created.element),
    ),
  );
  await created.draw();
  await check.run();
  return () => {
    check.dispose();
    created.dispose();
  };
}
