"""A smooth conductor whose reflectance is Schlick's curve on an RGB F0: the RGB "before".

What most RGB renderers do with a metal (Cycles' and OpenPBR's F0 without an edge tint, glTF's
metallic-roughness, the pyrender backend's ``schlick`` model): reflect like a mirror with
``F0 + (1 - F0)(1 - cos θ)^5`` per channel.  Mitsuba ships no BSDF that is exactly that (its
``principled`` is a microfacet lobe with a minimum roughness and a diffuse/dielectric mix), so
this one is written as a Mitsuba Python plugin: a delta reflection like Mitsuba's own
``conductor``, its weight Schlick's curve on the texture ``f0`` (a raw bitmap: values above 1
and below 0 pass, as the white-balanced colors need).
"""

from __future__ import annotations

__all__ = ["PLUGIN", "register_schlick_conductor"]

#: The plugin name the RGB scenes use.
PLUGIN = "sharprgb_schlick_conductor"

_REGISTERED: set[str] = set()


def register_schlick_conductor(mi) -> None:
    """Register :data:`PLUGIN` for Mitsuba's current variant (once per variant)."""
    variant = mi.variant()
    if variant in _REGISTERED:
        return
    import drjit as dr

    class SchlickConductor(mi.BSDF):
        """Delta reflection weighted by Schlick's curve on ``f0``."""

        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.f0 = props["f0"]
            flags = mi.BSDFFlags.DeltaReflection | mi.BSDFFlags.FrontSide
            self.m_components = [flags]
            self.m_flags = flags

        def sample(self, ctx, si, sample1, sample2, active=True):
            cos_i = mi.Frame3f.cos_theta(si.wi)
            active = active & (cos_i > 0) & ctx.is_enabled(mi.BSDFFlags.DeltaReflection)
            bs = dr.zeros(mi.BSDFSample3f)
            bs.wo = mi.reflect(si.wi)
            bs.pdf = 1.0
            bs.eta = 1.0
            bs.sampled_type = mi.UInt32(+mi.BSDFFlags.DeltaReflection)
            bs.sampled_component = 0
            f0 = self.f0.eval(si, active)
            value = f0 + (1.0 - f0) * dr.power(1.0 - cos_i, 5.0)
            return bs, dr.select(active, value, 0.0)

        def eval(self, ctx, si, wo, active=True):
            return 0.0  # a delta lobe: nothing for any given direction

        def pdf(self, ctx, si, wo, active=True):
            return 0.0

        def eval_pdf(self, ctx, si, wo, active=True):
            return 0.0, 0.0

        def traverse(self, callback):
            callback.put("f0", self.f0, mi.ParamFlags.NonDifferentiable)

        def to_string(self):
            return "SchlickConductor[]"

    mi.register_bsdf(PLUGIN, lambda props: SchlickConductor(props))
    _REGISTERED.add(variant)
