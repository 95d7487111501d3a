r"""Exponent maps: a roughness or gloss value per surface point, so that n changes across an object.

An :class:`ExponentMap` is an image of values r in [0, 1] in one exponent
convention (:mod:`cubicbrdf.conventions`: ``alpha``, ``perceptual`` or
``gloss``), read from a PNG file (:func:`load_exponent_map`) or made from a
built-in pattern (:func:`pattern_map`). A surface point with texture
coordinates (u, v) gets

.. math::

    n = \mathrm{n_{conv}}\big(\mathrm{bilinear}(r; u, v)\big),

the map sampled bilinearly *in the convention's own parameter r*, then
turned into n by the convention (:func:`cubicbrdf.exponent_from_roughness`),
then into the lobe's coefficients by its in-shader ``from_n`` -- per
fragment on GL, per pixel on the CPU, the same steps.

Texture coordinates and sampling, for both renderers:

- (u, v) in [0, 1]^2, v upwards: the image's top row is v = 1, its left
  column u = 0 (OpenGL's convention). Texel (row i, column j) of an
  H x W image has its centre at :math:`u = (j + 1/2)/W`,
  :math:`v = 1 - (i + 1/2)/H`.
- Bilinear between the four nearest texel centres; u wraps around (repeat:
  a sphere's longitude and a torus's angles are periodic), v is clamped to
  the edge texels. No mip-maps: a map finer than the pixels it covers
  aliases (the same in both renderers).

Which (u, v) each shape has: :func:`sphere_uv` (analytic spheres),
:mod:`cubicbrdf.render.meshes` (the others), documented in
``docs/rendering.md``.

Public objects: :class:`ExponentMap`, :data:`PATTERNS`, :data:`PATTERN_PARAMETERS`, :data:`MAX_MAP_SIDE`,
:func:`load_exponent_map`, :func:`pattern_map`, :func:`sample_bilinear`,
:func:`sphere_uv`, :func:`spherical_projection_uv`.
"""

from __future__ import annotations

import math
import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._checks import check_choice
from .._optional import require
from ..conventions import DEFAULT_CONVENTION, EXPONENT_CONVENTIONS, exponent_from_roughness

__all__ = [
    "CHANNELS",
    "MAX_MAP_SIDE",
    "PATTERNS",
    "PATTERN_PARAMETERS",
    "ExponentMap",
    "load_exponent_map",
    "pattern_map",
    "sample_bilinear",
    "sphere_uv",
    "spherical_projection_uv",
]

#: Largest side of a map (a texture every GL 3.3 implementation takes; llvmpipe's limit is higher).
MAX_MAP_SIDE = 8192
PATTERNS = ("stripes", "checker", "gradient", "noise")
DIRECTIONS = ("u", "v")
CHANNELS = ("l", "r", "g", "b", "a")  # l: the grey value
_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_COLOUR_TYPES = {0: "greyscale", 2: "RGB", 3: "palette", 4: "greyscale + alpha", 6: "RGBA"}


@dataclass(frozen=True, eq=False)
class ExponentMap:
    """Values r of one exponent convention over (u, v), an image (row 0 at the top, v = 1).

    Attributes
    ----------
    values : numpy.ndarray, (H, W) float32
        r in [0, 1], the convention's own parameter.
    convention : str
        One of :data:`cubicbrdf.conventions.EXPONENT_CONVENTIONS`.
    source : str
        Where it came from: ``"file.png (16-bit)"`` or ``"pattern stripes(...)"``.

    Examples
    --------
    >>> m = ExponentMap(np.array([[0.0, 1.0]]), "gloss", "two texels")
    >>> m.exponent_range()
    (1.0, 8192.0)
    """

    values: np.ndarray
    convention: str = DEFAULT_CONVENTION
    source: str = "array"

    def __post_init__(self) -> None:
        v = np.array(self.values, dtype=np.float32)
        if v.ndim != 2 or min(v.shape) < 1:
            raise ValueError(f"exponent map values must be a 2-D image, got shape {v.shape}")
        if max(v.shape) > MAX_MAP_SIDE:
            raise ValueError(f"exponent map is {v.shape[1]}x{v.shape[0]}; the largest side is {MAX_MAP_SIDE} "
                             f"(MAX_MAP_SIDE)")
        if not np.all((v >= 0) & (v <= 1)):  # NaN fails too
            bad = v[~((v >= 0) & (v <= 1))].flat[0]
            raise ValueError(f"exponent map values must be within [0, 1], got {float(bad)!r}")
        v.setflags(write=False)
        object.__setattr__(self, "values", v)
        object.__setattr__(self, "convention", check_choice(self.convention, EXPONENT_CONVENTIONS, what="convention"))
        object.__setattr__(self, "source", str(self.source))

    def exponent_range(self) -> tuple[float, float]:
        """Smallest and largest n over the texels (bilinear sampling in r stays between them)."""
        lo, hi = float(self.values.min()), float(self.values.max())
        n = exponent_from_roughness(np.array([lo, hi]), self.convention)
        return float(n.min()), float(n.max())

    def exponents(self, u: Any, v: Any) -> np.ndarray:
        """n at texture coordinates (u, v): :func:`sample_bilinear`, then the convention (float64)."""
        return np.asarray(exponent_from_roughness(sample_bilinear(self.values, u, v), self.convention), np.float64)

    def describe(self) -> dict[str, Any]:
        """What the metrics JSON says about the map: source, convention, size, r and n ranges."""
        n_lo, n_hi = self.exponent_range()
        return {"source": self.source, "convention": self.convention, "size": [self.values.shape[1], self.values.shape[0]],
                "r_range": [float(self.values.min()), float(self.values.max())], "n_range": [n_lo, n_hi]}


def sample_bilinear(values: Any, u: Any, v: Any) -> np.ndarray:
    r"""Bilinear sample of an image at (u, v): u repeats, v clamps to the edge, top row at v = 1 (float64).

    .. math::

        x = uW - \tfrac12, \quad y = vH - \tfrac12 \text{ (rows counted from the bottom)}, \quad
        s = (1 - f_y)\big((1 - f_x) t_{00} + f_x t_{10}\big) + f_y\big((1 - f_x) t_{01} + f_x t_{11}\big),

    :math:`f` the fractional parts, :math:`t_{ij}` the texels at
    :math:`\lfloor x \rfloor + i` (mod W) and :math:`\lfloor y \rfloor + j`
    (clamped to [0, H - 1]): what GL's ``LINEAR`` filter with ``REPEAT`` in
    s and ``CLAMP_TO_EDGE`` in t computes.

    Examples
    --------
    >>> img = np.array([[0.0, 1.0]])  # one row, two texels: centres at u = 0.25 and 0.75
    >>> sample_bilinear(img, [0.25, 0.5, 0.75, 1.0], 0.5).tolist()
    [0.0, 0.5, 1.0, 0.5]
    """
    img = np.asarray(values, dtype=np.float64)[::-1]  # row 0 = v's bottom
    h, w = img.shape
    uu, vv = np.broadcast_arrays(np.asarray(u, np.float64), np.asarray(v, np.float64))
    x = uu * w - 0.5
    y = vv * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = x - x0, y - y0
    i0 = np.mod(x0, w).astype(np.intp)
    i1 = np.mod(x0 + 1, w).astype(np.intp)
    j0 = np.clip(y0, 0, h - 1).astype(np.intp)
    j1 = np.clip(y0 + 1, 0, h - 1).astype(np.intp)
    bottom = (1 - fx) * img[j0, i0] + fx * img[j0, i1]
    top = (1 - fx) * img[j1, i0] + fx * img[j1, i1]
    return (1 - fy) * bottom + fy * top


def sphere_uv(normals: Any) -> np.ndarray:
    r"""Longitude/latitude texture coordinates of unit normals of a sphere (world axes, y up), (..., 2).

    .. math::

        u = \frac12 + \frac{\operatorname{atan2}(N_x, N_z)}{2\pi}, \qquad
        v = \frac12 + \frac{\arcsin N_y}{\pi},

    so the point facing +z (towards the built-in cameras) is u = 0.5, u
    grows towards +x, the seam (u = 0 = 1) faces -z, and v = 1 is the north
    pole (+y). The GL sphere shader computes the same from its ray-cast
    normal, with the latitude as :math:`\operatorname{atan2}(N_y, |N_{xz}|)`
    (equal, and more accurate in GLSL than its ``asin``).

    Examples
    --------
    >>> sphere_uv([[0, 0, 1], [1, 0, 0], [0, 1, 0]]).round(6).tolist()
    [[0.5, 0.5], [0.75, 0.5], [0.5, 1.0]]
    """
    nrm = np.asarray(normals, dtype=np.float64)
    u = 0.5 + np.arctan2(nrm[..., 0], nrm[..., 2]) / (2 * math.pi)
    v = 0.5 + np.arcsin(np.clip(nrm[..., 1], -1.0, 1.0)) / math.pi
    return np.stack([u, v], axis=-1)


def spherical_projection_uv(points: Any, centre: Any = None) -> np.ndarray:
    """The fallback for meshes without UVs: :func:`sphere_uv` of the direction from ``centre``
    (default: the centre of the points' bounding box) to each point, (V, 2).

    Triangles that straddle the seam (u = 0 = 1, behind the object along -z)
    interpolate u across the whole map: a thin smeared strip, as with any
    spherical projection.

    Examples
    --------
    >>> spherical_projection_uv([[0, 0, 2], [0, 0, -2], [0, 3, 0], [0, -3, 0]]).round(6).tolist()
    [[0.5, 0.5], [1.0, 0.5], [0.5, 1.0], [0.5, 0.0]]
    """
    p = np.asarray(points, dtype=np.float64)
    c = (p.min(axis=0) + p.max(axis=0)) / 2 if centre is None else np.asarray(centre, np.float64)
    d = p - c
    length = np.linalg.norm(d, axis=-1, keepdims=True)
    d = np.where(length > 0, d / np.where(length > 0, length, 1.0), [0.0, 0.0, 1.0])
    return sphere_uv(d)


# -- files ---------------------------------------------------------------------------------------------


def _png_header(path: Path) -> tuple[int, int, int, int]:
    """Width, height, bit depth and colour type from a PNG's IHDR chunk (read before decoding anything)."""
    name = str(path)
    with open(path, "rb") as fh:
        head = fh.read(33)
    if len(head) < 33 or head[:8] != _PNG_SIGNATURE or head[12:16] != b"IHDR":
        raise ValueError(f"exponent map {name!r} is not a PNG file")
    width, height, depth, colour = struct.unpack(">IIBB", head[16:26])
    return width, height, depth, colour


def load_exponent_map(path: str | os.PathLike, convention: str = DEFAULT_CONVENTION,
                      channel: str | None = None) -> ExponentMap:
    """Read an 8-bit or 16-bit PNG as an :class:`ExponentMap`: r = value / 255 or value / 65535.

    Parameters
    ----------
    path : path
        A ``.png``: 8-bit greyscale, greyscale + alpha, RGB or RGBA, or
        16-bit greyscale (decoded with Pillow). Its pixels are the
        convention's parameter r (0 = 0.0, the largest code = 1.0).
    convention : {"alpha", "perceptual", "gloss"}
        What the values encode.
    channel : {"l", "r", "g", "b", "a"}, optional
        Which channel: needed for RGB and RGBA (glTF keeps roughness in
        ``g``); ``l`` (the default for greyscale) is the grey value, ``a``
        an alpha channel.

    Raises
    ------
    FileNotFoundError
        No such file.
    ValueError
        Not a PNG, a side above :data:`MAX_MAP_SIDE`, a bit depth other than
        8 or 16 (16 only for greyscale: Pillow reads 16-bit colour PNGs as
        8-bit, which would lose the precision silently), a palette image, a
        colour type PNG does not define (anything but 0, 2, 3, 4, 6), a
        missing or wrong ``channel``; each message names the file (and the
        colour type).

    Examples
    --------
    >>> import tempfile
    >>> from PIL import Image
    >>> path = os.path.join(tempfile.mkdtemp(), "g.png")
    >>> Image.fromarray(np.array([[0, 65535]], np.uint16)).save(path)
    >>> load_exponent_map(path, "gloss").values.tolist()
    [[0.0, 1.0]]
    """
    convention = check_choice(convention, EXPONENT_CONVENTIONS, what="convention")
    path = Path(path)
    _check_map_path(path)
    width, height, depth, colour = _png_header(path)
    bands = _check_png_format(str(path), width, height, depth, colour)
    channel = _map_channel(str(path), colour, bands, channel)
    pixels = _decode_png(path, bands, channel, (height, width))
    scale = 65535.0 if depth == 16 else 255.0
    values = pixels.astype(np.float64) / scale
    source = f"{path.name} ({depth}-bit{', channel ' + channel if len(bands) > 1 else ''})"
    return ExponentMap(values, convention, source)


def _check_map_path(path: Path) -> None:
    """A ``.png`` path to a regular file (a FIFO would block the read)."""
    name = str(path)
    if path.suffix.lower() != ".png":
        raise ValueError(f"exponent map {name!r} must be a .png file (8-bit, or 16-bit greyscale)")
    if not path.is_file():
        if path.exists():
            raise ValueError(f"exponent map {name!r} is not a regular file")
        raise FileNotFoundError(f"exponent map {name!r} does not exist")


def _check_png_format(name: str, width: int, height: int, depth: int, colour: int) -> str:
    """Refuse sizes, colour types and bit depths that are not maps; the bands of the rest (``"l"``, ``"rgb"``, ...)."""
    if width < 1 or height < 1 or max(width, height) > MAX_MAP_SIDE:
        raise ValueError(f"exponent map {name!r} is {width}x{height}; " + ("a side of 0 pixels is no image"
                         if min(width, height) < 1 else f"the largest side is {MAX_MAP_SIDE} (MAX_MAP_SIDE)"))
    if colour not in _COLOUR_TYPES:
        raise ValueError(f"exponent map {name!r} has PNG colour type {colour}, which PNG does not define (valid: "
                         + ", ".join(f"{code} {text}" for code, text in _COLOUR_TYPES.items()) + ")")
    kind = _COLOUR_TYPES[colour]
    if colour == 3:
        raise ValueError(f"exponent map {name!r} is a palette PNG; save it as greyscale (8 or 16 bits)")
    if depth not in (8, 16) or (depth == 16 and colour != 0):
        raise ValueError(f"exponent map {name!r} is a {depth}-bit {kind} PNG; maps are 8-bit (greyscale, greyscale + alpha, RGB, RGBA) "
                         f"or 16-bit greyscale")
    return {0: "l", 2: "rgb", 4: "la", 6: "rgba"}[colour]


def _map_channel(name: str, colour: int, bands: str, channel: str | None) -> str:
    """The channel to read: ``l`` by default for greyscale, required for RGB and RGBA, and one the file has."""
    kind = _COLOUR_TYPES[colour]
    if channel is None:
        if colour in (2, 6):
            raise ValueError(f"exponent map {name!r} is {kind}: say which channel holds the values "
                             f"(channel = {', '.join(map(repr, bands))})")
        channel = "l"
    channel = check_choice(channel, CHANNELS, what="channel")
    if channel not in bands:
        raise ValueError(f"exponent map {name!r} ({kind}) has no channel {channel!r}; it has "
                         f"{', '.join(map(repr, bands))}")
    return channel


def _decode_png(path: Path, bands: str, channel: str, shape: tuple[int, int]) -> np.ndarray:
    """The (height, width) integer pixels of ``channel``, decoded with Pillow."""
    Image = require("PIL.Image", extra="render", feature="reading PNG exponent maps")

    name = str(path)
    try:
        with Image.open(path) as im:
            im.load()
            pixels = np.asarray(im)
    except (OSError, SyntaxError, ValueError) as exc:  # Pillow's errors for truncated or corrupt files
        raise ValueError(f"exponent map {name!r} could not be decoded ({' '.join(str(exc).split())})") from exc
    if pixels.ndim == 3:
        pixels = pixels[..., bands.index(channel)]
    if pixels.shape != shape:  # pragma: no cover - Pillow disagreeing with the header
        raise ValueError(f"exponent map {name!r}: decoded shape {pixels.shape} differs from its header")
    return pixels


# -- patterns -------------------------------------------------------------------------------------------


#: Which of pattern_map's shape parameters each pattern takes (low and high: all of them); the others are errors.
PATTERN_PARAMETERS = {"stripes": ("count", "direction", "resolution"), "checker": ("count", "resolution"),
                      "gradient": ("direction", "resolution"), "noise": ("count", "seed")}
_PATTERN_DEFAULTS = {"count": 8, "direction": "u", "seed": 0, "resolution": 256}


def pattern_map(pattern: str, convention: str = DEFAULT_CONVENTION, *, low: float = 0.05, high: float = 0.6,
                count: int | None = None, direction: str | None = None, seed: int | None = None,
                resolution: int | None = None) -> ExponentMap:
    r"""A built-in exponent map: ``stripes``, ``checker``, ``gradient`` or ``noise`` between ``low`` and ``high``.

    Values are r of ``convention`` (for ``alpha``, low r is glossy; for
    ``gloss``, high r is):

    - ``stripes``: ``count`` bands along ``direction`` (u or v), alternating
      ``low`` (the first) and ``high``; ``count = 2`` is a half-and-half map.
    - ``checker``: ``count`` x ``count`` cells, ``low`` at (u, v) = (0, 0).
    - ``gradient``: linear from ``low`` at ``direction`` = 0 to ``high`` at 1.
    - ``noise``: value noise, a ``count`` x ``count`` grid of uniform random
      values in [low, high] (``numpy.random.default_rng(seed)``) sampled
      bilinearly like any map (so it wraps in u).

    The first three are images of ``resolution`` x ``resolution`` texels,
    evaluated at the texel centres; bilinear sampling blurs their edges over
    one texel. A parameter the pattern does not take (:data:`PATTERN_PARAMETERS`:
    ``seed`` for stripes, ``direction`` for checker, ...) is an error, not
    ignored. Defaults: ``count`` 8, ``direction`` u, ``seed`` 0,
    ``resolution`` 256.

    Examples
    --------
    >>> m = pattern_map("stripes", count=2, low=0.1, high=0.5, resolution=4)
    >>> m.values.tolist()[0]
    [0.10000000149011612, 0.10000000149011612, 0.5, 0.5]
    >>> pattern_map("waves")
    Traceback (most recent call last):
    ...
    ValueError: unknown pattern 'waves'; valid patterns: 'stripes', 'checker', 'gradient', 'noise'
    """
    pattern = check_choice(pattern, PATTERNS, what="pattern")
    given = {"count": count, "direction": direction, "seed": seed, "resolution": resolution}
    for name, value in given.items():
        if value is not None and name not in PATTERN_PARAMETERS[pattern]:
            takers = [p for p in PATTERNS if name in PATTERN_PARAMETERS[p]]
            raise ValueError(f"{name} does not apply to pattern {pattern!r} (only to {', '.join(map(repr, takers))}), "
                             f"got {name}={value!r}")
    count, direction, seed, resolution = (_PATTERN_DEFAULTS[k] if v is None else v for k, v in given.items())
    direction = check_choice(direction, DIRECTIONS, what="direction")
    for name, value in (("low", low), ("high", high)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise TypeError(f"{name} must be a number, got {value!r}")
        if not (isinstance(value, int) and abs(value) > 1) and 0 <= float(value) <= 1:
            continue  # (an int beyond float64's range would overflow float(); it is out of range anyway)
        shown = f"a {'negative ' if value < 0 else ''}{len(str(abs(value)))}-digit integer" \
            if isinstance(value, int) and len(str(abs(value))) > 20 else repr(value)
        raise ValueError(f"{name} must be within [0, 1] (a value of the {convention!r} convention), got {shown}")
    for name, value, top in (("count", count, 4096), ("resolution", resolution, MAX_MAP_SIDE), ("seed", seed, 2**63 - 1)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise TypeError(f"{name} must be an integer, got {value!r}")
        if not (0 if name == "seed" else 1) <= value <= top:
            raise ValueError(f"{name} must be >= {0 if name == 'seed' else 1} and <= {top}, got {value!r}")
    low, high = float(low), float(high)
    if pattern == "noise":
        values = np.random.default_rng(int(seed)).uniform(low, high, (int(count), int(count)))
        return ExponentMap(values, convention, f"pattern noise(count={count}, seed={seed}, low={low:g}, high={high:g})")
    c = (np.arange(resolution) + 0.5) / resolution  # texel centres
    u = c[None, :]
    v = c[::-1, None]  # row 0 at the top: v = 1
    along = u if direction == "u" else v
    if pattern == "stripes":
        values = np.where(np.floor(along * count) % 2 == 0, low, high) + 0 * (u + v)
        text = f"stripes(count={count}, direction={direction}"
    elif pattern == "checker":
        values = np.where((np.floor(u * count) + np.floor(v * count)) % 2 == 0, low, high)
        text = f"checker(count={count}"
    else:
        values = low + (high - low) * along + 0 * (u + v)
        text = f"gradient(direction={direction}"
    return ExponentMap(values, convention, f"pattern {text}, low={low:g}, high={high:g})")
