// The explorer page: controls, views, plots and numbers, all driven by one state object.
//
// Every lobe value on the page comes from the two generated modules: the curves and numbers from
// generated/cubicbrdf.js (MODELS[name].evaluate, translated from the package's GLSL), the views
// from generated/three-patch.js (the patched MeshPhongMaterial). config.json holds only the
// registry's default selection, figure colours and, with --bench, measured GL costs.

import { MODELS } from '../generated/cubicbrdf.js';
import * as patch from '../generated/three-patch.js';
import { lobeCurves } from './curves.js';
import { modelErrors } from './errors.js';
import { Plots } from './plots.js';
import { N_MAX, N_MIN, canonical, defaultState, formatHash, lightAngles, lightDirection, parseHash, wrapDegrees } from './state.js';
import { Views } from './views.js';

const $ = (id) => document.getElementById(id);
const config = await (await fetch('config.json')).json();
const NAMES = Object.keys(MODELS); // registry order
const PATCHED = new Set(Object.keys(patch.MODELS || MODELS));
// a model with free options (power_k's k) is shown at their defaults, and says so
const atDefaults = (m) => Object.entries(MODELS[m].options || {}).map(([k, v]) => `${k} = ${v}`).join(', ');
const labels = Object.fromEntries(NAMES.map((m) => [m, (MODELS[m].label || m) + (atDefaults(m) ? ` (at ${atDefaults(m)})` : '')]));
const PALETTE = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
const colours = Object.fromEntries(NAMES.map((m, i) => [m, config.colours[m] || config.colours[m.split(':')[0]] || PALETTE[i % PALETTE.length]]));
const idFor = (name) => `model-${name.replace(/[^A-Za-z0-9_-]/g, '-')}`;

// ---------------------------------------------------------------------------- controls
const exponent = $('exponent');
const exponentValue = $('exponent-value');
exponent.min = 0; exponent.max = 1000 * Math.log10(N_MAX); exponent.step = 10;
exponentValue.min = N_MIN; exponentValue.max = N_MAX;

const toggles = $('model-toggles');
for (const name of NAMES) {
  const label = document.createElement('label');
  label.className = 'toggle';
  label.innerHTML = `<input type="checkbox" id="${idFor(name)}" data-model="${name}"> <span class="swatch"></span> <span class="name"></span>`;
  label.querySelector('.name').textContent = labels[name];
  label.querySelector('.swatch').style.background = colours[name];
  label.title = MODELS[name].reference || '';
  toggles.append(label);
}

let state = defaultState(config.defaults, NAMES);
{
  const { state: restored, problems } = parseHash(location.hash, state, NAMES);
  state = restored;
  showProblems(problems);
}

// what a permalink got wrong: a banner at the top of the page (sticky, so it is seen wherever the page is scrolled)
function showProblems(problems) {
  $('problems-text').textContent = problems.length ? `Permalink: ${problems.join('; ')}.` : '';
  $('problems').hidden = problems.length === 0;
}
$('problems-dismiss').addEventListener('click', () => { $('problems').hidden = true; });

// ---------------------------------------------------------------------------- views
let views;
try {
  views = new Views($('gl'), patch, { onLightDrag: (dir) => update({ light: lightAngles(dir) }) });
} catch (error) { // no WebGL 2: say so where the views would be; plots and numbers still work
  const note = document.createElement('p');
  note.id = 'gl-problem';
  note.textContent = `No views: this browser gives no WebGL 2 context (${error.message}).`;
  $('views').prepend(note);
  const none = () => {};
  views = { attach: none, setExponent: none, setScene: none, setLight: none, setGain: none, pending: false, frames: 0 };
}

function buildCards() {
  const holder = $('view-cards');
  holder.replaceChildren();
  for (const name of state.models) {
    const card = document.createElement('figure');
    card.className = 'card';
    card.innerHTML = `<figcaption><span class="swatch"></span> <span class="name"></span></figcaption>
      <div class="pair">
        <div class="view" tabindex="0"></div>
        <div class="diff" tabindex="0"></div>
      </div>
      <div class="pair-labels"><span>model</span><span class="gain-label"></span></div>`;
    card.querySelector('.name').textContent = labels[name];
    card.querySelector('.swatch').style.background = colours[name];
    const view = card.querySelector('.view');
    const diff = card.querySelector('.diff');
    if (PATCHED.has(name)) {
      view.dataset.model = name;
      diff.dataset.diff = name;
      view.setAttribute('aria-label', `${labels[name]}: rendered view (drag to orbit, Shift-drag or arrows to move the light)`);
      diff.setAttribute('aria-label', `${labels[name]} minus three.js's own pow, times the gain`);
    } else {
      view.textContent = 'no three.js shader for this model';
    }
    holder.append(card);
  }
  views.attach([...document.querySelectorAll('.view[data-model], .diff[data-diff]')]);
}

// arrow keys on a focused view move the light (Shift + arrows orbit, OrbitControls)
document.addEventListener('keydown', (event) => {
  if (!event.target.matches?.('.view, .diff') || event.shiftKey || event.ctrlKey || event.metaKey || event.altKey) return;
  const step = { ArrowLeft: [-5, 0], ArrowRight: [5, 0], ArrowUp: [0, 5], ArrowDown: [0, -5] }[event.key];
  if (!step) return;
  event.preventDefault();
  update({ light: { azimuth: wrapDegrees(state.light.azimuth + step[0]), elevation: Math.max(-90, Math.min(90, state.light.elevation + step[1])) } });
});

// ---------------------------------------------------------------------------- plots and numbers
const plots = new Plots({ lobe: $('plot-lobe'), log: $('plot-log'), error: $('plot-error'), polar: $('plot-polar') },
  { colours, labels, width: 400, height: 210 });

function fmt(v, digits = 4) {
  if (v === undefined || v === null || Number.isNaN(v)) return '–';
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '−∞';
  return v !== 0 && (Math.abs(v) < 1e-3 || Math.abs(v) >= 1e5) ? v.toExponential(digits - 1) : v.toPrecision(digits);
}

function opsText(ops) {
  if (ops === undefined || ops === null) return '–';
  if (typeof ops === 'number') return String(ops);
  const parts = Object.entries(ops).filter(([, k]) => k);
  const total = parts.reduce((s, [, k]) => s + k, 0);
  return `${total} (${parts.map(([kind, k]) => `${k} ${kind}`).join(', ')})`;
}

function benchText(name) {
  const row = config.bench?.models?.[name];
  if (!row) return config.bench ? 'not measured' : '–';
  const ratio = row.ratio_to_pow !== undefined ? ` (${row.ratio_to_pow.toFixed(2)}× pow)` : '';
  return `${row.marginal_ms.toFixed(2)} ms${ratio}`;
}

function updateNumbers(errors) {
  const body = $('numbers-body');
  body.replaceChildren();
  for (const name of ['exact', ...state.models.filter((m) => m !== 'exact')]) {
    const e = errors[name];
    const tr = document.createElement('tr');
    tr.dataset.model = name;
    const angle = (x) => (Number.isFinite(x) ? ` at θ = ${fmt((Math.acos(Math.min(1, x)) * 180) / Math.PI, 3)}°` : '');
    const cells = [
      [labels[name], 'name'],
      [fmt(e.wholeLobeAbs.value), 'whole-lobe-abs', angle(e.wholeLobeAbs.x)],
      [fmt(e.epicentreRel.value), 'epicentre-rel', angle(e.epicentreRel.x)],
      [opsText(MODELS[name].ops), 'ops'],
      [benchText(name), 'gl-cost'],
    ];
    for (const [text, measure, title] of cells) {
      const td = document.createElement(measure === 'name' ? 'th' : 'td');
      td.textContent = text;
      td.dataset.measure = measure;
      if (title) td.title = title.trim();
      tr.append(td);
    }
    body.append(tr);
  }
  if (config.bench) {
    const b = config.bench;
    $('bench-note').textContent = `GL cost: marginal ms per frame of the lobe in cubicbrdf bench's light-loop shader`
      + `${b.size ? ` (${b.size[0]}×${b.size[1]}` : ''}${b.lights ? `, ${b.lights} lights` : ''}${b.size ? ')' : ''}`
      + `${b.renderer ? ` on ${b.renderer}` : ''}${b.n ? `, n = ${b.n}` : ''}; × pow: its ratio to exact pow in the same run.`;
  } else {
    $('bench-note').textContent = 'GL cost: run cubicbrdf explore --bench FILE with a cubicbrdf bench JSON to show it.';
  }
}

// ---------------------------------------------------------------------------- state -> page
const api = { ready: false, models: NAMES, state: null, curves: null, errors: null, polar: null, views,
              plotRanges: () => plots.xRanges() };
window.cubicbrdfExplorer = api;

let cardsFor = null;
let scheduled = null;
// resolves once every change so far is applied and drawn (for tests and scripts)
api.idle = () => new Promise((resolve) => {
  const check = () => (scheduled === null && !views.pending ? resolve(views.frames) : requestAnimationFrame(check));
  requestAnimationFrame(check);
});

function update(change) {
  state = canonical({ ...state, ...change });
  if (scheduled === null) scheduled = requestAnimationFrame(() => { scheduled = null; apply(); });
}

function apply() {
  const n = state.n;
  exponent.value = Math.round(1000 * Math.log10(n));
  if (Number(exponentValue.value) !== n) exponentValue.value = String(n);
  for (const name of NAMES) $(idFor(name)).checked = state.models.includes(name);
  $('scene').value = state.scene;
  $('light-azimuth').value = state.light.azimuth;
  $('light-elevation').value = state.light.elevation;
  $('light-azimuth-value').textContent = `${Math.round(state.light.azimuth)}°`;
  $('light-elevation-value').textContent = `${Math.round(state.light.elevation)}°`;
  $('gain').value = state.gain;
  $('gain-value').textContent = `×${2 ** state.gain}`;
  if (cardsFor !== state.models.join()) { buildCards(); cardsFor = state.models.join(); }
  for (const el of document.querySelectorAll('.gain-label')) el.textContent = `difference from pow ×${2 ** state.gain}`;
  views.setExponent(n);
  views.setScene(state.scene);
  views.setLight(lightDirection(state.light));
  views.setGain(state.gain);

  const shown = state.models;
  const curves = lobeCurves(MODELS, shown, n);
  const errors = Object.fromEntries(['exact', ...shown].map((m) => [m, modelErrors(MODELS, m, n)]));
  const polar = plots.update(MODELS, shown, curves);
  updateNumbers(errors);
  $('n-shown').textContent = String(Number(n.toPrecision(5)));

  const hash = formatHash(state);
  if (location.hash !== hash) history.replaceState(null, '', hash);
  $('permalink').href = location.href;
  Object.assign(api, { state: structuredClone(state), curves, errors, polar, ready: true });
}

// ---------------------------------------------------------------------------- events
exponent.addEventListener('input', () => update({ n: Number((10 ** (Number(exponent.value) / 1000)).toPrecision(4)) }));
exponentValue.addEventListener('change', () => {
  const n = Number(exponentValue.value);
  if (exponentValue.value.trim() !== '' && Number.isFinite(n) && n >= N_MIN && n <= N_MAX) {
    exponentValue.setCustomValidity('');
    update({ n });
  } else {
    exponentValue.setCustomValidity(`n must be a number in [${N_MIN}, ${N_MAX}]`);
    exponentValue.reportValidity();
  }
});
toggles.addEventListener('change', () => update({ models: NAMES.filter((m) => $(idFor(m)).checked) }));
$('scene').addEventListener('change', () => update({ scene: $('scene').value }));
$('light-azimuth').addEventListener('input', () => update({ light: { ...state.light, azimuth: Number($('light-azimuth').value) } }));
$('light-elevation').addEventListener('input', () => update({ light: { ...state.light, elevation: Number($('light-elevation').value) } }));
$('gain').addEventListener('input', () => update({ gain: Number($('gain').value) }));
// the button says what happened for COPY_NOTE_MS, then is the Copy button again
const COPY_NOTE_MS = 2000;
let copyNote = null;
$('copy-permalink').addEventListener('click', async () => {
  const button = $('copy-permalink');
  try { await navigator.clipboard.writeText(location.href); button.textContent = 'Copied'; } catch { button.textContent = 'Select the link'; }
  clearTimeout(copyNote);
  copyNote = setTimeout(() => { button.textContent = 'Copy'; }, COPY_NOTE_MS);
});
// an edited hash is a permalink of its own: what it leaves out takes the default, not the previous value
window.addEventListener('hashchange', () => {
  const { state: restored, problems } = parseHash(location.hash, defaultState(config.defaults, NAMES), NAMES);
  showProblems(problems);
  update(restored);
});

apply();
