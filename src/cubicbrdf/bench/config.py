"""What ``cubicbrdf bench``'s CPU and GL parts measure and how long: :class:`BenchConfig`."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from .._checks import check_positive_int
from ..lobes import LOBE_METHODS, LobeModel, get_model

__all__ = ["BenchConfig"]


@dataclass(frozen=True)
class BenchConfig:
    """What to measure and how long.

    Attributes
    ----------
    size : int
        Number of float32 values for the CPU benchmark (2**22 by default).
    reps : int
        Timed repetitions per figure (median reported), >= 1; 7 by default.
    n : float
        Specular exponent of every lobe.
    gl_size : (int, int)
        Framebuffer of the GL ALU benchmark.
    gl_lights : int
        Lights per pixel in the GL ALU benchmark.
    frame_size : (int, int)
        Frame of the scene benchmark.
    frame_lights : tuple of int
        Light counts of the scene benchmark.
    methods : tuple of str
        Lobe methods to measure (all by default).
    models : mapping
        Each method's :class:`~cubicbrdf.lobes.LobeModel`, looked up once when the configuration is made.
    """

    size: int = 2**22
    reps: int = 7
    n: float = 25.0
    gl_size: tuple[int, int] = (512, 512)
    gl_lights: int = 64
    frame_size: tuple[int, int] = (1920, 1080)
    frame_lights: tuple[int, ...] = (1, 16, 64)
    methods: tuple[str, ...] = field(default_factory=lambda: tuple(LOBE_METHODS))
    models: Mapping[str, LobeModel] | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        check_positive_int(self.size, "size", minimum=1, maximum=2**28)
        check_positive_int(self.reps, "reps", minimum=1, maximum=1000)
        check_positive_int(self.gl_lights, "gl_lights", minimum=1, maximum=256)
        # an unknown name fails here, not midway through a long run
        object.__setattr__(self, "models", MappingProxyType({method: get_model(method) for method in self.methods}))

    @classmethod
    def quick(cls, size: int | None = None) -> BenchConfig:
        """A configuration that finishes in well under a minute on two cores."""
        return cls(size=size or 2**20, reps=3, gl_size=(256, 256), gl_lights=32, frame_size=(640, 360),
                   frame_lights=(1, 16))
