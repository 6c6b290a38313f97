"""Cycles (Blender, headless) as a validation backend, colors set by the sharprgb add-on."""
