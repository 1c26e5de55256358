"""Textures: built-in procedural ones under the add-on's names, or user images.

The names below load :mod:`lfw.textures.library` (and OpenCV) on first use, so
that ``lfw.textures.procedural`` imports alone.
"""
_LIBRARY = ("BUILTIN_TEXTURES", "TextureError", "is_builtin_texture", "load_texture", "texture_mip")


def __getattr__(name: str):
    if name not in _LIBRARY:
        raise AttributeError(f"module 'lfw.textures' has no attribute {name!r}")
    from lfw.textures import library
    return getattr(library, name)


__all__ = list(_LIBRARY)
