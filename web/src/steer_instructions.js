// The two keys of the steer form that are tables of instructions: [controller.instructions] (a
// weight each; off = the default language, every instruction allowed) and [controller.durations]
// (an instruction's own duration; blank = instruction_time, or move_time for MOVE).
import { h } from './util.js';

// a grid of one text input per instruction
function instructionGrid(instructions, attrs) {
  const inputs = new Map();
  const grid = h(
    'div',
    { class: 'weights' },
    instructions.map((op) => {
      const input = h('input', { type: 'text', class: 'numeric', ...attrs(op) });
      inputs.set(op, input);
      return h('label', { class: 'weight' }, h('span', { class: 'mono' }, op), input);
    }),
  );
  return { grid, inputs };
}

// {name, row, error, value()}: value() is the table's JSON object, undefined when not written
export function weightsField(instructions, k) {
  const name = 'controller.instructions';
  const { grid, inputs } = instructionGrid(instructions, (op) => ({
    name: `${name}.${op}`,
    value: String(k.default[op] ?? 0),
    disabled: true,
  }));
  grid.classList.add('disabled');
  const restrict = h('input', { type: 'checkbox', name: 'restrict-instructions' });
  restrict.addEventListener('change', () => {
    grid.classList.toggle('disabled', !restrict.checked);
    for (const input of inputs.values()) input.disabled = !restrict.checked;
  });
  const error = h('div', { class: 'field-error', 'data-field': name });
  const row = h(
    'div',
    { class: 'field', 'data-field': name },
    h(
      'label',
      { class: 'small' },
      restrict,
      ' restrict the instruction set (relative weights; 0 = not allowed; unticked: the defaults below)',
    ),
    k.doc ? h('div', { class: 'field-help' }, k.doc) : null,
    grid,
    error,
  );
  // a weight of 0 or none leaves the instruction out, which is what not allowed means
  const value = () => {
    if (!restrict.checked) return undefined;
    const table = {};
    for (const [op, input] of inputs) {
      const text = input.value.trim();
      if (text !== '' && text !== '0') table[op] = text;
    }
    return table;
  };
  return { name, row, error, value };
}

export function durationsField(instructions, k) {
  const name = 'controller.durations';
  const { grid, inputs } = instructionGrid(instructions, (op) => ({
    name: `${name}.${op}`,
    value: k.default[op] !== undefined ? String(k.default[op]) : '',
    placeholder: 'default',
  }));
  const error = h('div', { class: 'field-error', 'data-field': name });
  const row = h(
    'div',
    { class: 'field', 'data-field': name },
    h('label', { class: 'small' }, h('span', { class: 'key mono' }, 'durations'), ' (s; blank = the default)'),
    k.doc ? h('div', { class: 'field-help' }, k.doc) : null,
    grid,
    error,
  );
  const value = () => {
    const table = {};
    for (const [op, input] of inputs) {
      const text = input.value.trim();
      if (text !== '') table[op] = text;
    }
    return Object.keys(table).length ? table : undefined;
  };
  return { name, row, error, value };
}
