r"""The model unit: :class:`LobeModel`, what one lobe model declares about itself, and the registry.

A model's module (``lobes/<model>.py``) declares everything about it once, as
``MODEL = LobeModel(...)`` (or ``MODELS = (...)`` for presets):

- ``value``, ``derivative``: the numpy evaluators;
- ``options`` and their checks, and ``fixed`` preset values;
- ``shaders``: per ``form`` (``"stable"``, ``"monomial"``; ``""`` for a model
  without forms) the GLSL function, its struct, and the host-side
  coefficient function whose result is a typed record (a ``NamedTuple``)
  with exactly the struct's fields, in its order;
- ``glsl``: the GLSL file that defines them (a package file stem, or a path
  for a model registered from outside), ``requires``: files it calls;
- ``from_n``: the in-shader coefficient function of each form in that file;
- ``kernel``: what the compiled kernel is made of, a :class:`Kernel` (its
  scalar piece as a plain function, which :mod:`cubicbrdf.kernels` compiles
  on first use), or None with ``kernel_reason``;
- ``reference``, ``label``, ``colour``, and ``tags`` that say where it
  belongs (:data:`TAGS`);
- what :mod:`cubicbrdf.physical` may rely on: ``kinks`` (where the lobe is
  not smooth, for the quadrature's panels), ``closed_form_moment`` and
  ``closed_form_normalization`` (its normalisation without quadrature), and
  ``closed_form_sampler`` (its half vectors drawn by an exact inverse CDF
  instead of a table). A model that declares none of them is still
  normalised, sampled and integrated, by quadrature and tables.

Everything else (the lobe dispatcher, shader tables, the analysis' model
sets, the plots, the demo table, the exports' ``all``, BRDF Explorer's model
list, the tests' parametrisations) is derived from the registry.

A model name with a form is written ``MODEL:FORM`` (``combined:monomial``)
everywhere; :func:`parse_model_name` is the one parser.
"""

from __future__ import annotations

import functools
import inspect
import re
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .._checks import check_choice, check_options, finish, keeps_masks, prepare, zero_outside
from ._forms import check_form

__all__ = [
    "NAME_PATTERN",
    "RESERVED_NAMES",
    "TAGS",
    "ClosedFormSampler",
    "Kernel",
    "LobeModel",
    "ShaderSpec",
    "check_model_name",
    "model_key",
    "models_tagged",
    "parse_model_name",
    "public_function",
    "register",
    "registry",
    "restore",
    "snapshot",
    "variants",
]

TAGS = {
    "reference": "the exact lobe every other is measured against",
    "paper": "the paper's own models (cubic, tail, combined)",
    "epicentre": "its error is measured on the epicentre x^n >= 1/2",
    "tail": "its error is measured in the tail bands",
    "whole_lobe": "its error is measured over the whole lobe",
    "float16": "it is evaluated in float16 by the analysis",
    "float16_monomial": "its monomial form is evaluated in float16 by the analysis too",
    "error_plots": "it is drawn in the error-against-n figures",
    "demo": "it is a column of the demo table",
    "recommended": "the model cubicbrdf recommends",
}
"""Tags a model may carry, and what each one means."""


@dataclass(frozen=True)
class ShaderSpec:
    """One form of a model in shader code.

    Attributes
    ----------
    function, struct : str
        The GLSL function ``float function(float x, struct c)`` and its struct.
    coefficients : callable
        ``coefficients(n, **resolved_options)`` -> a NamedTuple whose fields
        are the struct's fields, in float64 (host side, once per material).
    from_n : str or None
        The in-shader function ``struct from_n(float n[, float k])`` in the
        model's GLSL file.
    fields : tuple of str
        The struct's fields (from the coefficient record).
    support : str or None
        For a lobe that is exactly 0 below a cosine: the GLSL function
        ``float support(struct c)`` giving that cosine, which a light loop may
        use to skip the lobe (the renderer's and the GL bench's early-out).
    """

    function: str
    struct: str
    coefficients: Callable[..., Any]
    fields: tuple[str, ...]
    from_n: str | None = None
    support: str | None = None


@dataclass(frozen=True)
class ClosedFormSampler:
    r"""A lobe's half-vector distribution inverted in closed form (``LobeModel.closed_form_sampler``).

    The target density of a half vector, per solid angle, is
    :math:`D(h)(N\cdot H) = c_n \max(f(N\cdot H), 0)\,N\cdot H` with a uniform
    azimuth (:mod:`cubicbrdf.physical.sampling`); both functions take the
    model's resolved options as keywords and work on float64 arrays that
    broadcast.

    Attributes
    ----------
    inverse_cdf : callable
        ``inverse_cdf(xi, n, **options)`` -> :math:`u = 1 - N\cdot H` for
        uniform ``xi`` in [0, 1): the mass of the half vectors with
        :math:`1 - N\cdot H < u` is ``xi``.
    pdf : callable
        ``pdf(mu, n, **options)`` -> the density per solid angle at
        :math:`N\cdot H` = ``mu`` in [0, 1], exactly what ``inverse_cdf``
        draws.

    Examples
    --------
    >>> from cubicbrdf.lobes import LOBE_METHODS
    >>> sampler = LOBE_METHODS["exact"].closed_form_sampler
    >>> float(sampler.inverse_cdf(0.0, 25.0)), round(float(sampler.pdf(1.0, 25.0)), 4)
    (0.0, 4.2972)
    """

    inverse_cdf: Callable[..., Any]
    pdf: Callable[..., Any]


@dataclass(frozen=True)
class Kernel:
    r"""What a model's compiled kernel is made of: its lobe at one value, and how the loop feeds it.

    The functions are plain Python that numba can compile (numpy and
    :mod:`math` calls on scalars, ``type(x)(1)`` for a constant in x's
    dtype): a model module imports no numba, and :mod:`cubicbrdf.kernels`
    compiles them (inlined into its loops, :mod:`cubicbrdf.kernels._loops`)
    when the kernel is first used, caching the loops on disk under the
    piece's own file. A piece may call another module's piece (combined
    calls cubic's and tail's) and the in-loop helpers of
    :mod:`cubicbrdf.lobes._pieces` (``cast``, the coefficients from n).

    Attributes
    ----------
    piece : callable
        ``piece(x, c_1, ..., c_k, u_1, ...)``: the lobe at one x, already
        clamped to [0, 1] in its dtype, from the coefficients ``c_j`` and
        the ``uniforms`` ``u_j``, in x's dtype; the same operations in the
        same order as the numpy evaluator, so that both round alike.
    coefficients : callable or None
        ``coefficients(n, **resolved_options)`` -> the ``c_j``, float64 on
        the host (scalars, or arrays shaped like n), cast to x's dtype by
        ``casts``. None: the shader's coefficient record
        (:meth:`LobeModel.coefficients`), field by field.
    from_n : callable or None
        ``from_n(n, like, e_1, ...)`` -> the tuple ``(c_1, ..., c_k)`` for
        one element's float64 n, in the dtype of ``like`` (the clamped x):
        an exponent per value (a gloss map) then costs no host pass. None:
        an array n broadcasts the host's coefficients instead.
    uniforms : callable or None
        ``uniforms(**resolved_options)`` -> constants that do not depend on
        n, cast to x's dtype and passed after the coefficients.
    from_n_constants : callable or None
        ``from_n_constants(**resolved_options)`` -> the float64 ``e_j`` of
        ``from_n``.
    casts : tuple of callable or None
        The host-side cast of each coefficient (default: all
        :func:`~cubicbrdf._checks.to_dtype`, saturating); the paper's
        monomial forms cast theirs as written
        (:func:`~cubicbrdf._checks.to_dtype_as_written`), as their numpy
        evaluators do.
    parallel_min : int or None
        Shortest output run on numba's thread pool (None: the kernels'
        default, for lobes of ~0.3 ns a value; libm lobes pay off sooner).
    float32_from_n : bool
        Whether ``from_n`` computes float32 coefficients with the in-shader
        forms (polynomials in 1/n, ``glsl/from_n.glsl``), within 2e-6 of the
        float64 lobe rather than bit for bit the host's (what the tests hold
        it to).

    Examples
    --------
    >>> from cubicbrdf.lobes import LOBE_METHODS
    >>> spec = LOBE_METHODS["schlick"].kernel
    >>> spec.piece.__name__, spec.piece(0.5, 2.0)  # plain Python too: Schlick's at x = 0.5, n - 1 = 2
    ('_schlick', 0.25)
    """

    piece: Callable[..., Any]
    coefficients: Callable[..., Any] | None = None
    from_n: Callable[..., Any] | None = None
    uniforms: Callable[..., Any] | None = None
    from_n_constants: Callable[..., Any] | None = None
    casts: tuple[Callable[..., Any], ...] | None = None
    parallel_min: int | None = None
    float32_from_n: bool = False

    def __post_init__(self) -> None:
        for what in ("piece", "coefficients", "from_n", "uniforms", "from_n_constants"):
            value = getattr(self, what)
            if value is not None and not callable(value):
                raise TypeError(f"Kernel.{what} must be callable or None, got {type(value).__name__}")
        if self.casts is not None:
            object.__setattr__(self, "casts", tuple(self.casts))


@dataclass(frozen=True)
class LobeModel:
    r"""One lobe model: its evaluators, options, shader forms, kernel, references and tags.

    Attributes
    ----------
    name : str
        Method name as used by :func:`cubicbrdf.lobe`, the CLI and every tool.
    value, derivative : callable
        Evaluators ``(x, n, **options)`` on already validated input
        (clamped ``x`` in its dtype, float64 ``n``).
    label : str
        Human-readable name for tables and figures.
    reference : str
        Where the model comes from.
    options : mapping
        Keyword options and their defaults; ``fixed`` holds preset values.
    option_checks : mapping
        Option name -> function returning the checked value (raises otherwise).
    exact_at_one : bool
        Whether n = 1 gives exactly x.
    kernel : Kernel, mapping, callable, str or None
        What the compiled kernel is made of: a :class:`Kernel`; for a model
        with forms a mapping form -> :class:`Kernel` (as ``shaders``); or a
        function of the resolved options returning one (power-k's choice by
        k). A str names an importable module with its own
        ``_value(x, n, **options)`` (x unclamped), for a kernel written by
        hand. None, with ``kernel_reason`` saying why there is none.
    shaders : mapping
        Form -> :class:`ShaderSpec` (``""`` for a model without forms).
    glsl : str
        The GLSL file: a stem of this package's ``glsl/`` (``"combined"``) or a path.
    requires : tuple of str
        GLSL files whose functions this one calls.
    tags : frozenset of str
        Where the model belongs (:data:`TAGS`).
    colours : mapping
        Form -> its colour in every figure (``""`` or ``"stable"``: the model's own).
    order : float
        Its place in the registry (and so in tables, menus and figures); the
        package's own modules are discovered and registered in this order.
    kinks : callable or None
        ``kinks(n, **resolved_options)`` -> float64 array of shape
        ``n.shape + (K,)``: the gaps :math:`u = 1 - x` in (0, 1) where
        :math:`\max(f, 0)` is not smooth (the end of its support, a zero of
        f, a jump of a derivative), NaN where one of the K does not exist at
        that n. :mod:`cubicbrdf.physical` puts panel breaks there, graded
        towards them. Not needed for u = 0, u = 1 and the lobe's scale
        :math:`u = s = 1 - 0.5^{1/n}` (the paper's split point), which every
        panel set holds already. None: smooth on (0, 1) but for those.
    closed_form_moment : callable or None
        ``closed_form_moment(n, **resolved_options)`` -> the lobe's first
        moment :math:`I(n) = \int_0^1 \max(f(x), 0)\,x\,dx` in float64, for
        every valid n (no quadrature, no upper limit on n). None: integrated
        by quadrature (``cubicbrdf.physical.hemisphere_moment``).
    closed_form_normalization : callable or None
        ``closed_form_normalization(n, **resolved_options)`` -> the
        normalisation :math:`c_n = 1 / (2\pi I(n))` of the lobe as a
        microfacet distribution, computed directly (``exact``'s
        :math:`(n + 2)/(2\pi)`, rounded once). None: :math:`1 / (2\pi I(n))`
        from ``closed_form_moment`` or quadrature.
    closed_form_sampler : ClosedFormSampler or None
        Its half vectors drawn by an exact inverse CDF
        (``cubicbrdf.physical.sampling_kind`` says ``"closed form"``); None:
        by a tabulated inverse CDF (``"table"``).
    """

    name: str
    value: Callable[..., Any]
    derivative: Callable[..., Any]
    label: str
    reference: str
    shaders: Mapping[str, ShaderSpec]
    glsl: str
    options: Mapping[str, Any] = field(default_factory=dict)
    fixed: Mapping[str, Any] = field(default_factory=dict)
    option_checks: Mapping[str, Callable[[Any], Any]] = field(default_factory=dict)
    exact_at_one: bool = True
    kernel: Kernel | Mapping[str, Kernel] | Callable[..., Kernel] | str | None = None
    kernel_reason: str | None = None
    requires: tuple[str, ...] = ()
    tags: frozenset[str] = frozenset()
    colours: Mapping[str, str] = field(default_factory=lambda: {"": "tab:gray"})
    order: float = 100.0
    kinks: Callable[..., Any] | None = None
    closed_form_moment: Callable[..., Any] | None = None
    closed_form_normalization: Callable[..., Any] | None = None
    closed_form_sampler: ClosedFormSampler | None = None

    def __post_init__(self) -> None:
        unknown = set(self.tags) - set(TAGS)
        if unknown:
            raise ValueError(f"model {self.name!r}: unknown tags {sorted(unknown)}; known: {sorted(TAGS)}")
        if self.kernel is None and not self.kernel_reason:
            raise ValueError(f"model {self.name!r}: no kernel and no kernel_reason saying why")
        if not self.shaders:
            raise ValueError(f"model {self.name!r} declares no shader function")
        if not (self.kernel is None or isinstance(self.kernel, (Kernel, Mapping, str)) or callable(self.kernel)):
            raise TypeError(f"model {self.name!r}: kernel must be a Kernel, a mapping of forms to Kernels, a "
                            f"function of the options, a module name or None, got {type(self.kernel).__name__}")
        for what in ("kinks", "closed_form_moment", "closed_form_normalization"):
            if getattr(self, what) is not None and not callable(getattr(self, what)):
                raise TypeError(f"model {self.name!r}: {what} must be callable or None, got "
                                f"{type(getattr(self, what)).__name__}")
        if self.closed_form_sampler is not None and not isinstance(self.closed_form_sampler, ClosedFormSampler):
            raise TypeError(f"model {self.name!r}: closed_form_sampler must be a ClosedFormSampler or None, got "
                            f"{type(self.closed_form_sampler).__name__}")
        object.__setattr__(self, "tags", frozenset(self.tags))

    @property
    def forms(self) -> tuple[str, ...]:
        """The forms it has (``("stable", "monomial")`` for the paper's pieces, else ``()``)."""
        return tuple(f for f in self.shaders if f)

    def colour(self, form: str = "") -> str:
        """Its colour in figures, for ``form`` (the model's own colour when the form has none)."""
        default = self.colours.get("", self.colours.get("stable", "tab:gray"))
        return self.colours.get(form, default)

    def resolve_options(self, options: Mapping[str, Any]) -> dict[str, Any]:
        """Check ``options`` against this model's and return the full set to pass on."""
        check_options(f"method {self.name!r}", options, self.options)
        resolved = {**self.options, **self.fixed, **options}
        if "form" in resolved:
            resolved["form"] = check_form(resolved["form"])
        for name, check in self.option_checks.items():
            if name in resolved:
                resolved[name] = check(resolved[name])
        return resolved

    def shader(self, **options: Any) -> ShaderSpec:
        """The :class:`ShaderSpec` of the form ``options`` select."""
        resolved = self.resolve_options(options)
        return self.shaders[resolved.get("form", "")]

    def compiled_kernel(self, resolved: Mapping[str, Any]) -> Kernel | str | None:
        """The :class:`Kernel` (or module name) of the variant that the resolved options select."""
        kernel = self.kernel
        if isinstance(kernel, Mapping):
            return kernel[resolved.get("form", "")]
        if callable(kernel) and not isinstance(kernel, Kernel):
            return kernel(**resolved)
        return kernel

    def coefficients(self, n: Any, **options: Any) -> Any:
        """The host-side coefficient record (the shader struct's fields) at exponent ``n``."""
        resolved = self.resolve_options(options)
        return self.shaders[resolved.get("form", "")].coefficients(n, **resolved)


def shader_spec(function: str, struct: str, coefficients: Callable[..., Any], record: type,
                from_n: str | None = None, support: str | None = None) -> ShaderSpec:
    """A :class:`ShaderSpec` whose fields are those of the NamedTuple ``record``."""
    return ShaderSpec(function, struct, coefficients, tuple(record._fields), from_n, support)


def public_function(model: LobeModel, *, derivative: bool = False) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Decorator: ``model``'s public numpy function (``<name>_lobe``, or its derivative) from a stub.

    The stub declares the function's signature, ``(x, n, <options>)``, and its
    docstring (the formula, parameters, examples); its body is never run. The
    function checks its options as :func:`cubicbrdf.lobe` does
    (:meth:`LobeModel.resolve_options`), then x and n
    (:func:`~cubicbrdf._checks.prepare`), and evaluates ``model.value`` (or
    ``model.derivative``, 0 outside [0, 1]) on the numpy backend; a masked x
    or n gives a masked result.

    Examples
    --------
    >>> from cubicbrdf.lobes import LOBE_METHODS
    >>> @public_function(LOBE_METHODS["exact"])
    ... def my_exact_lobe(x, n):
    ...     "x^n."
    >>> float(my_exact_lobe(0.5, 2)), my_exact_lobe.__doc__
    (0.25, 'x^n.')
    """

    def make(stub: Callable[..., Any]) -> Callable[..., Any]:
        signature = inspect.signature(stub)
        options = list(signature.parameters)[2:]

        @functools.wraps(stub)
        def public(x: Any, n: Any, *args: Any, **kwargs: Any) -> Any:
            given = signature.bind(x, n, *args, **kwargs).arguments  # the stub's TypeErrors for bad calls
            resolved = model.resolve_options({name: given[name] for name in options if name in given})
            xa, na, scalar = prepare(x, n)
            if derivative:
                return finish(zero_outside(x, model.derivative(xa, na, **resolved)), scalar)
            return finish(model.value(xa, na, **resolved), scalar)

        return keeps_masks(public)

    return make


# -- the registry --------------------------------------------------------------------------------------

_REGISTRY: dict[str, LobeModel] = {}
_VERSION = [0]

NAME_PATTERN = re.compile(r"[a-z][a-z0-9]*(?:_[a-z0-9]+)*")
"""A model name: lower-case ASCII letters and digits in words joined by single underscores, a letter
first. It becomes part of identifiers in every shading language, C and JavaScript (no ``__``, which GLSL
reserves, and no leading or trailing ``_``)."""

RESERVED_NAMES = frozenset({"all", "constructor", "prototype"})
"""Names no model may take although :data:`NAME_PATTERN` allows them: ``all`` (every tool's word for the
whole registry) and ``constructor`` and ``prototype``, which a JavaScript object already has
(``__proto__``, ``toString``, ``hasOwnProperty``, ... fail the pattern already): the JavaScript module's
and the explorer's ``MODELS`` objects could not hold them apart from it."""


def registry() -> Mapping[str, LobeModel]:
    """A live read-only view of every registered model, in registration order."""
    return _VIEW


_VIEW: Mapping[str, LobeModel] = MappingProxyType(_REGISTRY)


def register(model: LobeModel, *, replace: bool = False) -> LobeModel:
    """Add ``model`` to the registry (``ValueError`` if the name is taken, unless ``replace``)."""
    if not isinstance(model, LobeModel):
        raise TypeError(f"model must be a LobeModel, got {type(model).__name__}")
    check_model_name(model.name)
    if model.name in _REGISTRY and not replace:
        raise ValueError(f"a model named {model.name!r} is already registered")
    _REGISTRY[model.name] = model
    _VERSION[0] += 1
    return model


def check_model_name(name: Any) -> str:
    """Return ``name`` if a model may take it (:data:`NAME_PATTERN`, not in :data:`RESERVED_NAMES`), else raise.

    Examples
    --------
    >>> check_model_name("my_pow2")
    'my_pow2'
    >>> check_model_name("__proto__")
    Traceback (most recent call last):
    ...
    ValueError: model name must be lower-case ASCII letters, digits and single underscores between them, starting with a letter (as 'my_pow2'), got '__proto__'
    """
    if not isinstance(name, str):
        raise TypeError(f"model name must be a str, got {type(name).__name__}")
    if NAME_PATTERN.fullmatch(name) is None:
        raise ValueError("model name must be lower-case ASCII letters, digits and single underscores between "
                         f"them, starting with a letter (as 'my_pow2'), got {name!r}")
    if name in RESERVED_NAMES:
        raise ValueError(f"model name {name!r} is reserved (reserved: {', '.join(sorted(RESERVED_NAMES))})")
    return name


def snapshot() -> dict[str, LobeModel]:
    """A copy of the registry, for :func:`restore` (an all-or-nothing registration)."""
    return dict(_REGISTRY)


def restore(saved: Mapping[str, LobeModel]) -> None:
    """Put the registry back exactly as :func:`snapshot` saw it: the same models, in the same order."""
    if list(_REGISTRY.items()) != list(saved.items()):
        _REGISTRY.clear()
        _REGISTRY.update(saved)
        _VERSION[0] += 1


def unregister(name: str) -> None:
    """Remove a model (for throw-away models in tests)."""
    _REGISTRY.pop(name)
    _VERSION[0] += 1


def version() -> int:
    """A counter that changes whenever the registry does (for derived tables' caches)."""
    return _VERSION[0]


def models_tagged(tag: str) -> tuple[str, ...]:
    """Names of the registered models carrying ``tag``, in registration order.

    Examples
    --------
    >>> models_tagged("recommended")
    ('exp2poly',)
    """
    check_choice(tag, TAGS, what="tag")
    return tuple(name for name, model in _REGISTRY.items() if tag in model.tags)


def model_key(name: str, options: Mapping[str, Any] | None = None) -> str:
    """The one spelling of a model and its form: ``"combined"`` or ``"combined:monomial"``.

    Examples
    --------
    >>> model_key("combined", {"form": "monomial"}), model_key("combined", {"form": "stable"})
    ('combined:monomial', 'combined')
    """
    form = (options or {}).get("form", "stable")
    return name if form in ("stable", "") else f"{name}:{form}"


def _old_spelling(name: str) -> tuple[str, str] | None:
    """``combined_monomial`` -> ``("combined", "monomial")``: the spelling before the model unit."""
    base, _, form = name.rpartition("_")
    model = _REGISTRY.get(base)
    if name in _REGISTRY or model is None or form not in model.forms or form == "stable":
        return None
    return base, form


def parse_model_name(text: Any, what: str = "model") -> tuple[str, dict[str, Any]]:
    """``"combined:monomial"`` -> ``("combined", {"form": "monomial"})``: the one parser of model names.

    The old spelling ``combined_monomial`` (analysis JSON keys and plot
    labels before the model unit) is still read, with a ``DeprecationWarning``.

    Examples
    --------
    >>> parse_model_name("combined:monomial")
    ('combined', {'form': 'monomial'})
    >>> parse_model_name("Exact")
    ('exact', {})
    """
    if not isinstance(text, str):
        raise TypeError(f"{what} must be a model name (str), got {type(text).__name__}")
    name, sep, form = text.partition(":")  # check_choice normalises (and shows the text as given)
    old = None if sep else _old_spelling(name.strip().lower())
    if old is not None:
        warnings.warn(f"{what} {text!r}: the spelling 'name_form' is deprecated; write "
                      f"{':'.join(old)!r}", DeprecationWarning, stacklevel=2)
        name, form, sep = *old, ":"
    if sep and not form:
        raise ValueError(f"{what} {text!r} is not a model name (MODEL or MODEL:FORM)")
    name = check_choice(name, _REGISTRY, what=what)
    model = _REGISTRY[name]
    if sep and not model.forms:
        raise ValueError(f"{what} {text!r}: model {name!r} has no forms")
    # one spelling: the form normalised, and the default form ("combined:stable") is the bare name
    options = {"form": check_form(form)} if sep else {}
    if options.get("form") == model.options.get("form"):
        options = {}
    return name, options


def variants(tag: str | None = None) -> tuple[str, ...]:
    """Every registered model and form, spelled by :func:`model_key` (optionally only those with ``tag``).

    Examples
    --------
    >>> [v for v in variants() if v.startswith("combined")]
    ['combined', 'combined:monomial']
    """
    out = []
    for name, model in _REGISTRY.items():
        if tag is not None and tag not in model.tags:
            continue
        out.extend(model_key(name, {"form": form}) for form in (model.forms or ("",)))
    return tuple(out)


def resolve_path(glsl: str) -> Path | None:
    """The path of a GLSL file named by a path (None for a package file stem)."""
    return Path(glsl) if ("/" in glsl or glsl.endswith(".glsl")) else None
