// Line charts with uPlot: fitness curves (best and mean, ± standard error across runs) of one or
// several experiments on one chart, and plain time series for the replay's traces.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

export const palette = [
  '#2563eb',
  '#dc2626',
  '#059669',
  '#d97706',
  '#7c3aed',
  '#0891b2',
  '#db2777',
  '#4b5563',
  '#65a30d',
  '#9333ea',
];

function alpha(hex, a) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${(n >> 16) & 255},${(n >> 8) & 255},${n & 255},${a})`;
}

function autoSize(el, plot, height) {
  const ro = new ResizeObserver(() => {
    const w = Math.max(200, el.clientWidth);
    if (Math.abs(plot.width - w) > 1) plot.setSize({ width: w, height });
  });
  ro.observe(el);
  return ro;
}

// experiments: [{id, stats}] where stats is the /stats answer. Draws best (solid) and mean
// (dashed) per experiment with a ± standard error band each.
export class FitnessChart {
  constructor(el, { height = 320, showMean = true, title } = {}) {
    this.el = el;
    this.height = height;
    this.showMean = showMean;
    this.title = title;
    this.plot = null;
    this.key = '';
    this.el.classList.add('chart');
  }

  // experiments: [{id, stats, generations (optional: the x axis runs to it)}]
  update(experiments) {
    const gens = new Set();
    for (const e of experiments) for (const p of e.stats.summary || []) gens.add(p.generation);
    // the x axis runs to the experiments' last generation: a live run's curve grows into it
    const last = Math.max(0, ...experiments.map((e) => e.generations || 0));
    if (gens.size && last > Math.max(...gens)) gens.add(last);
    const xs = [...gens].sort((a, b) => a - b);
    const index = new Map(xs.map((g, i) => [g, i]));
    const data = [xs];
    const series = [{ label: 'generation' }];
    const bands = [];
    let points = 0;
    experiments.forEach((e, k) => {
      const color = palette[k % palette.length];
      const cols = { best: [], bestHi: [], bestLo: [], mean: [], meanHi: [], meanLo: [] };
      for (const c of Object.values(cols)) ((c.length = xs.length), c.fill(null));
      for (const p of e.stats.summary || []) {
        const i = index.get(p.generation);
        cols.best[i] = p.best_mean;
        cols.bestHi[i] = p.best_mean + p.best_se;
        cols.bestLo[i] = p.best_mean - p.best_se;
        cols.mean[i] = p.mean_mean;
        cols.meanHi[i] = p.mean_mean + p.mean_se;
        cols.meanLo[i] = p.mean_mean - p.mean_se;
        points++;
      }
      const n = Math.max(0, ...(e.stats.summary || []).map((p) => p.n));
      const suffix = experiments.length > 1 ? `${e.id} ` : '';
      const base = data.length;
      data.push(cols.best, cols.bestHi, cols.bestLo);
      series.push(
        {
          label: `${suffix}best${n > 1 ? ` (mean of ${n} runs)` : ''}`,
          stroke: color,
          width: 2,
          points: { show: xs.length <= 30 },
          value: (u, v) => fmtv(v),
        },
        {
          label: `${suffix}best + se`,
          stroke: alpha(color, 0.25),
          width: 0.5,
          points: { show: false },
          value: (u, v) => fmtv(v),
        },
        {
          label: `${suffix}best − se`,
          stroke: alpha(color, 0.25),
          width: 0.5,
          points: { show: false },
          value: (u, v) => fmtv(v),
        },
      );
      bands.push({ series: [base + 1, base + 2], fill: alpha(color, 0.14) });
      if (this.showMean) {
        const m = data.length;
        data.push(cols.mean, cols.meanHi, cols.meanLo);
        series.push(
          {
            label: `${suffix}mean`,
            stroke: color,
            width: 1.5,
            dash: [6, 4],
            points: { show: false },
            value: (u, v) => fmtv(v),
          },
          {
            label: `${suffix}mean + se`,
            stroke: alpha(color, 0.18),
            width: 0.5,
            points: { show: false },
            value: (u, v) => fmtv(v),
          },
          {
            label: `${suffix}mean − se`,
            stroke: alpha(color, 0.18),
            width: 0.5,
            points: { show: false },
            value: (u, v) => fmtv(v),
          },
        );
        bands.push({ series: [m + 1, m + 2], fill: alpha(color, 0.07) });
      }
    });
    this.el.dataset.points = String(points);
    this.el.dataset.series = String(experiments.length);
    const key = series.map((s) => s.label).join('|');
    if (this.plot && key === this.key) {
      this.plot.setData(data);
      return;
    }
    this.key = key;
    this.destroy();
    const opts = {
      title: this.title,
      width: Math.max(200, this.el.clientWidth || 600),
      height: this.height,
      series,
      bands,
      scales: { x: { time: false } },
      axes: [
        {
          label: 'generation',
          grid: { stroke: '#eef0f3' },
          incrs: generationSteps,
          values: (u, v) => v.map((x) => String(x)),
        },
        { label: 'fitness', grid: { stroke: '#eef0f3' }, size: 60 },
      ],
      legend: { live: true },
      cursor: { drag: { x: true, y: false } },
    };
    this.plot = new uPlot(opts, data, this.el);
    // the ± se bounds are drawn as bands; hide their own legend entries
    this.plot.root.querySelectorAll('.u-legend .u-series').forEach((row, i) => {
      if (series[i] && /[+−] se$/.test(series[i].label)) row.style.display = 'none';
    });
    this.ro = autoSize(this.el, this.plot, this.height);
  }

  destroy() {
    if (this.ro) this.ro.disconnect();
    if (this.plot) this.plot.destroy();
    this.plot = null;
  }
}

export const generationSteps = [1, 2, 5, 10, 20, 25, 50, 100, 200, 250, 500, 1000, 2000, 5000, 10000];

function fmtv(v) {
  return v === null || v === undefined ? '–' : v.toFixed(4);
}

// A simple multi-series time chart with a vertical cursor at a given time (the replay's traces).
export class TraceChart {
  constructor(el, { height = 160, title, yRange } = {}) {
    this.el = el;
    this.height = height;
    this.title = title;
    this.yRange = yRange;
    this.el.classList.add('chart');
    this.cursorT = 0;
  }

  set(t, columns, names) {
    const data = [t, ...columns];
    const series = [{ label: 't (s)', value: (u, v) => (v === null ? '–' : v.toFixed(2)) }];
    names.forEach((n, i) =>
      series.push({
        label: n,
        stroke: palette[i % palette.length],
        width: 1.25,
        value: (u, v) => (v === null || v === undefined ? '–' : v.toFixed(3)),
      }),
    );
    if (this.plot) this.plot.destroy();
    const self = this;
    const opts = {
      title: this.title,
      width: Math.max(200, this.el.clientWidth || 400),
      height: this.height,
      series,
      scales: { x: { time: false }, y: this.yRange ? { range: this.yRange } : {} },
      axes: [{ grid: { stroke: '#eef0f3' } }, { grid: { stroke: '#eef0f3' }, size: 45 }],
      legend: { show: names.length <= 24, live: false },
      cursor: { show: false },
      hooks: {
        draw: [
          (u) => {
            const x = u.valToPos(self.cursorT, 'x', true);
            const { ctx } = u;
            ctx.save();
            ctx.strokeStyle = '#111827';
            ctx.lineWidth = 1.5 * devicePixelRatio;
            ctx.beginPath();
            ctx.moveTo(x, u.bbox.top);
            ctx.lineTo(x, u.bbox.top + u.bbox.height);
            ctx.stroke();
            ctx.restore();
          },
        ],
      },
    };
    this.plot = new uPlot(opts, data, this.el);
    if (this.ro) this.ro.disconnect();
    this.ro = autoSize(this.el, this.plot, this.height);
  }

  setCursor(t) {
    this.cursorT = t;
    if (this.plot) this.plot.redraw(false, false);
  }

  destroy() {
    if (this.ro) this.ro.disconnect();
    if (this.plot) this.plot.destroy();
    this.plot = null;
  }
}
