// One row of the steer form for a key with a single value: its input, default, unit and help, and
// the JSON value it adds to the experiment (docs/dashboard-api.md, POST /api/format). Numbers are
// sent as typed: the server reads them, so that a typo is an error naming the key.
import { h } from './util.js';
import { defaultText, fieldName, schemaProblem } from './steer_schema.js';

const MODEL_PATH = '__path';

// robot.model: a built-in robot, or a model file's path
function modelInput(name, robots, def) {
  const select = h(
    'select',
    { name: `${name}.choice` },
    robots.map((r) => h('option', { value: r, selected: r === def }, r)),
    h('option', { value: MODEL_PATH }, 'a model file (path)…'),
  );
  const path = h('input', {
    type: 'text',
    name: `${name}.path`,
    placeholder: '/path/to/model.xml or .urdf',
    class: 'hidden',
  });
  select.addEventListener('change', () => path.classList.toggle('hidden', select.value !== MODEL_PATH));
  return {
    element: h('span', { class: 'combo' }, select, path),
    read: () => (select.value === MODEL_PATH ? path.value.trim() : select.value),
  };
}

function choiceInput(name, choices, dtext) {
  const select = h(
    'select',
    { name },
    choices.map((c) => h('option', { value: c, selected: c === dtext }, c)),
  );
  return { element: select, read: () => select.value };
}

function checkboxInput(name, def) {
  const box = h('input', { type: 'checkbox', name, checked: def });
  return { element: box, read: () => box.checked };
}

function textInput(name, type, dtext) {
  const numeric = type === 'integer' || type === 'number';
  const input = h('input', {
    type: 'text',
    name,
    value: dtext,
    placeholder: type === 'string_list' ? 'comma-separated' : dtext,
    inputmode: numeric ? 'decimal' : undefined,
    class: numeric ? 'numeric' : '',
  });
  return { element: input, read: () => input.value };
}

function inputFor(name, k, dtext, robots) {
  if (name === 'robot.model') return modelInput(name, robots, k.default);
  if (k.choices.length) return choiceInput(name, k.choices, dtext);
  if (k.type === 'boolean') return checkboxInput(name, k.default);
  return textInput(name, k.type, dtext);
}

// the key's value as JSON, or undefined where the default stands: unchanged, or blank. `name`
// is always written, since the experiment's name is also its folder's
function changedValue(name, type, dtext, raw) {
  if (type === 'boolean') return raw === (dtext === 'true') ? undefined : raw;
  const text = String(raw).trim();
  if (text === dtext && name !== 'name') return undefined;
  if (type === 'string_list') {
    return text
      .split(',')
      .map((s) => s.trim())
      .filter(Boolean);
  }
  if (text === '') return undefined;
  return type === 'string' ? String(raw) : text;
}

// a key the page cannot show: the row says so, and adds nothing
function brokenRow(name, k, problem) {
  const row = h(
    'div',
    { class: 'field invalid', 'data-field': name },
    h('label', {}, h('span', { class: 'key mono' }, k.key)),
    h('div', { class: 'field-error schema-error' }, problem),
  );
  return { name, row, error: h('div'), problem, value: () => undefined };
}

// {name, row, error (the element for the server's errors), problem, value()}
export function keyField(section, k, robots) {
  const name = fieldName(section, k.key);
  const problem = schemaProblem(section, k);
  if (problem) return brokenRow(name, k, problem);
  const dtext = defaultText(k.type, k.default);
  const input = inputFor(name, k, dtext, robots);
  const error = h('div', { class: 'field-error', 'data-field': name });
  const shown = dtext !== '' ? dtext : k.type === 'string_list' ? '[]' : '""';
  const row = h(
    'div',
    { class: 'field', 'data-field': name },
    h('label', { title: k.doc }, h('span', { class: 'key mono' }, k.key), input.element),
    h(
      'div',
      { class: 'field-help' },
      h('span', { class: 'field-meta' }, `default ${shown}`, k.unit ? ` ${k.unit}` : ''),
      k.doc ? h('span', { class: 'doc' }, ` · ${k.doc}`) : null,
    ),
    error,
  );
  return {
    name,
    row,
    error,
    problem: null,
    read: input.read,
    value: () => changedValue(name, k.type, dtext, input.read()),
  };
}
