"""pytest: these modules run inside Blender (``import bpy``); tests/ drives them there."""

collect_ignore_glob = ["*.py"]
