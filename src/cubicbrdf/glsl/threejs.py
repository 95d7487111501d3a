r"""The lobe models inside three.js: an ES module that patches ``MeshPhongMaterial``'s highlight.

three.js (0.187.0, vendored in ``explorer/vendor/three``) shades
``MeshPhongMaterial`` with the Blinn-Phong BRDF of its ``bsdfs`` chunk,

.. math::

    f_s = F_\mathrm{Schlick}(C_s, 1, V \cdot H)\; G\; D, \qquad G = \tfrac14, \qquad
    D = \tfrac{1}{\pi} \left(\tfrac{n}{2} + 1\right) (N \cdot H)^n ,

with n the material's ``shininess``. The module written by
:func:`threejs_module` replaces only :math:`(N \cdot H)^n` (the text
``pow( dotNH, shininess )`` inside ``D_BlinnPhong``) by a model's lobe
:math:`f(N \cdot H)`, with its coefficients computed in the shader by the
model's exported GLSL ES ``from_n`` (:func:`cubicbrdf.glsl.export.export_source`),
once per fragment after three.js sets ``material.specularShininess`` (so the
exponent may vary per pixel), not once per light. three.js's normalisation, Fresnel term,
G, lights and everything else stay as they are.

The module (imports only ``MeshPhongMaterial``, ``ShaderChunk`` and ``REVISION``
from the bare specifier ``'three'``, which an import map or a bundler resolves) exports:

- ``patchPhongMaterial(material, {model, exponent, shininessMap, shininessMapConvention, options} = {})``;
- ``setModel(material, name[, options])``, ``setExponent(material, n)``,
  ``setShininessMap(material, texture[, convention])``;
- ``MODELS`` (name -> ``{name, label, options}``), ``SHININESS_MAP_CONVENTIONS``,
  ``DEFAULT_MODEL``, ``THREE_RELEASE``.

The optional shininess map (three.js has none) is a texture whose red
channel r in [0, 1] gives the exponent per pixel by one of the package's
exponent conventions (glsl/conventions.glsl, :mod:`cubicbrdf.conventions`):
``"gloss"`` (default; Lazarov 2011, :math:`n = 8192^r = 2^{13 r}`, so
n in [1, 8192], log-encoded), ``"perceptual"`` (a glTF/Filament roughness map,
:math:`\alpha = r^2`, :math:`n = 2/\alpha^2 - 2`) or ``"alpha"``. It is read
at the geometry's first UV set (no transform) and replaces ``shininess``
where it is set: three.js's own normalisation then uses the per-pixel n too.
Use linear data (``texture.colorSpace = NoColorSpace``, three.js's default
for data textures).

If three.js's chunks do not contain the text the patch replaces (another
release), patching throws an Error that names the text and the releases.

A patched material's ``onBeforeCompile`` and ``customProgramCacheKey``
belong to the patch (accessors on the material): a function the user
assigns to either, before or after patching, is kept and chained (the
user's hook runs first, then the patch, once; the program key is the user's
key, or three.js's default, joined with the model's). ``shininess`` is an
accessor too: outside the models' domain (not finite, or below 1) and with
no shininess map the material compiles three.js's own shader, so it shades
exactly as stock (three.js's ``pow(x, max(shininess, 1e-4))``). ``copy()``
and so ``clone()`` of a patched material carry the patch
(``MeshPhongMaterial.prototype.copy`` is wrapped on the first patch; an
unpatched source copies as before).

Public objects: :func:`threejs_module`, :data:`THREE_RELEASE`.
"""

from __future__ import annotations

import json
import re

from ..conventions import CONVENTION_FUNCTIONS
from ..lobes import ResolvedModel
from .in_shader import from_n_call, from_n_options
from .javascript import resolved_with_from_n, default_among
from .library import library_export

__all__ = ["THREE_RELEASE", "threejs_module"]

THREE_RELEASE = "0.187.0"
"""The three.js release the patch is written against and tested with (the vendored one)."""

EXPECTED_POW = "pow( dotNH, shininess )"
"""The text inside ``D_BlinnPhong`` (three.js's ``bsdfs`` chunk) that the patch replaces."""

EXPECTED_SHININESS = "material.specularShininess = shininess;"
"""The text of three.js's ``lights_phong_fragment`` chunk that the shininess map replaces."""


def _library(name: str) -> str:
    """The model's GLSL ES export (lobe functions, from_n, conventions) without its precision line."""
    return library_export(name, "glsl-es").replace("precision highp float;\n", "")


def _lobe_code(choice: ResolvedModel) -> dict[str, str]:
    """The model in three.js's shader: ``declare`` (its coefficients, a global, and ``float cubicbrdf_lobe(x, n)``,
    which D_BlinnPhong calls for every light) and ``assign`` (the coefficients from the fragment's exponent by
    the model's from_n, once per fragment, after three.js sets ``material.specularShininess``)."""
    spec = choice.shader
    call = from_n_call(choice, prefix="cubicbrdf_option_")  # free options (power_k's k): uniforms of these names
    call = re.sub(r"\(n\b", "(material.specularShininess", call, count=1)
    return {
        "declare": (f"{spec.struct} cubicbrdf_coefficients;  // from_n(material.specularShininess), per fragment\n"
                    "// n is D_BlinnPhong's shininess = material.specularShininess, whose coefficients these are\n"
                    "float cubicbrdf_lobe( const in float x, const in float n ) {\n"
                    f"    return {spec.function}( x, cubicbrdf_coefficients );\n}}\n"),
        "assign": f"cubicbrdf_coefficients = {call};",
    }


SETTING_CHECKS = r"""
function checkModel(name) {
  if (typeof name !== "string" || !Object.hasOwn(MODELS, name)) {
    const valid = Object.keys(MODELS).map((m) => `'${m}'`).join(", ");
    throw new Error(`unknown model ${JSON.stringify(name)}; valid models: ${valid}`);
  }
  return name;
}

function checkExponent(n) {
  if (typeof n !== "number" || !Number.isFinite(n) || !(n >= 1)) {
    throw new RangeError(`exponent must be a finite number >= 1, got ${String(n)}`);
  }
  return n;
}

function checkOptionsObject(name, options) {
  if (options === null || typeof options !== "object") {
    throw new TypeError(`model '${name}': options must be an object, got ${String(options)}`);
  }
  return options;
}

function checkOptions(name, options) {
  checkOptionsObject(name, options);
  const defaults = MODELS[name].options;
  for (const [key, value] of Object.entries(options)) {
    if (!Object.hasOwn(defaults, key)) {
      const valid = Object.keys(defaults).map((k) => `'${k}'`).join(", ") || "none";
      throw new TypeError(`model '${name}': unknown option '${key}' (options: ${valid})`);
    }
    if (typeof value !== "number" || !Number.isFinite(value) || !(value >= 1)) {
      throw new RangeError(`model '${name}': option '${key}' must be a finite number >= 1, got ${String(value)}`);
    }
  }
  return { ...defaults, ...options };
}

function checkConvention(convention) {
  if (!Object.hasOwn(SHININESS_MAP_CONVENTIONS, convention)) {
    const valid = Object.keys(SHININESS_MAP_CONVENTIONS).map((c) => `'${c}'`).join(", ");
    throw new Error(`unknown shininess map convention ${JSON.stringify(convention)}; valid conventions: ${valid}`);
  }
  return convention;
}

function checkMap(map) {
  if (map !== null && (typeof map !== "object" || map.isTexture !== true)) {
    throw new TypeError(`shininessMap must be a THREE.Texture or null, got ${String(map)}`);
  }
  return map;
}
"""
"""The JavaScript checks of the settings both three.js modules take (model, exponent, options, convention, map):
one text, pasted into the WebGL patch and the WebGPU module, so their errors are the same."""


_RUNTIME = r"""
function fail(message) {
  throw new Error(`cubicbrdf three.js patch: ${message} (written for three.js ${THREE_RELEASE}; this is r${REVISION})`);
}

function replaceOnce(text, expected, replacement, where) {
  const found = text.split(expected).length - 1;
  if (found !== 1) fail(`${where} contains ${found} copies of "${expected}", expected exactly 1`);
  return text.replace(expected, () => replacement);
}

function checkChunks(withMap) {
  replaceOnce(ShaderChunk.bsdfs, EXPECTED_POW, "", "three.js's bsdfs chunk (D_BlinnPhong)");
  if (withMap) replaceOnce(ShaderChunk.lights_phong_fragment, EXPECTED_SHININESS, "", "three.js's lights_phong_fragment chunk");
}

""" + SETTING_CHECKS + r"""

// The patch state of each patched material (not in userData: material.clone() copies that as JSON).
const STATES = new WeakMap();

function stateOf(material) {
  const state = STATES.get(material);
  if (!state) throw new TypeError("material is not patched: call patchPhongMaterial(material) first");
  return state;
}

// The models' exponents are n >= 1 (finite): outside, with no shininess map, the material compiles
// three.js's own shader, so material.shininess = 0 (pow(x, 0) = 1) shades exactly as stock.
const inDomain = (n) => Number.isFinite(n) && n >= 1;
const shadesStock = (state) => state.uniforms.cubicbrdfShininessMap.value === null && !inDomain(state.shininess);

function fragmentShader(source, state) {
  const map = state.uniforms.cubicbrdfShininessMap.value !== null;
  const options = Object.keys(MODELS[state.model].options).map((k) => `uniform float cubicbrdf_option_${k};\n`);
  const bsdfs = replaceOnce(ShaderChunk.bsdfs, EXPECTED_POW, "cubicbrdf_lobe( dotNH, shininess )",
                            "three.js's bsdfs chunk (D_BlinnPhong)");
  let out = replaceOnce(source, "#include <bsdfs>", [
    `// cubicbrdf: ${state.model}, coefficients from n in the shader`, LIBRARIES[state.model], ...options,
    LOBES[state.model].declare, bsdfs].join("\n"), "MeshPhongMaterial's fragment shader");
  let chunk = ShaderChunk.lights_phong_fragment;
  if (map) {
    const read = `material.specularShininess = ${SHININESS_MAP_CONVENTIONS[state.convention]}( ` +
                 "texture2D( cubicbrdfShininessMap, vCubicbrdfUv ).r );";
    chunk = replaceOnce(chunk, EXPECTED_SHININESS, read, "three.js's lights_phong_fragment chunk");
    out = "uniform sampler2D cubicbrdfShininessMap;\nvarying vec2 vCubicbrdfUv;\n" + out;
  }
  return replaceOnce(out, "#include <lights_phong_fragment>", `${chunk}\n${LOBES[state.model].assign}`,
                     "MeshPhongMaterial's fragment shader");
}

function vertexShader(source, state) {
  if (state.uniforms.cubicbrdfShininessMap.value === null) return source;
  const out = replaceOnce(source, "#include <uv_vertex>", "#include <uv_vertex>\nvCubicbrdfUv = uv;",
                          "MeshPhongMaterial's vertex shader");
  return "varying vec2 vCubicbrdfUv;\n" + out;
}

function checkHook(name, fn) {
  if (typeof fn !== "function") throw new TypeError(`material.${name} must be a function, got ${String(fn)}`);
  return fn;
}

// three.js's own customProgramCacheKey (Material's): the topmost definition on the prototype chain
function baseCacheKey(material) {
  let base = null;
  for (let p = material; p; p = Object.getPrototypeOf(p)) {
    if (Object.hasOwn(p, "customProgramCacheKey")) base = p.customProgramCacheKey;
  }
  return base;
}

// The patch owns material.onBeforeCompile and material.customProgramCacheKey (accessors): what a user
// assigns to them is kept and chained, so a hook set after patching runs too and never drops the patch.
// Each assignment gets a wrapper of its own, so a user's hook may call the one it read before (the
// usual chaining idiom); the patch is applied once per compile, after the user's hooks.
// material.shininess becomes an accessor as well: crossing the models' domain recompiles once.
function install(material, state) {
  const applied = new WeakSet();  // the compile parameters already patched
  const wrapCompile = (user) => function (shader, renderer) {
    user.call(this, shader, renderer);
    if (applied.has(shader) || shadesStock(state)) return;
    applied.add(shader);
    shader.fragmentShader = fragmentShader(shader.fragmentShader, state);
    shader.vertexShader = vertexShader(shader.vertexShader, state);
    Object.assign(shader.uniforms, state.uniforms);
  };
  const wrapKey = (user) => function () {
    // the user's key, or three.js's default one (the text of the user's onBeforeCompile)
    const mine = user === null ? state.userCompile.toString() : String(user.call(this));
    const map = state.uniforms.cubicbrdfShininessMap.value !== null ? state.convention : "none";
    return `${mine}|cubicbrdf:${shadesStock(state) ? "stock" : state.model}:map=${map}`;
  };
  const base = baseCacheKey(material);
  const own = material.customProgramCacheKey;
  state.userCompile = checkHook("onBeforeCompile", material.onBeforeCompile);
  let compile = wrapCompile(state.userCompile);
  let cacheKey = wrapKey(own === base ? null : checkHook("customProgramCacheKey", own));
  state.shininess = material.shininess;
  Object.defineProperty(material, "onBeforeCompile", {
    configurable: true, enumerable: true,
    get: () => compile,
    set: (fn) => { state.userCompile = checkHook("onBeforeCompile", fn); compile = wrapCompile(fn); },
  });
  Object.defineProperty(material, "customProgramCacheKey", {
    configurable: true, enumerable: true,
    get: () => cacheKey,
    set: (fn) => { cacheKey = wrapKey(fn === base ? null : checkHook("customProgramCacheKey", fn)); },
  });
  Object.defineProperty(material, "shininess", {
    configurable: true, enumerable: true,
    get: () => state.shininess,
    set(value) {
      const before = shadesStock(state);
      state.shininess = value;
      if (shadesStock(state) !== before) this.needsUpdate = true;
    },
  });
}

// material.copy(source) (and so clone()) carries a patched source's patch: three.js's copy leaves
// onBeforeCompile behind, so MeshPhongMaterial.prototype.copy is wrapped once, on the first patch;
// an unpatched source is copied exactly as before.
let copyWrapped = false;
function wrapCopy() {
  if (copyWrapped) return;
  copyWrapped = true;
  const stockCopy = MeshPhongMaterial.prototype.copy;
  MeshPhongMaterial.prototype.copy = function copy(source) {
    stockCopy.call(this, source);
    const from = STATES.get(source);
    if (from && source !== this) {
      apply(this, { model: from.model, convention: from.convention, options: { ...from.options },
                    map: from.uniforms.cubicbrdfShininessMap.value });
    }
    return this;
  };
}

function apply(material, { model, convention, options, map }) {
  let state = STATES.get(material);
  if (!state) {
    state = { uniforms: { cubicbrdfShininessMap: { value: null } } };
    install(material, state);
    STATES.set(material, state);
  }
  Object.assign(state, { model, convention, options });
  state.uniforms.cubicbrdfShininessMap.value = map;
  setOptionUniforms(state);
  material.needsUpdate = true;
}

/**
 * Patch a MeshPhongMaterial so that its highlight is a cubicbrdf model (three.js's D, F and G stay).
 *
 * @param {THREE.MeshPhongMaterial} material
 * @param {object} [settings]
 * @param {string} [settings.model] a key of MODELS (default DEFAULT_MODEL)
 * @param {number} [settings.exponent] n >= 1: sets material.shininess (default: the material's own)
 * @param {THREE.Texture|null} [settings.shininessMap] red channel -> n by shininessMapConvention
 * @param {string} [settings.shininessMapConvention] a key of SHININESS_MAP_CONVENTIONS (default "gloss")
 * @param {object} [settings.options] the model's free options (power_k: {k})
 * @returns {THREE.MeshPhongMaterial} the material
 */
export function patchPhongMaterial(material, settings = {}) {
  if (!material || material.isMeshPhongMaterial !== true) {
    throw new TypeError(`patchPhongMaterial needs a THREE.MeshPhongMaterial, got ${material && material.type ? material.type : String(material)}`);
  }
  if (settings === null || typeof settings !== "object") {
    throw new TypeError(`patchPhongMaterial: settings must be an object, got ${String(settings)}`);
  }
  const known = ["model", "exponent", "shininessMap", "shininessMapConvention", "options"];
  for (const key of Object.keys(settings)) {
    if (!known.includes(key)) throw new TypeError(`patchPhongMaterial: unknown setting '${key}' (settings: ${known.join(", ")})`);
  }
  const { model = DEFAULT_MODEL, exponent = material.shininess, shininessMap = null,
          shininessMapConvention = "gloss", options = {} } = settings;
  checkModel(model);
  checkExponent(exponent);
  checkMap(shininessMap);
  checkConvention(shininessMapConvention);
  const resolved = checkOptions(model, options);
  checkChunks(shininessMap !== null);
  wrapCopy();
  apply(material, { model, convention: shininessMapConvention, options: resolved, map: shininessMap });
  material.shininess = exponent;
  return material;
}

function setOptionUniforms(state) {
  for (const [key, value] of Object.entries(state.options)) {
    const name = `cubicbrdf_option_${key}`;
    if (!state.uniforms[name]) state.uniforms[name] = { value };
    state.uniforms[name].value = value;
  }
}

/** Shade a patched material with another model (a key of MODELS); recompiles its program once. */
export function setModel(material, name, options = {}) {
  const state = stateOf(material);
  checkModel(name);
  state.options = checkOptions(name, options);
  state.model = name;
  setOptionUniforms(state);
  material.needsUpdate = true;
  return material;
}

/** Set the exponent n (>= 1) of a patched material: material.shininess, a uniform (no recompile). */
export function setExponent(material, n) {
  stateOf(material);
  material.shininess = checkExponent(n);
  return material;
}

/** Set (a THREE.Texture) or remove (null) the shininess map of a patched material. */
export function setShininessMap(material, map, convention = "gloss") {
  const state = stateOf(material);
  checkMap(map);
  state.convention = checkConvention(convention);
  if (map !== null) checkChunks(true);
  state.uniforms.cubicbrdfShininessMap.value = map;
  material.needsUpdate = true;
  return material;
}
"""


def threejs_module(model: str = "all") -> str:
    r"""An ES module that patches three.js's ``MeshPhongMaterial`` to use the lobe models.

    See the module docstring for what it exports and the shininess map. The
    GLSL it injects is each model's GLSL ES export (lobe, ``from_n``,
    conventions), generated from the package's sources; the wrapper
    ``cubicbrdf_lobe(x, n)`` calls the model's function with its ``from_n``.

    Parameters
    ----------
    model : str
        ``"all"`` (every model with an in-shader ``from_n``), or one model
        (the module then holds it and ``exact``).

    Returns
    -------
    str
        The ES module's text.

    References
    ----------
    three.js 0.187.0, ``src/renderers/shaders/ShaderChunk/bsdfs.glsl.js``
    (``D_BlinnPhong``); Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43.

    Examples
    --------
    >>> src = threejs_module("combined")
    >>> "import { MeshPhongMaterial, REVISION, ShaderChunk } from 'three';" in src
    True
    >>> "export function patchPhongMaterial(material, settings = {})" in src
    True
    >>> '"pow( dotNH, shininess )"' in src
    True
    """
    chosen = resolved_with_from_n(model, "the three.js patch (coefficients computed in the shader)")
    names = [choice.name for choice in chosen]
    default = default_among(model, names)  # the recommended model, read in one place (default_model)
    models = {choice.name: {"name": choice.name, "label": choice.model.label, "options": from_n_options(choice)}
              for choice in chosen}
    models_js = ",\n".join(f"  {name}: Object.freeze({{name: {json.dumps(name)}, label: {json.dumps(m['label'])}, "
                           f"options: Object.freeze({json.dumps(m['options'])})}})" for name, m in models.items())
    libraries = ",\n".join(f"  {name}: {json.dumps(_library(name))}" for name in names)
    lobes = ",\n".join(f"  {c.name}: Object.freeze({json.dumps(_lobe_code(c))})" for c in chosen)
    conventions = json.dumps(CONVENTION_FUNCTIONS)  # shininess-map conventions: name -> conventions.glsl function
    return (
        f"// cubicbrdf three.js patch (ES module): MeshPhongMaterial's highlight by {', '.join(names)}.\n"
        "// Romanyuk et al. 2023, doi:10.31649/1681-7893-2023-46-2-37-43, and peers.\n"
        "// Generated by cubicbrdf (cubicbrdf.explorer.threejs, `cubicbrdf export --format threejs`) from the\n"
        "// package's GLSL ES export; do not edit. three.js's D normalisation, F_Schlick and G = 0.25 stay;\n"
        "// only pow( dotNH, shininess ) in D_BlinnPhong becomes the model's lobe, coefficients from n in the shader.\n"
        "import { MeshPhongMaterial, REVISION, ShaderChunk } from 'three';\n\n"
        f"export const THREE_RELEASE = {json.dumps(THREE_RELEASE)};\n"
        f"const EXPECTED_POW = {json.dumps(EXPECTED_POW)};\n"
        f"const EXPECTED_SHININESS = {json.dumps(EXPECTED_SHININESS)};\n\n"
        "/** The models: name -> {name, label, options (free options and their defaults)}, in registry order. */\n"
        f"export const MODELS = Object.freeze({{\n{models_js},\n}});\n\n"
        f"export const DEFAULT_MODEL = {json.dumps(default)};\n\n"
        "/** Shininess map conventions: red channel r in [0, 1] -> n (cubicbrdf.conventions). */\n"
        f"export const SHININESS_MAP_CONVENTIONS = Object.freeze({conventions});\n\n"
        "// Each model's GLSL ES export (cubicbrdf export --format glsl-es --model NAME).\n"
        f"const LIBRARIES = {{\n{libraries},\n}};\n\n"
        "// The lobe D_BlinnPhong calls, with coefficients computed by from_n once per fragment.\n"
        f"const LOBES = {{\n{lobes},\n}};\n"
        f"{_RUNTIME}"
    )
