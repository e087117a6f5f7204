// Where an error of the server shows on the steer page: next to its field (`field` of the
// contract's error body), at a table of instructions, at the seeds, or for the form as a whole.
import { clear } from './util.js';

// the parser's "experiment:12: " (source and line) that a message starts with
const SITE = /^[^\s:]+:\d+(:\d+)?:\s*/;

export const withoutSite = (message) => message.replace(SITE, '');

// next to its field, a message needs neither the file's line nor the field's name
function nearText(message, field) {
  const escaped = field.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
  const near = withoutSite(message)
    .replace(new RegExp(`^${escaped}:\\s*`), '')
    .replace(/^\s*=\s*/, '');
  return near || message;
}

// places: {form, seed} elements; fields: the form's Map name -> {row, error}
export function errorDisplay(fields, places) {
  // a key the page could not show has no place for the server's errors
  const shown = (name) => fields.has(name) && !fields.get(name).problem;
  const owner = (field) => {
    if (shown(field)) return fields.get(field);
    // an instruction's entry of a table: "controller.instructions.MOVE"
    for (const table of ['controller.instructions', 'controller.durations']) {
      if (field.startsWith(`${table}.`) && shown(table)) return fields.get(table);
    }
    return null;
  };
  return function show(err) {
    for (const f of fields.values()) {
      if (f.problem) continue;
      clear(f.error);
      f.row.classList.remove('invalid');
    }
    // the seeds' place keeps what an upload said until the next upload
    clear(places.form);
    if (!err) return;
    const field = err.field || '';
    const f = owner(field);
    if (f) {
      f.error.textContent = f.name === field ? nearText(err.message, field) : withoutSite(err.message);
      f.row.classList.add('invalid');
    } else if (field.startsWith('seed')) {
      places.seed.textContent = err.message;
    } else {
      places.form.textContent = `${err.message}${err.line ? ` (line ${err.line})` : ''}`;
    }
  };
}
