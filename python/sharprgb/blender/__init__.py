"""sharprgb for Blender: apply prefiltered palettes and lamp colors in the sharprgb OCIO config.

Runs inside Blender (``bpy``, ``numpy``; nothing else of sharprgb): it reads the palette JSON
files ``sharprgb palette --format json`` writes and the config Blender was started with.  Built
into an extension zip by ``sharprgb blender package``; see docs/blender.md.  The modules that
need ``bpy`` load in :func:`register`, so the project's own test run can import the package.
"""

from __future__ import annotations

__all__ = ["register", "unregister"]


def register():
    """Register the operators, panels, ``scene.sharprgb`` and the file-load warning."""
    import bpy

    from . import operators, panels

    for cls in (*operators.CLASSES, *panels.CLASSES):
        bpy.utils.register_class(cls)
    bpy.types.Scene.sharprgb = bpy.props.PointerProperty(type=panels.SharpRGBSettings)
    bpy.app.handlers.load_post.append(operators.warn_on_load)


def unregister():
    """Undo :func:`register`."""
    import bpy

    from . import operators, panels

    if operators.warn_on_load in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(operators.warn_on_load)
    del bpy.types.Scene.sharprgb
    for cls in reversed((*operators.CLASSES, *panels.CLASSES)):
        bpy.utils.unregister_class(cls)
