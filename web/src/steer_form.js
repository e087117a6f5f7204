// The steer form: a fieldset per section of /api/schema, a row per key with its default, and the
// experiment as the JSON values of the keys changed (the body's `values` of /api/format, /api/check
// and POST /api/experiments), which the server writes as the experiment file.
import { h } from './util.js';
import { keyField } from './steer_fields.js';
import { durationsField, weightsField } from './steer_instructions.js';
import { isTopLevel } from './steer_schema.js';

function fieldFor(schema, section, k) {
  if (k.type === 'weights') return weightsField(schema.instructions, k);
  if (k.type === 'durations') return durationsField(schema.instructions, k);
  return keyField(section, k, schema.robots);
}

function sectionSet(section, fields) {
  return h(
    'fieldset',
    { 'data-section': section.name },
    h('legend', {}, isTopLevel(section.name) ? 'experiment' : `[${section.name}]`),
    fields.map((f) => f.row),
  );
}

// {element, fields: Map name -> field, problems: what the page cannot show, values(), read(name)}
export function experimentForm(schema) {
  const fields = new Map();
  const element = h('form', { id: 'experiment-form', class: 'steer-form', onsubmit: (ev) => ev.preventDefault() });
  for (const section of schema.sections) {
    const own = section.keys.map((k) => fieldFor(schema, section.name, k));
    for (const f of own) fields.set(f.name, f);
    element.append(sectionSet(section, own));
  }
  const values = () => {
    const out = {};
    for (const [name, f] of fields) {
      const v = f.value();
      if (v !== undefined) out[name] = v;
    }
    return out;
  };
  const problems = [...fields.values()].filter((f) => f.problem).map((f) => f.problem);
  // what an input shows now, default or not (the seeds are read by the experiment's compat)
  const read = (name) => fields.get(name).read();
  return { element, fields, problems, values, read };
}
