r"""The lobe models in three.js's WebGPU renderer: TSL functions for ``MeshPhongNodeMaterial``.

three.js (0.187.0, vendored in ``explorer/vendor/three``) builds its node
materials from TSL nodes that ``WebGPURenderer`` compiles to WGSL, or to
GLSL ES on its WebGL 2 fallback (``forceWebGL: true``). ``MeshPhongNodeMaterial``
shades with ``PhongLightingModel``, whose ``direct()`` evaluates three.js's
Blinn-Phong BRDF (``BRDF_BlinnPhong``)

.. math::

    f_s = F_\mathrm{Schlick}(C_s, 1, V \cdot H)\; G\; D, \qquad G = \tfrac14, \qquad
    D = \tfrac{1}{\pi} \left(\tfrac{n}{2} + 1\right) (N \cdot H)^n ,

as the WebGL ``MeshPhongMaterial`` does. The module written by
:func:`threejs_webgpu_module` gives a material a lighting model whose
``direct()`` is three.js's, term for term, with :math:`(N \cdot H)^n` replaced
by a model's lobe :math:`f(N \cdot H)`. The lobe is a TSL native function:
``wgslFn`` over the model's WGSL export (``cubicbrdf export --format wgsl``)
on the WebGPU backend, ``glslFn`` over its GLSL ES export on the WebGL 2
fallback; both are generated from the package's GLSL sources, nothing is
retyped. The coefficients come from n by the model's ``from_n`` once per
fragment (one node shared by every light, which three.js evaluates into a
variable at its first use); each light then evaluates only the lobe.

Because TSL cannot patch a chunk's text, the pin is on three.js itself:
patching throws unless ``REVISION`` is the pinned release and the source
text of ``PhongLightingModel.prototype.direct`` is the one this module
reproduces (another release may change either).

The module imports from the bare specifiers ``'three/webgpu'`` and
``'three/tsl'`` (an import map or a bundler resolves them) and exports:

- ``patchPhongNodeMaterial(material, {model, exponent, shininessMap, shininessMapConvention, options} = {})``;
- ``setModel(material, name[, options])``, ``setExponent(material, n)``,
  ``setShininessMap(material, texture[, convention])``;
- ``lobeNode(name, x, n[, options])``: the model's lobe as a TSL node, for
  node materials of one's own;
- ``MODELS``, ``SHININESS_MAP_CONVENTIONS``, ``DEFAULT_MODEL``, ``THREE_RELEASE``.

Exponents outside the models' domain (``material.shininess`` set directly to
a value that is not finite or below 1, with no shininess map) rebuild the
material once with three.js's own ``PhongLightingModel``, as the WebGL patch
falls back to three.js's shader.

The shininess map is the WebGL patch's: its red channel r in [0, 1] gives n
per pixel by one of the exponent conventions (``"gloss"`` default,
``"perceptual"``, ``"alpha"``), read at the first UV set; it becomes the
material's ``shininessNode``, so three.js's normalisation uses the per-pixel
n too.

Public objects: :func:`threejs_webgpu_module`, :data:`EXPECTED_DIRECT`.
"""

from __future__ import annotations

import json

from ..conventions import CONVENTION_FUNCTIONS
from ..lobes import RECOMMENDED_METHOD, ResolvedModel
from .in_shader import from_n_call, from_n_options
from .javascript import resolved_with_from_n
from .library import library_export
from .threejs import SETTING_CHECKS, THREE_RELEASE
from .wgsl import to_wgsl
from .wgsl_export import wgsl_library_export

__all__ = ["EXPECTED_DIRECT", "threejs_webgpu_module"]

EXPECTED_DIRECT = (
    "direct( { lightDirection, lightColor, reflectedLight } ) { "
    "const dotNL = normalView.dot( lightDirection ).clamp(); "
    "const irradiance = dotNL.mul( lightColor ); "
    "reflectedLight.directDiffuse.addAssign( irradiance.mul( BRDF_Lambert( { diffuseColor: diffuseColor.rgb } ) ) ); "
    "if ( this.specular === true ) { "
    "reflectedLight.directSpecular.addAssign( irradiance.mul( BRDF_BlinnPhong( { lightDirection } ) )"
    ".mul( materialSpecularStrength ) ); } }"
)
"""three.js 0.187.0's ``PhongLightingModel.prototype.direct``, whitespace collapsed: what the module reproduces."""


def _wrappers(choice: ResolvedModel) -> dict[str, dict[str, str]]:
    """The GLSL ES and WGSL functions that TSL calls (the WGSL translated from the GLSL):

    - ``coefficients``: ``CubicbrdfX cubicbrdf_three_<model>_coefficients(n[, options])``, the model's from_n;
    - ``lobe``: ``float cubicbrdf_three_<model>_lobe(x, c)``, the lobe at x with those coefficients;
    - ``evaluate``: ``float cubicbrdf_three_<model>(x, n[, options])``, both in one call (:func:`lobeNode`).
    """
    name, spec = choice.name, choice.shader
    options = [f"float {p}" for p in from_n_options(choice)]
    call = from_n_call(choice)
    glsl = {
        "coefficients": f"{spec.struct} cubicbrdf_three_{name}_coefficients({', '.join(['float n', *options])}) {{\n"
                        f"    return {call};\n}}",
        "lobe": f"float cubicbrdf_three_{name}_lobe(float x, {spec.struct} c) {{\n"
                f"    return {spec.function}(x, c);\n}}",
        "evaluate": f"float cubicbrdf_three_{name}({', '.join(['float x', 'float n', *options])}) {{\n"
                    f"    return {spec.function}(x, {call});\n}}",
    }
    callees = (spec.function, call.split("(")[0], spec.struct)  # defined in the model's library
    return {key: {"glsl": text, "wgsl": to_wgsl(text, elsewhere=callees)} for key, text in glsl.items()}


def _convention_wrappers() -> dict[str, dict[str, str]]:
    out = {}
    for convention, function in CONVENTION_FUNCTIONS.items():
        glsl = f"float cubicbrdf_three_{convention}(float r) {{\n    return {function}(r);\n}}"
        out[convention] = {"glsl": glsl, "wgsl": to_wgsl(glsl, elsewhere=(function,))}
    return out


_RUNTIME = r"""
function fail(message) {
  throw new Error(`cubicbrdf three.js WebGPU module: ${message} (written for three.js ${THREE_RELEASE}; this is r${REVISION})`);
}

function checkThree() {
  if (`0.${REVISION}.0` !== THREE_RELEASE) fail(`three.js r${REVISION} is not the pinned release`);
  const direct = PhongLightingModel.prototype.direct.toString().replace(/\s+/g, " ");
  if (direct !== EXPECTED_DIRECT) fail("PhongLightingModel.prototype.direct is not the code this module reproduces");
}

""" + SETTING_CHECKS + r"""

// TSL native functions, made once per model and language; each includes the model's library (a code node,
// emitted once per shader even when the lobe and a shininess-map convention both include it).
const NATIVE = new Map();

function native(language, model, key, code) {
  const id = `${language}:${model}:${key}`;
  if (!NATIVE.has(id)) {
    const library = NATIVE.get(`${language}:${model}`) ||
      (language === "wgsl" ? wgsl(LIBRARIES[model].wgsl) : glsl(LIBRARIES[model].glsl));
    NATIVE.set(`${language}:${model}`, library);
    NATIVE.set(id, (language === "wgsl" ? wgslFn : glslFn)(code, [library]));
  }
  return NATIVE.get(id);
}

function languageOf(builder) {
  return builder.renderer.backend.isWebGPUBackend === true ? "wgsl" : "glsl";
}

/**
 * The lobe f(x) of a model with the coefficients of its from_n(n), as a TSL node (WGSL or GLSL ES by backend).
 *
 * @param {string} name a key of MODELS
 * @param {Node} x the cosine (N.H or R.V), a float node
 * @param {Node} n the exponent, a float node
 * @param {object} [options] the model's free options as float nodes or numbers (power_k: {k})
 * @returns {Node} a float node
 */
export function lobeNode(name, x, n, options = {}) {
  const args = lobeArguments(name, x, n, options);
  return Fn((_, builder) => {
    const language = languageOf(builder);
    return native(language, name, "evaluate", WRAPPERS[name].evaluate[language])(args);
  })();
}

function lobeArguments(name, x, n, options) {
  checkModel(name);
  // numbers are checked as in patchPhongNodeMaterial; nodes (uniforms) pass as they are
  const numbers = Object.fromEntries(Object.entries(checkOptionsObject(name, options)).map(
    ([k, v]) => [k, typeof v === "number" ? v : MODELS[name].options[k]]));
  checkOptions(name, numbers);
  const args = { x, n };
  for (const key of Object.keys(MODELS[name].options)) {
    args[key] = float(Object.hasOwn(options, key) ? options[key] : MODELS[name].options[key]);
  }
  return args;
}

function conventionNode(model, convention, r) {
  return Fn((_, builder) => {
    const language = languageOf(builder);
    return native(language, model, `convention:${convention}`, CONVENTION_WRAPPERS[convention][language])({ r });
  })();
}

// three.js's PhongLightingModel with its direct() reproduced term for term, pow( dotNH, shininess ) replaced
class CubicbrdfPhongLightingModel extends PhongLightingModel {
  constructor(state) {
    super(true);
    this.state = state;
  }

  direct({ lightDirection, lightColor, reflectedLight }, builder) {
    // the coefficients from n once per fragment: one node for every light, which three.js evaluates into a
    // variable at its first use (a node used more than once is computed once)
    const { model, optionNodes } = this.state;
    const language = languageOf(builder);
    if (!this.coefficients) {
      const { x, ...args } = lobeArguments(model, null, shininess, optionNodes);
      this.coefficients = native(language, model, "coefficients", WRAPPERS[model].coefficients[language])(args);
    }
    const lobe = native(language, model, "lobe", WRAPPERS[model].lobe[language]);
    const dotNL = normalView.dot(lightDirection).clamp();
    const irradiance = dotNL.mul(lightColor);
    reflectedLight.directDiffuse.addAssign(irradiance.mul(BRDF_Lambert({ diffuseColor: diffuseColor.rgb })));
    // BRDF_BlinnPhong: F_Schlick(specularColor, 1, V.H) G D with G = 1/4, D = (n/2 + 1)/pi f(N.H)
    const halfDir = lightDirection.add(positionViewDirection).normalize();
    const dotNH = normalView.dot(halfDir).clamp();
    const dotVH = positionViewDirection.dot(halfDir).clamp();
    const F = F_Schlick({ f0: specularColor, f90: 1.0, dotVH });
    const G = float(0.25);
    const D = shininess.mul(float(0.5)).add(1.0).mul(float(1 / Math.PI))
      .mul(lobe({ x: dotNH, c: this.coefficients }));
    reflectedLight.directSpecular.addAssign(irradiance.mul(F.mul(G).mul(D)).mul(materialSpecularStrength));
  }
}

// The models' exponents are n >= 1 (finite); outside, with no shininess map, the material shades with
// three.js's own pow, exactly as the stock material (shininess = 0: a constant lobe of 1).
const inDomain = (n) => Number.isFinite(n) && n >= 1;
const shadesStock = (state) => state.map === null && !inDomain(state.shininess);

// The patch state of each patched material (not in userData: material.clone() copies that as JSON).
const STATES = new WeakMap();

function stateOf(material) {
  const state = STATES.get(material);
  if (!state) throw new TypeError("material is not patched: call patchPhongNodeMaterial(material) first");
  return state;
}

// Options and the map are material properties read by materialReference nodes: materials with the same model
// share one shader program (the cache key), and a reference reads the material being drawn, not the first one.
const OPTION_PREFIX = "cubicbrdfOption_";
const MAP_PROPERTY = "cubicbrdfShininessMap";

function setOptionNodes(material, state) {
  state.optionNodes = {};
  for (const [key, value] of Object.entries(state.options)) {
    material[OPTION_PREFIX + key] = value;
    state.optionNodes[key] = materialReference(OPTION_PREFIX + key, "float");
  }
}

function setShininessNode(material, state) {
  material[MAP_PROPERTY] = state.map;
  material.shininessNode = state.map === null ? state.userShininessNode
    : conventionNode(state.model, state.convention, materialReference(MAP_PROPERTY, "texture").r)  // at the first UV set;
}

/**
 * Give a MeshPhongNodeMaterial a cubicbrdf model's highlight (three.js's D normalisation, F and G stay).
 *
 * @param {MeshPhongNodeMaterial} material
 * @param {object} [settings]
 * @param {string} [settings.model] a key of MODELS (default DEFAULT_MODEL)
 * @param {number} [settings.exponent] n >= 1: sets material.shininess (default: the material's own)
 * @param {Texture|null} [settings.shininessMap] red channel -> n by shininessMapConvention
 * @param {string} [settings.shininessMapConvention] a key of SHININESS_MAP_CONVENTIONS (default "gloss")
 * @param {object} [settings.options] the model's free options (power_k: {k})
 * @returns {MeshPhongNodeMaterial} the material
 */
export function patchPhongNodeMaterial(material, settings = {}) {
  if (!material || material.isMeshPhongNodeMaterial !== true) {
    throw new TypeError(`patchPhongNodeMaterial needs a MeshPhongNodeMaterial, got ${material && material.type ? material.type : String(material)}`);
  }
  if (settings === null || typeof settings !== "object") {
    throw new TypeError(`patchPhongNodeMaterial: settings must be an object, got ${String(settings)}`);
  }
  const known = ["model", "exponent", "shininessMap", "shininessMapConvention", "options"];
  for (const key of Object.keys(settings)) {
    if (!known.includes(key)) throw new TypeError(`patchPhongNodeMaterial: unknown setting '${key}' (settings: ${known.join(", ")})`);
  }
  const { model = DEFAULT_MODEL, exponent = material.shininess, shininessMap = null,
          shininessMapConvention = "gloss", options = {} } = settings;
  checkModel(model);
  checkExponent(exponent);
  checkMap(shininessMap);
  checkConvention(shininessMapConvention);
  const resolved = checkOptions(model, options);
  checkThree();
  const previous = STATES.get(material);
  const state = previous || {
    userShininessNode: material.shininessNode, userCacheKey: material.customProgramCacheKey,
  };
  Object.assign(state, { model, convention: shininessMapConvention, options: resolved, map: shininessMap });
  setOptionNodes(material, state);
  STATES.set(material, state);
  material.shininess = exponent;
  setShininessNode(material, state);
  if (!previous) {
    // outside the models' domain (n not finite or below 1, no map) three.js's own lighting model shades
    material.setupLightingModel = () => (shadesStock(state) ? new PhongLightingModel()
      : new CubicbrdfPhongLightingModel(state));
    material.customProgramCacheKey = function () {
      const map = state.map !== null ? state.convention : "none";
      return `${state.userCacheKey.call(this)}|cubicbrdf:${shadesStock(state) ? "stock" : state.model}:map=${map}`;
    };
    // material.shininess as an accessor: crossing the domain (set directly, by copy() or a loader) rebuilds once
    state.shininess = material.shininess;
    Object.defineProperty(material, "shininess", {
      configurable: true, enumerable: true,
      get: () => state.shininess,
      set(value) {
        const before = shadesStock(state);
        state.shininess = value;
        if (shadesStock(state) !== before) material.needsUpdate = true;
      },
    });
  }
  material.needsUpdate = true;
  return material;
}

/** Shade a patched material with another model (a key of MODELS); rebuilds its shader once. */
export function setModel(material, name, options = {}) {
  const state = stateOf(material);
  checkModel(name);
  state.options = checkOptions(name, options);
  state.model = name;
  setOptionNodes(material, state);
  setShininessNode(material, state);
  material.needsUpdate = true;
  return material;
}

/** Set the exponent n (>= 1) of a patched material: material.shininess, a uniform (no rebuild). */
export function setExponent(material, n) {
  stateOf(material);
  material.shininess = checkExponent(n);
  return material;
}

/** Set (a Texture) or remove (null) the shininess map of a patched material. */
export function setShininessMap(material, map, convention = "gloss") {
  const state = stateOf(material);
  checkMap(map);
  state.convention = checkConvention(convention);
  state.map = map;
  setShininessNode(material, state);
  material.needsUpdate = true;
  return material;
}
"""


def threejs_webgpu_module(model: str = "all") -> str:
    r"""An ES module giving three.js's ``MeshPhongNodeMaterial`` the lobe models (WebGPU and its WebGL 2 fallback).

    See the module docstring for what it exports. The native functions are
    each model's WGSL export and GLSL ES export and three two-line wrappers
    (GLSL, translated to WGSL): ``cubicbrdf_three_<model>_coefficients(n)``
    (its ``from_n``), ``cubicbrdf_three_<model>_lobe(x, c)`` and
    ``cubicbrdf_three_<model>(x, n)`` (both, for :js:func:`lobeNode`).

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
    three.js 0.187.0, ``src/nodes/functions/PhongLightingModel.js`` and
    ``BSDF/BRDF_BlinnPhong`` (in ``build/three.webgpu.js``); Romanyuk et al. (2023),
    doi:10.31649/1681-7893-2023-46-2-37-43.

    Examples
    --------
    >>> src = threejs_webgpu_module("combined")
    >>> "import { PhongLightingModel, REVISION } from 'three/webgpu';" in src
    True
    >>> "export function patchPhongNodeMaterial(material, settings = {})" in src
    True
    """
    chosen = resolved_with_from_n(model, "the three.js WebGPU module (coefficients computed in the shader)")
    names = [choice.name for choice in chosen]
    default = RECOMMENDED_METHOD if RECOMMENDED_METHOD in names else names[-1]
    models_js = ",\n".join(
        f"  {c.name}: Object.freeze({{name: {json.dumps(c.name)}, label: {json.dumps(c.model.label)}, "
        f"options: Object.freeze({json.dumps(from_n_options(c))})}})" for c in chosen)
    libraries = ",\n".join(
        f"  {name}: Object.freeze({{wgsl: {json.dumps(wgsl_library_export(name))}, "
        f"glsl: {json.dumps(library_export(name, 'glsl-es').replace('precision highp float;' + chr(10), ''))}}})"
        for name in names)
    wrappers = ",\n".join(f"  {c.name}: Object.freeze({json.dumps(_wrappers(c))})" for c in chosen)
    conventions = ",\n".join(f"  {c}: Object.freeze({json.dumps(w)})" for c, w in _convention_wrappers().items())
    return (
        f"// cubicbrdf for three.js's WebGPURenderer (ES module): MeshPhongNodeMaterial's highlight by {', '.join(names)}.\n"
        "// Romanyuk et al. 2023, doi:10.31649/1681-7893-2023-46-2-37-43, and peers.\n"
        "// Generated by cubicbrdf (cubicbrdf.glsl.threejs_webgpu, `cubicbrdf export --format threejs-webgpu`)\n"
        "// from the package's WGSL and GLSL ES exports; do not edit. three.js's D normalisation, F_Schlick and\n"
        "// G = 0.25 stay; only (N.H)^shininess becomes the model's lobe, coefficients from n in the shader.\n"
        "import { PhongLightingModel, REVISION } from 'three/webgpu';\n"
        "import { BRDF_Lambert, F_Schlick, Fn, diffuseColor, float, glsl, glslFn, materialSpecularStrength, normalView,\n"
        "         materialReference, positionViewDirection, shininess, specularColor, wgsl, wgslFn } from 'three/tsl';\n\n"
        f"export const THREE_RELEASE = {json.dumps(THREE_RELEASE)};\n"
        f"const EXPECTED_DIRECT = {json.dumps(EXPECTED_DIRECT)};\n\n"
        "/** The models: name -> {name, label, options (free options and their defaults)}, in registry order. */\n"
        f"export const MODELS = Object.freeze({{\n{models_js},\n}});\n\n"
        f"export const DEFAULT_MODEL = {json.dumps(default)};\n\n"
        "/** Shininess map conventions: red channel r in [0, 1] -> n (cubicbrdf.conventions). */\n"
        f"export const SHININESS_MAP_CONVENTIONS = Object.freeze({json.dumps(CONVENTION_FUNCTIONS)});\n\n"
        "// Each model's exports: cubicbrdf export --format wgsl / glsl-es --model NAME.\n"
        f"const LIBRARIES = {{\n{libraries},\n}};\n\n"
        "// The functions TSL calls: from_n(n), the lobe, both in one; the conventions (GLSL ES, translated to WGSL).\n"
        f"const WRAPPERS = {{\n{wrappers},\n}};\n"
        f"const CONVENTION_WRAPPERS = {{\n{conventions},\n}};\n"
        f"{_RUNTIME}"
    )
