// Steer: create an experiment from a form showing every key of the experiment file (from
// /api/schema, with default and unit), checked by the server as `sigel check` would; seed it with
// uploaded program files or individuals picked in another run; start, stop, resume.
import { api, paths, onEvent } from './api.js';
import { h, fmt, clear, notify, statusBadge, link } from './util.js';
import { controlButtons } from './controls.js';
import { picks, setPicks } from './browse.js';

const isNum = (t) => /^(int|integer|float|double|number|real)$/i.test(t || '');
const isInt = (t) => /^(int|integer)$/i.test(t || '');
const isBool = (t) => /^(bool|boolean)$/i.test(t || '');
const isArray = (t) => /^(array|list|strings|string_list|string_array|array<string>)$/i.test(t || '') || /\[\]$/.test(t || '');
const isWeights = (t) => /^weights$/i.test(t || '');
const isDurations = (t) => /^durations$/i.test(t || '');

function tomlString(s) { return JSON.stringify(String(s)); }
function tomlValue(type, raw) {
  if (isBool(type)) return raw ? 'true' : 'false';
  if (isArray(type)) {
    const items = String(raw).split(',').map((x) => x.trim()).filter(Boolean);
    return `[${items.map(tomlString).join(', ')}]`;
  }
  if (isNum(type)) {
    const v = String(raw).trim();
    if (isInt(type)) return v;
    return /^[+-]?\d+$/.test(v) ? `${v}.0` : v;
  }
  return tomlString(raw);
}
function defaultText(type, d) {
  if (d === undefined || d === null) return '';
  if (Array.isArray(d)) return d.join(', ');
  if (isBool(type)) return d ? 'true' : 'false';
  return String(d);
}
const isTop = (name) => !name || name === '' || name === 'top' || name === '(top)';

export async function steerView(root) {
  const schema = await api.get('/api/schema');
  const fields = new Map(); // field name -> {input, error, key, section, type, def}
  let weightsShown = false;
  const form = h('form', { id: 'experiment-form', class: 'steer-form', onsubmit: (ev) => ev.preventDefault() });
  const preview = h('pre', { class: 'code', id: 'toml-preview' });
  const summary = h('p', { class: 'note', id: 'check-summary' });
  const formError = h('div', { class: 'field-error', id: 'form-error' });

  // instruction weights: a table; off = no [controller.instructions] table (every opcode 1000)
  const instructions = schema.instructions || [];
  let weightDefaults = {};
  const weightDefault = (op) => (weightDefaults && weightDefaults[op] !== undefined ? weightDefaults[op] : 1000);
  for (const sec of schema.sections || []) for (const k of sec.keys) if (isWeights(k.type) && k.default && typeof k.default === 'object') weightDefaults = k.default;
  const restrict = h('input', { type: 'checkbox', name: 'restrict-instructions' });
  const weights = new Map();
  const weightGrid = h('div', { class: 'weights disabled' }, instructions.map((op) => {
    const inp = h('input', { type: 'text', value: String(weightDefault(op)), class: 'numeric', name: `controller.instructions.${op}`, disabled: true });
    weights.set(op, inp);
    return h('label', { class: 'weight' }, h('span', { class: 'mono' }, op), inp);
  }));
  const weightError = h('div', { class: 'field-error', 'data-field': 'controller.instructions' });
  restrict.onchange = () => {
    weightGrid.classList.toggle('disabled', !restrict.checked);
    for (const i of weights.values()) i.disabled = !restrict.checked;
    changed();
  };

  function weightsBlock(k) {
    return h('div', { class: 'field', 'data-field': 'controller.instructions' },
      h('label', { class: 'small' }, restrict, ' restrict the instruction set (relative weights; 0 = not allowed; unticked: the defaults below)'),
      k && k.doc ? h('div', { class: 'field-help' }, k.doc) : null,
      weightGrid, weightError);
  }

  // per-instruction durations: blank = the instruction_time / move_time default
  const durations = new Map();
  const durationError = h('div', { class: 'field-error', 'data-field': 'controller.durations' });
  function durationsBlock(k) {
    const set = (k && k.default && typeof k.default === 'object') ? k.default : {};
    const grid = h('div', { class: 'weights' }, instructions.map((op) => {
      const inp = h('input', { type: 'text', value: set[op] !== undefined ? String(set[op]) : '', placeholder: 'default', class: 'numeric', name: `controller.durations.${op}`, oninput: () => changed() });
      durations.set(op, inp);
      return h('label', { class: 'weight' }, h('span', { class: 'mono' }, op), inp);
    }));
    return h('div', { class: 'field', 'data-field': 'controller.durations' },
      h('label', { class: 'small' }, h('span', { class: 'key mono' }, 'durations'), ' (s; blank = the default)'),
      k && k.doc ? h('div', { class: 'field-help' }, k.doc) : null,
      grid, durationError);
  }

  function fieldRow(section, k) {
    const name = isTop(section) ? k.key : `${section}.${k.key}`;
    if (isWeights(k.type)) { weightsShown = true; return weightsBlock(k); }
    if (isDurations(k.type)) return durationsBlock(k);
    const type = k.type || 'string';
    const dtext = defaultText(type, k.default);
    let input;
    if (name === 'robot.model') {
      const sel = h('select', { name: `${name}.choice` },
        (schema.robots || []).map((r) => h('option', { value: r, selected: r === k.default }, r)),
        h('option', { value: '__path' }, 'a model file (path)…'));
      const path = h('input', { type: 'text', name: `${name}.path`, placeholder: '/path/to/model.xml or .urdf', class: 'hidden' });
      sel.onchange = () => { path.classList.toggle('hidden', sel.value !== '__path'); changed(); };
      input = h('span', { class: 'combo' }, sel, path);
      input.getValue = () => (sel.value === '__path' ? path.value.trim() : sel.value);
      input.setValue = (v) => { if ((schema.robots || []).includes(v)) sel.value = v; else { sel.value = '__path'; path.value = v; path.classList.remove('hidden'); } };
    } else if (Array.isArray(k.choices) && k.choices.length) {
      input = h('select', { name }, k.choices.map((c) => h('option', { value: c, selected: String(c) === dtext }, c)));
    } else if (name === 'fitness.function' && (schema.fitness || []).length) {
      input = h('select', { name }, schema.fitness.map((c) => h('option', { value: c, selected: c === dtext }, c)));
    } else if (isBool(type)) {
      input = h('input', { type: 'checkbox', name, checked: !!k.default });
    } else {
      input = h('input', { type: 'text', name, value: dtext, placeholder: isArray(type) ? 'comma-separated' : dtext, inputmode: isNum(type) ? 'decimal' : undefined, class: isNum(type) ? 'numeric' : '' });
    }
    if (!input.getValue) {
      input.getValue = () => (input.type === 'checkbox' ? input.checked : input.value);
      input.setValue = (v) => { if (input.type === 'checkbox') input.checked = !!v; else input.value = v; };
    }
    const error = h('div', { class: 'field-error', 'data-field': name });
    const shown = dtext !== '' ? dtext : (isArray(type) ? '[]' : '""');
    const meta = h('span', { class: 'field-meta' }, `default ${shown}`, k.unit ? ` ${k.unit}` : '');
    const row = h('div', { class: 'field', 'data-field': name },
      h('label', { title: k.doc || '' }, h('span', { class: 'key mono' }, k.key), input),
      h('div', { class: 'field-help' }, meta, k.doc ? h('span', { class: 'doc' }, ` · ${k.doc}`) : null),
      error);
    fields.set(name, { input, error, row, key: k.key, section, type, dtext, def: k.default });
    return row;
  }

  for (const sec of schema.sections || []) {
    if (sec.name === 'controller.instructions') continue;
    const set = h('fieldset', { 'data-section': sec.name || '' }, h('legend', {}, isTop(sec.name) ? 'experiment' : `[${sec.name}]`),
      sec.keys.map((k) => fieldRow(sec.name, k)));
    form.append(set);
    if (sec.name === 'controller' && instructions.length && !weightsShown) {
      form.append(h('fieldset', { 'data-section': 'controller.instructions' }, h('legend', {}, '[controller.instructions]'), weightsBlock(null)));
      weightsShown = true;
    }
  }

  // seeds: uploaded program files, and individuals picked on the Browse pages
  const seeds = [];
  const seedList = h('ul', { class: 'seeds', id: 'seed-list' });
  const fileInput = h('input', { type: 'file', multiple: true, id: 'seed-files', name: 'seed-files', accept: '.txt,.prog,.sigel,text/plain' });
  const seedError = h('div', { class: 'field-error', 'data-field': 'seed', id: 'seed-error' });
  fileInput.onchange = async () => {
    clear(seedError);
    for (const file of fileInput.files) {
      const text = await file.text();
      try {
        // read as the experiment being written reads it (SIGEL's text under compat = "sigel-1.3")
        const r = await api.post('/api/programs/check', { text, compat: String(value('controller.compat') || 'none') });
        const count = r.programs > 1 ? `${r.programs} programs, ` : '';
        seeds.push({ kind: 'file', name: file.name, text, info: `${count}${r.length} lines, ${r.effective_length} effective` });
      } catch (err) {
        const message = err.message.replace(/^[^\s:]+:\d+(:\d+)?:\s*/, '');
        seedError.append(h('div', {}, `${file.name}${err.line ? `, line ${err.line}` : ''}: ${message}`));
      }
    }
    fileInput.value = '';
    drawSeeds();
  };
  function drawSeeds() {
    clear(seedList);
    const picked = picks();
    const all = [...seeds.map((s, i) => ({ ...s, remove: () => { seeds.splice(i, 1); drawSeeds(); } })),
      ...picked.map((p, i) => ({ kind: 'pick', name: `${p.experiment} run ${p.run} #${p.individual}`, info: `fitness ${fmt(p.fitness, 4)}`,
        remove: () => { picked.splice(i, 1); setPicks(picked); drawSeeds(); } }))];
    if (!all.length) seedList.append(h('li', { class: 'empty' }, 'No seeds: generation 0 is random.'));
    for (const s of all) {
      seedList.append(h('li', {}, h('span', { class: 'mono' }, s.name), ' ', h('span', { class: 'sub' }, s.info), ' ',
        h('button', { type: 'button', class: 'link', onclick: s.remove, title: 'remove' }, '×')));
    }
    changed();
  }

  function value(name) { const f = fields.get(name); return f ? f.input.getValue() : undefined; }
  function toml() {
    const out = new Map(); // section -> lines
    for (const [name, f] of fields) {
      const v = f.input.getValue();
      const same = isBool(f.type) ? v === !!f.def : String(v).trim() === f.dtext;
      if (same && name !== 'name') continue;
      if (!isBool(f.type) && String(v).trim() === '' && f.dtext !== '' && !isArray(f.type)) continue;
      const sec = isTop(f.section) ? '' : f.section;
      if (!out.has(sec)) out.set(sec, []);
      out.get(sec).push(`${f.key} = ${tomlValue(f.type, v)}`);
    }
    const durationLines = [];
    for (const [op, inp] of durations) if (inp.value.trim() !== '') durationLines.push(`${op} = ${tomlValue('number', inp.value)}`);
    if (durationLines.length) out.set('controller.durations', durationLines);
    if (restrict.checked) {
      const lines = [];
      for (const [op, inp] of weights) if (inp.value.trim() !== '' && inp.value.trim() !== '0') lines.push(`${op} = ${inp.value.trim()}`);
      out.set('controller.instructions', lines);
    }
    const nSeeds = seeds.length + picks().length;
    const lines = [...(out.get('') || [])];
    const order = [...(schema.sections || []).map((s) => s.name).filter((n) => !isTop(n))];
    if (!order.includes('controller.instructions')) order.splice(order.indexOf('controller') + 1, 0, 'controller.instructions');
    if (!order.includes('controller.durations')) order.splice(order.indexOf('controller') + 1, 0, 'controller.durations');
    for (const sec of order) {
      if (!out.has(sec) || !out.get(sec).length) continue;
      lines.push('', `[${sec}]`, ...out.get(sec));
    }
    void nSeeds;
    return `${lines.join('\n')}\n`;
  }

  let timer = null;
  let seq = 0;
  function changed() {
    preview.textContent = toml();
    clearTimeout(timer);
    timer = setTimeout(check, 350);
  }
  function showError(err) {
    for (const f of fields.values()) { clear(f.error); f.row.classList.remove('invalid'); }
    clear(weightError); clear(durationError); clear(formError);
    if (!err) return;
    const field = err.field || '';
    const f = fields.get(field) || fields.get(field.replace(/^experiment\./, ''));
    const text = `${err.message}${err.line && !f ? ` (line ${err.line})` : ''}`;
    // next to its field, the message needs neither the file's line nor the field's name
    const near = err.message.replace(/^[^\s:]+:\d+(:\d+)?:\s*/, '').replace(new RegExp(`^${field.replace(/\./g, '\\.')}:\\s*`), '').replace(/^\s*=\s*/, '') || err.message;
    if (f) { f.error.textContent = near; f.row.classList.add('invalid'); }
    else if (field.startsWith('controller.instructions')) weightError.textContent = text;
    else if (field.startsWith('controller.durations')) durationError.textContent = text;
    else if (field === 'seed' || field.startsWith('seed')) seedError.textContent = text;
    else formError.textContent = text;
  }
  async function check() {
    const my = ++seq;
    try {
      const r = await api.post('/api/check', { toml: toml() });
      if (my !== seq) return;
      showError(null);
      summary.textContent = r.summary ? `✓ ${typeof r.summary === 'string' ? r.summary : JSON.stringify(r.summary)}` : '✓ valid';
      summary.className = 'note ok';
      return true;
    } catch (err) {
      if (my !== seq) return;
      showError(err);
      summary.textContent = `✗ ${err.message}`;
      summary.className = 'note bad';
      return false;
    }
  }

  const createBtn = h('button', { type: 'button', class: 'btn primary', id: 'create' }, 'Create experiment');
  const startToo = h('input', { type: 'checkbox', id: 'start-after', checked: false });
  createBtn.onclick = async () => {
    createBtn.disabled = true;
    try {
      const seed = [...seeds.map((s) => ({ text: s.text })), ...picks().map((p) => ({ experiment: p.experiment, run: p.run, individual: p.individual }))];
      const name = String(value('name') || '').trim();
      const r = await api.post(paths.experiments(), { name, toml: toml(), seed });
      showError(null);
      notify(`created ${r.id}`, 'info');
      if (picks().length) setPicks([]);
      seeds.length = 0;
      drawSeeds();
      if (startToo.checked) await api.post(paths.start(r.id), {});
      await drawMine(r.id);
    } catch (err) {
      showError(err.field ? err : (err.status === 409 ? { ...err, message: err.message, field: 'name' } : err));
      if (!err.field && err.status !== 409) formError.textContent = err.message;
    } finally {
      createBtn.disabled = false;
    }
  };

  form.addEventListener('input', changed);
  form.addEventListener('change', changed);

  // the experiments this server created, with their buttons
  const mine = h('tbody');
  async function drawMine(highlight) {
    const list = (await api.get(paths.experiments())).filter((e) => e.writable);
    clear(mine);
    if (!list.length) mine.append(h('tr', {}, h('td', { colspan: 4, class: 'empty' }, 'None yet.')));
    for (const e of list) {
      mine.append(h('tr', { 'data-id': e.id, class: e.id === highlight ? 'highlight' : '' },
        h('td', {}, link(`#/experiment/${encodeURIComponent(e.id)}`, e.id)), h('td', {}, statusBadge(e.status)),
        h('td', { class: 'num' }, `${e.generation ?? '–'} / ${e.generations}`), h('td', {}, controlButtons(e, () => drawMine()))));
    }
  }
  let t2 = null;
  const offS = onEvent('status', () => { clearTimeout(t2); t2 = setTimeout(() => drawMine(), 200); });
  const offP = onEvent('progress', () => { if (!t2) t2 = setTimeout(() => { t2 = null; drawMine(); }, 1000); });

  root.append(h('div', { class: 'columns steer' },
    h('section', { class: 'card' }, h('h2', {}, 'New experiment'),
      h('p', { class: 'note' }, 'Every key of the experiment file with its default; only what you change is written. The server checks it as sigel check does.'),
      form),
    h('div', { class: 'side' },
      h('section', { class: 'card' }, h('h3', {}, 'Seeds for generation 0'),
        h('p', { class: 'note' }, 'Program files, and individuals ticked on a population page (the paper\'s experiment 5).'),
        h('div', { class: 'field', 'data-field': 'seed' }, h('label', {}, h('span', { class: 'key' }, 'program files'), fileInput), seedError),
        seedList),
      h('section', { class: 'card' }, h('h3', {}, 'Experiment file'), preview, summary, formError,
        h('div', { class: 'actions' }, createBtn, h('label', { class: 'small' }, startToo, ' start it'))),
      h('section', { class: 'card' }, h('h3', {}, 'Created here'),
        h('table', { class: 'grid', id: 'mine' }, h('thead', {}, h('tr', {}, h('th', {}, 'experiment'), h('th', {}, 'status'), h('th', { class: 'num' }, 'generation'), h('th', {}, ''))), mine)))));
  drawSeeds();
  await drawMine();
  await check();
  return () => { offS(); offP(); clearTimeout(timer); clearTimeout(t2); };
}
