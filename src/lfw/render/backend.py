"""The array operations the canvas and the element profiles run on: the CPU backend.

A canvas owns one backend object (:attr:`lfw.render.canvas.Canvas.backend`);
element kernels reach OpenCV, the compiled pixel kernels and the texture
caches only through it (:class:`lfw.render.protocol.Backend` says what one
offers). A second backend (a GPU one) is another class with these methods
and its own kernels; the element modules stay as they are.
"""
from __future__ import annotations

import cv2
import numpy as np

from lfw.render import pixel_kernels
from lfw.render.canvas_pass import canvas_pass
from lfw.textures import library


class CpuBackend:
    """NumPy arrays, OpenCV's resampling and filters, the compiled (or NumPy) pixel kernels."""

    xp = np  # the array module

    @staticmethod
    def resize(image: np.ndarray, width: int, height: int, *, area: bool = False,
               dst: np.ndarray | None = None) -> np.ndarray:
        """``image`` resampled to ``width`` x ``height`` px: bilinear, pixel centres
        aligned and edges repeated; ``area``: the area average (shrinking)."""
        interpolation = cv2.INTER_AREA if area else cv2.INTER_LINEAR
        return cv2.resize(image, (width, height), dst=dst, interpolation=interpolation)

    @staticmethod
    def warp(image: np.ndarray, matrix: np.ndarray, width: int, height: int, *, inverse: bool = False) -> np.ndarray:
        """``image`` under the 2 x 3 affine ``matrix`` (source -> output pixel indices;
        ``inverse``: output -> source) onto ``width`` x ``height`` px; bilinear, 0 outside."""
        flags = cv2.INTER_LINEAR | (cv2.WARP_INVERSE_MAP if inverse else 0)
        return cv2.warpAffine(image, matrix, (width, height), flags=flags, borderMode=cv2.BORDER_CONSTANT,
                              borderValue=0)

    @staticmethod
    def blur(image: np.ndarray, sigma: float) -> np.ndarray:
        """Gaussian blur of ``sigma`` px (the kernel sized from it)."""
        return cv2.GaussianBlur(image, (0, 0), sigma)

    @staticmethod
    def pad(image: np.ndarray, top: int, bottom: int, left: int, right: int) -> np.ndarray:
        """``image`` with that many px of 0 added on each side."""
        return cv2.copyMakeBorder(image, top, bottom, left, right, cv2.BORDER_CONSTANT, value=0)

    @staticmethod
    def convolve(image: np.ndarray, kernel: np.ndarray) -> np.ndarray:
        """``image`` correlated with ``kernel`` (centred), 0 outside."""
        return cv2.filter2D(image, -1, kernel, borderType=cv2.BORDER_CONSTANT)

    @staticmethod
    def add(a: np.ndarray, b: np.ndarray, dst: np.ndarray | None = None) -> np.ndarray:
        """``a + b`` (same shape and dtype), into ``dst`` when given."""
        return cv2.add(a, b, dst=dst)

    add_rgb = staticmethod(pixel_kernels.add_rgb)
    table_product_sum = staticmethod(pixel_kernels.table_product_sum)
    canvas_pass = staticmethod(canvas_pass)

    texture = staticmethod(library.load_texture)
    texture_mip = staticmethod(library.texture_mip)
    ghost_texture = staticmethod(library.ghost_texture)
    ghost_texture_mip = staticmethod(library.ghost_texture_mip)


#: The backend a canvas gets unless given another.
CPU = CpuBackend()
