"""The two ways :mod:`cubicbrdf.bench.isa` fails: a missing system part, or a shader that does not compile."""

from __future__ import annotations


class GPUISAUnavailableError(RuntimeError):
    """A compiler, driver or library the harness needs is missing; the message names what to install."""


class ISACompileError(RuntimeError):
    """A shader or kernel did not compile; :func:`cubicbrdf.bench.isa.measure` names the model and the architecture."""
