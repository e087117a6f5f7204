// Small DOM and formatting helpers.

export function h(tag, attrs, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') el.className = v;
    else if (k === 'style' && typeof v === 'object') Object.assign(el.style, v);
    else if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
    else if (k === 'dataset') Object.assign(el.dataset, v);
    else if (v === true) el.setAttribute(k, '');
    else el.setAttribute(k, v);
  }
  for (const c of children.flat(Infinity)) {
    if (c === undefined || c === null || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}

export function fmt(x, digits = 3) {
  if (x === null || x === undefined || Number.isNaN(x)) return '–';
  if (typeof x !== 'number') return String(x);
  if (Number.isInteger(x)) return String(x);
  const a = Math.abs(x);
  if (a !== 0 && (a < 1e-3 || a >= 1e6)) return x.toExponential(2);
  return x.toFixed(digits);
}

export function fmtDuration(s) {
  if (s === null || s === undefined) return '–';
  s = Math.round(s);
  if (s < 60) return `${s} s`;
  if (s < 3600) return `${Math.floor(s / 60)} min ${s % 60} s`;
  return `${Math.floor(s / 3600)} h ${Math.floor((s % 3600) / 60)} min`;
}

export function statusBadge(status) {
  return h('span', { class: `badge status-${status}`, 'data-status': status }, status);
}

export function link(href, ...children) {
  return h('a', { href }, ...children);
}

// Shows a message in the page's message bar (#messages) with a button that dismisses it; a message of
// a kind other than 'error' also goes by itself after 4 s. Does nothing on a page without the bar.
export function notify(message, kind = 'error') {
  const bar = document.getElementById('messages');
  if (!bar) return;
  const item = h(
    'div',
    { class: `message ${kind}` },
    message,
    h('button', { class: 'close', onclick: () => item.remove(), title: 'dismiss' }, '×'),
  );
  bar.append(item);
  if (kind !== 'error') setTimeout(() => item.remove(), 4000);
}

export function clear(el) {
  while (el.firstChild) el.firstChild.remove();
  return el;
}
