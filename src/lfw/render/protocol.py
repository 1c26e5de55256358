"""What the renderer's parts promise each other, as :class:`typing.Protocol` classes.

Nothing here loads the canvas, OpenCV or a kernel: the spec layer and the
element modules name these types freely.
"""
from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any, Protocol, runtime_checkable

import numpy as np

from lfw.render.context import FlareContext
from lfw.render.frame import Frame
from lfw.render.levels import Region


class ConcreteSpec(Protocol):
    """A flare with one value per property (:class:`lfw.spec.FlareSpec`)."""

    globals: dict[str, Any]
    elements: list[Any]


class Backend(Protocol):
    """The array operations a canvas runs on (:class:`lfw.render.backend.CpuBackend`)."""

    xp: Any

    def resize(self, image: np.ndarray, width: int, height: int, *, area: bool = False,
               dst: np.ndarray | None = None) -> np.ndarray: ...
    def warp(self, image: np.ndarray, matrix: np.ndarray, width: int, height: int, *,
             inverse: bool = False) -> np.ndarray: ...
    def blur(self, image: np.ndarray, sigma: float) -> np.ndarray: ...
    def pad(self, image: np.ndarray, top: int, bottom: int, left: int, right: int) -> np.ndarray: ...
    def convolve(self, image: np.ndarray, kernel: np.ndarray) -> np.ndarray: ...
    def add(self, a: np.ndarray, b: np.ndarray, dst: np.ndarray | None = None) -> np.ndarray: ...
    def add_rgb(self, pixels: np.ndarray, value: Any, rgb: Any) -> None: ...
    def table_product_sum(self, index_a: np.ndarray, index_b: np.ndarray, tables_a: Any,
                          tables_b: Any) -> np.ndarray: ...
    def canvas_pass(self, coarse: np.ndarray | None, r: int, box: Any, patches: Any, width: int, height: int,
                    mode: str = "layer", target: np.ndarray | None = None, workspace: Any = None) -> np.ndarray: ...
    def texture(self, name: str) -> np.ndarray: ...
    def texture_mip(self, name: str, level: int) -> np.ndarray: ...
    def ghost_texture(self, name: str, softness: float, rim: float) -> tuple[np.ndarray, float]: ...
    def ghost_texture_mip(self, name: str, softness: float, rim: float, level: int) -> np.ndarray: ...


class Surface(Protocol):
    """What an element's ``draw`` sees of the canvas (:class:`lfw.render.canvas.Canvas`)."""

    frame: Frame
    backend: Backend

    def level_for(self, feature_px: float, samples: float = 2.5) -> int: ...
    def region(self, factor: int, x0: float, y0: float, x1: float, y1: float) -> Region: ...
    def whole(self, factor: int) -> Region: ...


@runtime_checkable
class ElementType(Protocol):
    """An element type's module (see :mod:`lfw.render.elements`): its declarations,
    ``layout`` (element + context -> a frozen layout in pixels, or None) and
    ``draw`` (layout -> light added into the canvas)."""

    @property
    def COMPONENT(self) -> str: ...  # noqa: N802 - module constants
    @property
    def PROPERTIES(self) -> Mapping[str, Any]: ...  # noqa: N802
    @property
    def HONOURS(self) -> Iterable[str]: ...  # noqa: N802

    def layout(self, element: Any, ctx: FlareContext, /) -> Any: ...
    def draw(self, layout: Any, canvas: Surface, /) -> None: ...
