"""OpenEXR float images (the ``openexr`` package: wheels, nothing downloaded at run time).

Public objects: :func:`write_exr`, :func:`read_exr`.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from .._optional import require

__all__ = ["read_exr", "write_exr"]


def write_exr(path: str | os.PathLike, linear: Any) -> None:
    """Write a linear RGB image (H, W, 3) as a float32 (full precision), ZIP-compressed scanline OpenEXR file.

    Channels R, G, B; row 0 is the top of the image, as in the renderers' arrays.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> image = np.linspace(0, 4, 24, dtype=np.float32).reshape(2, 4, 3)
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "frame.exr"
    >>> write_exr(path, image)
    >>> bool(np.array_equal(read_exr(path), image))
    True
    """
    OpenEXR = require("OpenEXR", extra="render", feature="OpenEXR images")

    data = np.ascontiguousarray(linear, dtype=np.float32)
    if data.ndim != 3 or data.shape[2] != 3:
        raise ValueError(f"linear must have shape (H, W, 3), got {data.shape}")
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, {"RGB": data}) as exr:
        exr.write(os.fspath(path))


def read_exr(path: str | os.PathLike) -> np.ndarray:
    """The RGB channels of an OpenEXR file as float32 (H, W, 3)."""
    OpenEXR = require("OpenEXR", extra="render", feature="OpenEXR images")

    with OpenEXR.File(os.fspath(path)) as exr:
        channels = exr.channels()
        if "RGB" in channels:
            return np.asarray(channels["RGB"].pixels, dtype=np.float32)
        return np.stack([np.asarray(channels[c].pixels, dtype=np.float32) for c in "RGB"], axis=-1)
