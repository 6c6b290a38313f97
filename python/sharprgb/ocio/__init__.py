"""The OpenColorIO side of sharprgb: the config generator, baked LUTs and image conversion.

* :mod:`~sharprgb.ocio.definitions` - the config's color spaces, displays, views and rules as data;
* :mod:`~sharprgb.ocio.adaptation` - the per-illuminant von Kries white balance;
* :mod:`~sharprgb.ocio.config` - :func:`build_config` and :func:`write_configs`;
* :mod:`~sharprgb.ocio.luts` - LUTs and CLFs for hosts without OCIO v2;
* :mod:`~sharprgb.ocio.convert` - converting images through the config.
"""
