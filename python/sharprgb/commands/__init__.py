"""Sub-commands of the ``sharprgb`` command, one module each."""
