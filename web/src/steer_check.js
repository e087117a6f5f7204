// The steer form's live check: a moment after the last change, the server writes the experiment
// file from the form's values (shown as the preview) and checks it as `sigel check` does.
import { api, paths } from './api.js';

const DELAY_MS = 350;

// values(): the form's values; show(err | null): places an error; preview, summary: elements.
// {changed(), run(): true when valid, dispose()}
export function liveCheck({ values, show, preview, summary }) {
  let timer = null;
  let seq = 0;
  const report = (ok, text) => {
    summary.textContent = `${ok ? '✓' : '✗'} ${text}`;
    summary.className = `note ${ok ? 'ok' : 'bad'}`;
  };
  async function run() {
    clearTimeout(timer);
    const my = ++seq;
    const body = { values: values() };
    let step = 'format';
    try {
      const { toml } = await api.post(paths.format(), body);
      if (my !== seq) return false;
      preview.textContent = toml;
      step = 'check';
      const r = await api.post(paths.check(), body);
      if (my !== seq) return false;
      show(null);
      report(true, r.summary);
      return true;
    } catch (err) {
      if (my !== seq) return false;
      // values the server cannot write have no text: an old one would mislead
      if (step === 'format') preview.textContent = '';
      show(err);
      report(false, err.message);
      return false;
    }
  }
  return {
    changed() {
      clearTimeout(timer);
      timer = setTimeout(run, DELAY_MS);
    },
    run,
    dispose: () => clearTimeout(timer),
  };
}
