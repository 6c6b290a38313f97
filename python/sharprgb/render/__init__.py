"""The validation renderer: one scene rendered spectrally and in RGB on the same float64 geometry.

``scene`` loads scene files, ``geometry`` turns pyrender's visibility buffer into exact surface
points with shadows and a mirror bounce (``raycast`` does the exact casts), ``shading`` shades
them spectrally and in RGB, ``validate`` compares, and ``report`` writes the images, figures
and tables.  ``sharprgb validate`` runs them all.
"""
