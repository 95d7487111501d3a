"""Lobe models: one module per family, numpy only, and the one dispatcher.

========================  =====================================================
method                    lobe :math:`f(x)`, x the cosine, n the exponent
========================  =====================================================
``exact``                 :math:`x^n` (Blinn-Phong with N.H, Phong with R.V)
``schlick``               :math:`x / (n - n x + x)` (Schlick 1994)
``power_k``               :math:`\\cos^k(\\sqrt{n/k}\\arccos x)`, option ``k`` (default 4)
``power_k2/4/8``          presets of ``power_k`` with k = 2, 4, 8
``sg``                    :math:`e^{-n(1-x)}` (spherical Gaussian, Lagarde 2012)
``cubic``                 the paper's cubic (epicentre only), option ``form``
``tail``                  the paper's rational tail, option ``form``
``combined``              the paper's gg: cubic for x >= q, tail below, option ``form``
========================  =====================================================

:data:`LOBE_METHODS` maps each name to a :class:`LobeModel`;
:func:`lobe` and :func:`lobe_derivative` dispatch through it, to the numpy
evaluators here or (``backend=``) to the compiled kernels of
:mod:`cubicbrdf.kernels`, which are imported only when first used.
:func:`resolved_model` turns a name (and options) into a :class:`ResolvedModel`
once, for the tools below a public function to pass on.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import importlib.util
import math
import os
import pkgutil
import re
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from .._optional import MissingExtraError
from .._checks import (
    _real_array,
    as_cosine,
    as_exponent,
    check_broadcast,
    check_choice,
    finish,
    keeps_masks,
    prepare,
    zero_outside,
)
from . import _backends as _kernels  # the compiled backend, known by name: loaded on first use
from ._forms import check_form
from .model import (
    Kernel,
    LobeModel,
    ShaderSpec,
    model_key,
    models_tagged,
    parse_model_name,
    register,
    registry,
    restore,
    shader_spec,
    snapshot,
    variants,
)
from .combined import combined_lobe, combined_lobe_derivative
from .cubic import cubic_lobe, cubic_lobe_derivative
from .exact import exact_lobe, exact_lobe_derivative
from .lagarde2012 import sg_lobe, sg_lobe_derivative
from .power_k import power_k_lobe, power_k_lobe_derivative
from .rational4 import rational4_lobe, rational4_lobe_derivative
from .schlick1994 import schlick_lobe, schlick_lobe_derivative
from .tail import tail_lobe, tail_lobe_derivative

__all__ = [
    "LOBE_METHODS",
    "Kernel",
    "LobeModel",
    "ShaderSpec",
    "model_key",
    "models_tagged",
    "parse_model_name",
    "register_model",
    "ResolvedModel",
    "resolve_model",
    "resolved_model",
    "shader_spec",
    "variants",
    "combined_lobe",
    "combined_lobe_derivative",
    "cubic_lobe",
    "cubic_lobe_derivative",
    "exact_lobe",
    "exact_lobe_derivative",
    "lobe",
    "lobe_derivative",
    "power_k_lobe",
    "power_k_lobe_derivative",
    "RECOMMENDED_METHOD",
    "rational4_lobe",
    "rational4_lobe_derivative",
    "schlick_lobe",
    "schlick_lobe_derivative",
    "sg_lobe",
    "sg_lobe_derivative",
    "tail_lobe",
    "tail_lobe_derivative",
]


def _package_models() -> list[LobeModel]:
    """Every ``MODEL`` / ``MODELS`` declared by a module of this package, by ``order``: adding a model
    module is all it takes to register it."""
    found = []
    for info in pkgutil.iter_modules(__path__):
        if info.name.startswith("_") or info.name == "model":
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        found.extend(getattr(module, "MODELS", None) or ((module.MODEL,) if hasattr(module, "MODEL") else ()))
    return sorted(found, key=lambda m: (m.order, m.name))


for _model in _package_models():
    register(_model)

LOBE_METHODS: Mapping[str, LobeModel] = registry()
"""Every registered lobe model by name (a live read-only view of the registry, :mod:`.model`)."""

RECOMMENDED_METHOD = models_tagged("recommended")[0]
"""The method we recommend (the model tagged ``recommended``), on the evidence of
docs/beyond.md: ``poly8``, x max(0, P(t))^8, with no division and no
transcendental function. Over every real n in [1, 1e5] it stays within
0.400 % of the peak over the whole lobe (at n = 1.5; ``rational4``: 0.515 %,
the paper's combined lobe: 10 %) and 0.200 % relative in the epicentre
(``rational4``: 0.275 %), and on llvmpipe it costs 0.24x pow against
``rational4``'s 0.20x and combined's 0.24x in the same run (a tie within
noise). ``lobe()``'s default stays the paper's ``"combined"``."""


def _private_module_name(path: Path) -> str:
    """The module name an outside model file is loaded under: private to this package, one per file.

    Never a top-level name, so that a file called ``tomllib.py`` or ``mitsuba.py`` cannot stand in for
    the real module; the same file always gets the same name (numba's disk cache keys on it).
    """
    slug = re.sub(r"\W", "_", path.stem)
    digest = hashlib.sha256(os.fsencode(path.resolve())).hexdigest()[:12]
    return f"{__name__}._outside_{slug}_{digest}"


def register_model(source: LobeModel | str | os.PathLike, *, replace: bool = False) -> tuple[LobeModel, ...]:
    """Register a lobe model defined outside the package; it is then known to every tool.

    Parameters
    ----------
    source : LobeModel or path
        A :class:`LobeModel`, or a Python file that declares ``MODEL`` (or
        ``MODELS``) as the package's own model modules do. The model's
        ``glsl`` is then a path to its GLSL file, and its ``kernel`` (if
        any) a :class:`~cubicbrdf.lobes.model.Kernel` of pieces in the file,
        as in the package (or the dotted name of an importable module with
        a hand-written ``_value``: for the file itself, ``__name__`` or its stem).
        The file is loaded as a private module of this package
        (``cubicbrdf.lobes._outside_<stem>_<hash>``), never under its
        stem, so a file named like another module (``tomllib.py``) shadows
        nothing.
    replace : bool
        Replace a registered model of the same name instead of refusing it.

    Returns
    -------
    tuple of LobeModel
        The models registered.

    Raises
    ------
    ValueError, TypeError
        A file that is not a ``.py`` file, declares no model, or whose code
        or models fail (the model file's own exception is raised as is); a
        name that is taken (without ``replace``), reserved
        (:data:`~cubicbrdf.lobes.model.RESERVED_NAMES`) or not a plain name
        (:data:`~cubicbrdf.lobes.model.NAME_PATTERN`). All or nothing:
        after any failure the registry is exactly as it was (a built-in
        that a ``replace`` displaced is back) and no module is left behind.

    Examples
    --------
    See docs/adding-a-model.md; a model is::

        MODEL = LobeModel("mypow", value, derivative, "x^n via exp2", "my note",
                          shaders={"": shader_spec("mypow", "MypowStruct", coefficients, Record)},
                          glsl="/path/to/mypow.glsl", kernel=Kernel(piece), tags={"whole_lobe"})
    """
    saved = snapshot()
    if isinstance(source, LobeModel):
        return (register(source, replace=replace),)
    path = Path(source)
    if path.suffix != ".py" or not path.is_file():
        raise ValueError(f"source must be a LobeModel or a .py file that declares MODEL, got {str(source)!r}")
    name = _private_module_name(path)
    previous = sys.modules.get(name)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # importable by that name: its kernel (and numba's cache) find it
    try:
        spec.loader.exec_module(module)
        models = getattr(module, "MODELS", None) or ((module.MODEL,) if hasattr(module, "MODEL") else ())
        if not models:
            raise ValueError(f"{str(path)!r} declares neither MODEL nor MODELS")
        # a kernel named by the file's stem (the spelling before private names) is this module
        models = [dataclasses.replace(m, kernel=name) if isinstance(m, LobeModel) and m.kernel == path.stem else m
                  for m in models]
        return tuple(register(model, replace=replace) for model in models)
    except BaseException:  # all or none: the registry exactly as it was, replaced models included
        restore(saved)
        if previous is None:
            sys.modules.pop(name, None)
        else:
            sys.modules[name] = previous
        raise


@dataclasses.dataclass(frozen=True, eq=False, repr=False)
class ResolvedModel:
    """A model name resolved once: the :class:`LobeModel` and its full, checked options.

    What :func:`resolved_model` returns and what the tools below the public
    functions pass on, so that a name is parsed and its options checked once,
    where it comes in. :func:`lobe`, :func:`lobe_derivative`, the functions of
    :mod:`cubicbrdf.physical`, :func:`cubicbrdf.shade`, :func:`cubicbrdf.glsl.shader_lobe`,
    :func:`cubicbrdf.glsl.shader_uniforms`, the ``from_n`` helpers of
    :mod:`cubicbrdf.glsl.in_shader` and the analysis' ``models`` take one where they take a
    method name (without options of its own: it has them already).

    Attributes
    ----------
    model : LobeModel
        The registered model.
    options : mapping
        Its options, defaults, presets' fixed values and ``form`` included, checked
        (read-only, in :meth:`LobeModel.resolve_options`' order).

    Examples
    --------
    >>> choice = resolved_model("combined:monomial")
    >>> choice.name, choice.form, choice.key
    ('combined', 'monomial', 'combined:monomial')
    >>> resolved_model("power_k4").kwargs
    {'k': 4.0}
    """

    model: LobeModel
    options: Mapping[str, Any]

    def __post_init__(self) -> None:
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))

    @property
    def name(self) -> str:
        """The model's name (``"combined"``)."""
        return self.model.name

    @property
    def form(self) -> str:
        """Its form (``"stable"``, ``"monomial"``), ``""`` for a model without forms."""
        return self.options.get("form", "")

    @property
    def key(self) -> str:
        """The one spelling of model and form (:func:`model_key`): ``"combined"``, ``"combined:monomial"``."""
        return model_key(self.model.name, self.options)

    @property
    def shader(self) -> ShaderSpec:
        """The :class:`ShaderSpec` of its form."""
        return self.model.shaders[self.form]

    @property
    def kwargs(self) -> dict[str, Any]:
        """Its options as a new dict, to pass on as keywords."""
        return dict(self.options)

    @classmethod
    def of(cls, model: LobeModel, options: Mapping[str, Any] | None = None) -> ResolvedModel:
        """A registered model (not a name: nothing to look up) with ``options`` checked, its defaults by default.

        Examples
        --------
        >>> ResolvedModel.of(LOBE_METHODS["power_k"]).kwargs
        {'k': 4.0}
        """
        return cls(model, model.resolve_options(options or {}))

    def __repr__(self) -> str:
        return f"ResolvedModel({self.key!r}, {dict(self.options)!r})"

    def _identity(self) -> tuple[str, tuple[tuple[str, Any], ...]]:
        return self.model.name, tuple(sorted(self.options.items()))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ResolvedModel):
            return NotImplemented
        return self.model is other.model and self._identity() == other._identity()

    def __hash__(self) -> int:
        return hash(self._identity())


def resolved_model(method: Any, options: Mapping[str, Any] | None = None, *, what: str = "method",
                   forms: bool = True) -> ResolvedModel:
    """A method name (``MODEL`` or ``MODEL:FORM``) and its options, resolved: a :class:`ResolvedModel`.

    A :class:`ResolvedModel` is returned as it is (it may not come with options).
    ``what`` names the argument in errors; ``forms=False`` takes a bare model name only
    (``MODEL``, as :func:`get_model`: ``"combined:monomial"`` is an unknown name).

    Examples
    --------
    >>> resolved_model("Combined", {"form": "monomial"}).key
    'combined:monomial'
    """
    if isinstance(method, ResolvedModel):
        if options:
            raise TypeError(f"options {dict(options)!r} go with a method name; a resolved model "
                            f"{method.key!r} has its own")
        return method
    if not forms:
        check_choice(method, LOBE_METHODS, what=what)
    return ResolvedModel(*resolve_model(method, options, what=what))


def resolve_model(method: Any, options: Mapping[str, Any] | None = None, *,
                  what: str = "method") -> tuple[LobeModel, dict[str, Any]]:
    """The model a name stands for (``MODEL`` or ``MODEL:FORM``) and its full, checked options.

    A form in the name and a ``form`` option must agree. A :class:`ResolvedModel`
    (without options) gives its own model and options. ``what`` names the argument in errors.

    Examples
    --------
    >>> model, options = resolve_model("combined:monomial")
    >>> model.name, options
    ('combined', {'form': 'monomial'})
    """
    if isinstance(method, ResolvedModel):
        choice = resolved_model(method, options)
        return choice.model, choice.kwargs
    options = dict(options or {})
    name, named = parse_model_name(method, what=what)
    if "form" in named and "form" in options and check_form(options["form"]) != named["form"]:
        raise ValueError(f"{what} {method!r} contradicts form={options['form']!r}")
    model = LOBE_METHODS[name]
    return model, model.resolve_options({**options, **named})


def get_model(method: Any) -> LobeModel:
    """Return the :class:`LobeModel` for a method name (normalised, validated) or a :class:`ResolvedModel`."""
    if isinstance(method, ResolvedModel):
        return method.model
    return LOBE_METHODS[check_choice(method, LOBE_METHODS)]


def _backend(backend: Any) -> str:
    return check_choice(backend, _kernels.BACKENDS, what="backend")


def _output_size(x: np.ndarray, n: np.ndarray) -> int:
    return x.size if n.ndim == 0 else math.prod(np.broadcast_shapes(x.shape, n.shape))


def _kernel_for(model: LobeModel, backend: str, x: np.ndarray, n: np.ndarray) -> Callable[..., Any] | None:
    """The compiled value function to run ``model`` on, or None for numpy (errors for an impossible "numba")."""
    if backend == "numba":
        if model.kernel is None:
            raise ValueError(f"method {model.name!r} has no compiled kernel ({model.kernel_reason}); use backend='numpy'")
        if x.dtype not in _kernels.DTYPES:
            raise TypeError(
                f"backend 'numba' evaluates float32 and float64, got x of dtype {x.dtype}; "
                "use backend='numpy' or convert x"
            )
        if not _kernels.available():
            raise MissingExtraError("backend 'numba' needs the numba package, which is not installed: "
                                    "pip install 'cubicbrdf[numba]'")
        return _kernels.compiled(model)
    if (
        model.kernel is None
        or x.dtype not in _kernels.DTYPES
        or _output_size(x, n) < _kernels.AUTO_MIN_SIZE
        or not _kernels.available()
    ):
        return None
    try:
        return _kernels.compiled(model)
    except ImportError:  # numba present but broken: "auto" quietly stays on numpy
        return None


@keeps_masks
def lobe(x: Any, n: Any, method: str = "combined", backend: str = "auto", **options: Any) -> Any:
    r"""Evaluate a specular lobe :math:`f(x; n)` by method name.

    Parameters
    ----------
    x : array_like
        Cosine: N.H (Blinn) or R.V (Phong), any real values (ints, float16,
        float32, float64, ...). Clamped to [0, 1] (-0.0 and -inf give +0.0,
        +inf gives 1); NaN stays NaN. A ``numpy.ma`` masked array gives a
        masked result with the same mask. Strings, objects, complex, ragged
        lists: TypeError naming ``x``.
    n : float or array_like
        Specular exponent, finite and >= 1 (up to float64's largest value);
        broadcasts against ``x`` (ValueError if it cannot). NaN, inf, n < 1:
        ValueError naming ``n`` and showing the value; non-real: TypeError.
    method : str, default "combined"
        One of :data:`LOBE_METHODS` (the paper's combined function by default), or a
        :class:`ResolvedModel`.
    backend : {"auto", "numpy", "numba"}, default "auto"
        ``"numpy"``: the numpy evaluators of :mod:`cubicbrdf.lobes`.
        ``"numba"``: the fused compiled kernels of :mod:`cubicbrdf.kernels`
        (float32 and float64 only; ImportError without numba). ``"auto"``:
        the kernels when numba is installed, the dtype is float32/float64 and
        the output has at least :data:`cubicbrdf.kernels.AUTO_MIN_SIZE`
        values, numpy otherwise. Both agree to float32 rounding: with one
        n the rational lobes bit for bit, including the paper's monomial
        forms where their coefficients overflow the dtype (both give the
        same inf/NaN there); with an array n the float32 kernels compute
        each value's coefficients in the loop from n rounded to float32,
        with the in-shader forms of ``glsl/from_n.glsl`` (no transcendental
        function), within 1e-6 of numpy (measured <= 6.6e-7). Unknown names
        raise ValueError.
    **options
        Model options: ``k`` for ``power_k``, ``form`` ("stable" or
        "monomial") for ``cubic``, ``tail`` and ``combined``. Any other
        keyword raises TypeError.

    Returns
    -------
    numpy.ndarray or numpy scalar
        Shape ``broadcast(x, n)``, dtype ``numpy.result_type(x, 1.0)``.
        The whole-lobe methods (all but the pieces ``cubic`` and ``tail``)
        stay within [0, 1] in their stable forms, are exactly +0 at x = 0
        (``sg``: :math:`e^{-n}`) and 1 at x = 1, for every valid n, with no
        RuntimeWarning. The paper's monomial forms overflow to inf/NaN where
        their coefficients exceed the dtype (documented in their modules).

    References
    ----------
    Romanyuk et al. (2023), doi:10.31649/1681-7893-2023-46-2-37-43.

    Examples
    --------
    >>> import numpy as np
    >>> float(lobe(1.0, 25))
    1.0
    >>> lobe(np.float32(0.99), 25, method="exact").dtype
    dtype('float32')
    >>> round(float(lobe(0.99, 25, method="power_k", k=8)), 4)
    0.7764
    >>> x = np.linspace(0, 1, 5, dtype=np.float32)
    >>> bool(np.array_equal(lobe(x, 25, backend="numpy"), lobe(x, 25, backend="numba")))
    True
    """
    model, resolved = resolve_model(method, options)
    backend = _backend(backend)
    if backend == "numpy":
        xa, na, scalar = prepare(x, n)
    else:
        # Validated but not clamped yet: the kernels clamp in their own pass.
        xa = _real_array(x, "x")
        xa = xa.astype(np.result_type(xa, 1.0), copy=False)
        na = as_exponent(n)
        check_broadcast(xa, na)
        scalar = xa.ndim == 0 and na.ndim == 0
        kernel = _kernel_for(model, backend, xa, na)
        if kernel is not None:
            return finish(kernel(xa, na, **resolved), scalar)
        xa = as_cosine(xa)
    return finish(model.value(xa, na, **resolved), scalar)


@keeps_masks
def lobe_derivative(
    x: Any, n: Any, method: str = "combined", backend: str = "auto", **options: Any
) -> Any:
    r"""Evaluate the derivative :math:`df/dx` of a lobe by method name.

    Same arguments and rules as :func:`lobe`, except that derivatives have
    no compiled kernels: ``backend`` "auto" and "numpy" both use numpy, and
    "numba" raises ValueError.

    It is the derivative of the clamped lobe :math:`f(\mathrm{clamp}(x))`:
    0 for x < 0 and x > 1 (where the clamped lobe is flat); at exactly
    x = 0 and x = 1 the one-sided derivative from inside [0, 1]
    (:math:`f'(0^+)`, :math:`f'(1^-)`), the same for every method; NaN stays
    NaN. Masked arrays keep their mask.

    Examples
    --------
    >>> float(lobe_derivative(1.0, 25, method="exact"))
    25.0
    >>> float(lobe_derivative(1.5, 25, method="exact"))  # clamped: flat beyond 1
    0.0
    """
    model, resolved = resolve_model(method, options)
    if _backend(backend) == "numba":
        raise ValueError(
            "backend 'numba' has no derivative kernels (derivatives run on numpy); "
            "valid backends for lobe_derivative: 'auto', 'numpy'"
        )
    xa, na, scalar = prepare(x, n)
    return finish(zero_outside(x, model.derivative(xa, na, **resolved)), scalar)
