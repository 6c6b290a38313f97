"""Mitsuba 3 path tracing as a ``sharprgb validate`` backend (``--backend mitsuba``)."""
