"""Which 3×3 basis to render in: a path model of interreflections, a fit, and the guards.

The modules read in one direction:

* :mod:`~sharprgb.basis.paths` — materials on one spectral grid, and sampled interreflection
  paths (products of 1-4 reflectances under a light) with their exact spectral XYZ;
* :mod:`~sharprgb.basis.objective` — a candidate basis renders each path as the product of its
  prefiltered colors; the error is ΔE2000 against the spectral product;
* :mod:`~sharprgb.basis.constraints` — what makes a basis a usable rendering space;
* :mod:`~sharprgb.basis.sharpening` — Finlayson-Drew-Funt (1994) sensor-based sharpening;
* :mod:`~sharprgb.basis.candidates` — the standard spaces as bases;
* :mod:`~sharprgb.basis.fit` — the constrained fit (scipy SLSQP) and its JSON file;
* :mod:`~sharprgb.basis.guard` — held-out materials and the recommendation;
* :mod:`~sharprgb.basis.lamps` — the near-zero-channel lamp warning;
* :mod:`~sharprgb.basis.space` — a fit file as a :class:`~sharprgb.spaces.ColorSpace`;
* :mod:`~sharprgb.basis.study` — every basis scored in and out of sample, and the advice;
* :mod:`~sharprgb.basis.report`, :mod:`~sharprgb.basis.doc_figures` — tables, docs/spaces.md
  and the u′v′ picture;
* :mod:`~sharprgb.basis.ocio_config` — a copy of an OCIO config with the fitted basis added.

Nothing is imported here, so ``sharprgb.spaces`` can read a fit file without scipy.
"""
