// The dashboard's client of the JSON API (docs/dashboard-api.md). If the page's URL carries
// ?token=…, every request sends it as a bearer token, and EventSource/download URLs carry it.

const token = new URLSearchParams(location.search).get('token');

export class ApiError extends Error {
  constructor(status, body) {
    super(body && body.error ? body.error : `HTTP ${status}`);
    this.status = status;
    this.field = body ? body.field : undefined;
    this.line = body ? body.line : undefined;
  }
}

// the server sends 64-bit values (run seeds) as strings, so JSON.parse loses no digit; an answer
// that is not JSON is an error of its own rather than an empty result
function parseJson(text, status, path) {
  try {
    return JSON.parse(text);
  } catch {
    throw new ApiError(status, { error: `HTTP ${status}: the answer to ${path} is not JSON` });
  }
}

function headers(extra) {
  const h = Object.assign({}, extra || {});
  if (token) h.Authorization = `Bearer ${token}`;
  return h;
}

// A URL for things the browser fetches by itself (EventSource, links, <video>).
export function url(path, params) {
  const u = new URL(path, location.origin);
  for (const [k, v] of Object.entries(params || {})) {
    if (v !== undefined && v !== null && v !== '') u.searchParams.set(k, v);
  }
  if (token) u.searchParams.set('token', token);
  return u.pathname + u.search;
}

async function request(method, path, body, params) {
  const init = { method, headers: headers(body !== undefined ? { 'Content-Type': 'application/json' } : {}) };
  if (body !== undefined) init.body = JSON.stringify(body);
  const u = new URL(path, location.origin);
  for (const [k, v] of Object.entries(params || {})) {
    if (v !== undefined && v !== null && v !== '') u.searchParams.set(k, v);
  }
  const res = await fetch(u.pathname + u.search, init);
  const type = res.headers.get('Content-Type') || '';
  let data = null;
  if (type.includes('json')) {
    data = parseJson(await res.text(), res.status, path);
  } else {
    const text = await res.text();
    data = res.ok ? text : { error: text || `HTTP ${res.status}` };
  }
  if (!res.ok) throw new ApiError(res.status, data);
  return data;
}

export const api = {
  get: (path, params) => request('GET', path, undefined, params),
  post: (path, body) => request('POST', path, body === undefined ? {} : body),
};

const enc = encodeURIComponent;
export const paths = {
  schema: () => '/api/schema',
  check: () => '/api/check',
  format: () => '/api/format',
  checkPrograms: () => '/api/programs/check',
  experiments: () => '/api/experiments',
  experiment: (id) => `/api/experiments/${enc(id)}`,
  stats: (id) => `/api/experiments/${enc(id)}/stats`,
  population: (id, run) => `/api/experiments/${enc(id)}/runs/${run}/population`,
  individual: (id, run, iid) => `/api/experiments/${enc(id)}/runs/${run}/individuals/${iid}`,
  program: (id, run, iid) => `/api/experiments/${enc(id)}/runs/${run}/individuals/${iid}/program`,
  replay: (id, run, iid) => `/api/experiments/${enc(id)}/runs/${run}/individuals/${iid}/replay`,
  video: (id, run, iid) => `/api/experiments/${enc(id)}/runs/${run}/individuals/${iid}/video.mp4`,
  start: (id) => `/api/experiments/${enc(id)}/start`,
  stop: (id) => `/api/experiments/${enc(id)}/stop`,
};

// One shared EventSource for the whole page; listeners subscribe by event name.
let source = null;
const listeners = { progress: new Set(), status: new Set(), open: new Set(), error: new Set() };

function ensureSource() {
  if (source) return;
  source = new EventSource(url('/api/events'));
  for (const name of ['progress', 'status']) {
    source.addEventListener(name, (ev) => {
      let data;
      try {
        data = JSON.parse(ev.data);
      } catch {
        return;
      }
      for (const fn of listeners[name]) fn(data);
    });
  }
  source.onopen = () => {
    for (const fn of listeners.open) fn();
  };
  source.onerror = () => {
    for (const fn of listeners.error) fn();
  };
}

export function onEvent(name, fn) {
  ensureSource();
  listeners[name].add(fn);
  return () => listeners[name].delete(fn);
}
