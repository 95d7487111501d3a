// The 2-D plots (uPlot draws them, axes and ticks included): the lobe against the angle on a
// linear and on a log scale, its error against exact x^n, and the polar lobe.

import uPlot from 'uplot';
import { lobeWidthDegrees, polarCurve } from './curves.js';

const SYNC = uPlot.sync('cubicbrdf-angle');
// a lobe above this (the cubic outside its epicentre reaches 20 and more) runs off the top of the
// linear and polar plots, so that the others stay readable; the error plot is never cut
export const Y_CAP = 1.5;

function seriesFor(names, colours, labels) {
  return [
    { label: 'θ (°)', value: (u, v) => (v == null ? '–' : v.toFixed(3)) },
    { label: 'exact', stroke: colours.exact || '#000', width: 2, value: (u, v) => fmt(v) },
    ...names.map((name) => ({ label: labels[name], stroke: colours[name], width: 1.5, value: (u, v) => fmt(v) })),
  ];
}

function fmt(v) {
  if (v == null || Number.isNaN(v)) return '–';
  return Math.abs(v) >= 1e-3 || v === 0 ? v.toPrecision(4) : v.toExponential(3);
}

// the log plot: whole decades from 1e-16 up; a tick, label and grid line on every k-th decade,
// k the smallest that leaves 18 px between labels (uPlot's log splits are every 1..9 x 10^j)
function decades(u, lo, hi) {
  const bottom = Math.floor(Math.log10(Math.max(lo || 1e-16, 1e-16)));
  const top = Math.ceil(Math.log10(Math.max(hi || 1, 1)));
  return [10 ** bottom, 10 ** top];
}
function decadeStep(u) {
  const span = Math.log10(u.scales.y.max / u.scales.y.min);
  const px = u.bbox.height / uPlot.pxRatio;
  return Math.max(1, Math.ceil((span * 18) / Math.max(px, 1)));
}
const exponentOf = (v) => Math.round(Math.log10(v));
const isDecade = (v) => v > 0 && Math.abs(Math.log10(v) - exponentOf(v)) < 1e-9;
const decadeSplits = (u, splits) => {
  const step = decadeStep(u);
  return splits.map((v) => (v !== null && isDecade(v) && exponentOf(v) % step === 0 ? v : null));
};
const everyDecade = {
  filter: decadeSplits,
  grid: { filter: decadeSplits },
  ticks: { filter: decadeSplits },
  values: (u, splits) => {
    const kept = decadeSplits(u, splits);
    return kept.map((v) => (v === null ? null : v === 1 ? '1' : `1e${exponentOf(v)}`));
  },
};

export class Plots {
  constructor(elements, { colours, labels, width = 380, height = 220 }) {
    this.el = elements;
    this.colours = colours;
    this.labels = labels;
    this.size = { width, height };
    this.plots = null;
    this.names = null;
    this.narrowEnd = 90;
  }

  _build(names) {
    if (this.plots) Object.values(this.plots).forEach((p) => p.destroy());
    const { width, height } = this.size;
    const series = seriesFor(names, this.colours, this.labels);
    const cursor = { sync: { key: SYNC.key } };
    // the x range: the plot's own span, or the span the user dragged (uPlot asks with the requested
    // min/max: a zoom is a request inside the data; new data and a double-click ask for all of it)
    const zoomable = (span) => (u, min, max) => {
      const xs = u.data[0];
      const all = min == null || max == null || !xs.length || (min <= xs[0] && max >= xs[xs.length - 1]);
      return all ? span() : [min, max];
    };
    const narrowX = { time: false, range: zoomable(() => [0, this.narrowEnd]) };
    const axisX = { label: 'angle θ between N and H (degrees)' };
    const empty = [[], [], ...names.map(() => [])];
    this.plots = {
      lobe: new uPlot({
        title: 'lobe f(cos θ)', width, height, cursor, series,
        scales: { x: narrowX, y: { range: (u, lo, hi) => [0, Math.min(Y_CAP, Math.max(1.05, 1.05 * hi))] } },
        axes: [axisX, { label: 'f' }],
      }, empty, this.el.lobe),
      log: new uPlot({
        title: 'lobe, log scale', width, height, cursor, series, legend: { show: false },
        scales: { x: { time: false, range: zoomable(() => [0, 90]) }, y: { distr: 3, log: 10, range: decades } },
        axes: [axisX, { label: 'f', size: 60, ...everyDecade }],
      }, empty, this.el.log),
      error: new uPlot({
        title: 'error f − xⁿ', width, height, cursor, legend: { show: false },
        series: [series[0], ...series.slice(2)],
        scales: { x: narrowX, y: { range: (u, lo, hi) => { const r = Math.max(Math.abs(lo), Math.abs(hi), 1e-12); return [-r * 1.05, r * 1.05]; } } },
        axes: [axisX, { label: 'f − xⁿ', size: 70 }],
      }, [[], ...names.map(() => [])], this.el.error),
      polar: new uPlot({
        title: 'polar lobe (f sin θ, f cos θ)', mode: 2, width: 2 * height, height, legend: { show: false },
        cursor: { drag: { x: false, y: false } },
        scales: { x: { time: false, range: () => [-this.polarR, this.polarR] }, y: { range: () => [0, this.polarR] } },
        axes: [{ label: 'f sin θ' }, { label: 'f cos θ' }],
        series: [{}, ...['exact', ...names].map((name) => ({
          label: name === 'exact' ? 'exact' : this.labels[name], stroke: this.colours[name] || '#000',
          width: name === 'exact' ? 2 : 1.5, paths: uPlot.paths.linear(), points: { show: false },
        }))],
      }, [null, ...['exact', ...names].map(() => [[], []])], this.el.polar),
    };
    this.names = names.slice();
  }

  // the x range each plot shows now, [min, max] (for tests and scripts)
  xRanges() {
    return Object.fromEntries(Object.entries(this.plots || {}).map(([k, p]) => [k, [p.scales.x.min, p.scales.x.max]]));
  }

  // redraw from the page's curves (curves.js) for these models
  update(models, names, curves) {
    if (!this.names || this.names.join() !== names.join()) this._build(names);
    this.narrowEnd = Math.min(90, 6 * lobeWidthDegrees(curves.n));
    const angles = Array.from(curves.angles);
    const exact = Array.from(curves.exact);
    const values = names.map((m) => Array.from(curves.models[m]));
    const positive = (a) => a.map((v) => (v > 0 ? v : null)); // log scale: no zero or negative value
    this.plots.lobe.setData([angles, exact, ...values]);
    this.plots.log.setData([angles, positive(exact), ...values.map(positive)]);
    this.plots.error.setData([angles, ...names.map((m) => Array.from(curves.error[m]))]);
    const polar = ['exact', ...names].map((m) => polarCurve(models, m, curves.n).map((a) => Array.from(a)));
    let r = 1;
    for (const [xs, ys] of polar) for (let i = 0; i < ys.length; i++) r = Math.max(r, Math.abs(xs[i]), ys[i]);
    this.polarR = 1.05 * Math.min(Number.isFinite(r) ? r : 1, Y_CAP);
    this.plots.polar.setData([null, ...polar]);
    return polar;
  }
}
