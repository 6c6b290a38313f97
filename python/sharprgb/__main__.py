"""Run the ``sharprgb`` command as ``python -m sharprgb``."""

from sharprgb.cli import main

raise SystemExit(main())
