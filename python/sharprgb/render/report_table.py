"""The results table: the paper's Table 1 layout, as Markdown (``table.md``) and HTML.

One row per lighting × method (× white balance), one column per rendering space, each cell
the ΔE94 50th / 98th percentile over all pixels, the paper's in brackets for its scene.  A
path-traced run has a noise floor (the reference against itself with other random numbers);
in each row the lowest 98th percentile is in bold, and so is every cell within the noise floor
of it (within 0.05, the printed precision, for the exact pyrender backend): those are ties.
"""

from __future__ import annotations

import html

import numpy as np

from sharprgb.render.validate import PAPER_TABLE1, PAPER_TABLE1_AVERAGE, ValidationResult

__all__ = ["label", "groups", "best_cells", "table_markdown", "table_html"]

_SPACE_LABELS = {"xyz": "XYZ", "srgb": "sRGB", "sharp": "Sharp", "acescg": "ACEScg",
                 "rec2020": "Rec.2020", "p3-d65": "P3-D65", "aces2065-1": "ACES2065-1"}

Group = tuple[str, str, str | None, str]


def label(space: str) -> str:
    """A space's short display name."""
    return _SPACE_LABELS.get(space, space)


def groups(result: ValidationResult) -> list[Group]:
    """Table rows in order: (lighting, method, dominant, adapt_in)."""
    ordered = list(dict.fromkeys((r.lighting, r.method, r.dominant, r.adapt_in)
                                 for r in result.rows))
    return sorted(ordered, key=lambda g: (
        [r.lighting for r in result.rows].index(g[0]), g[3] != "sharp"))


def _row(result: ValidationResult, group: Group, space: str):
    try:
        return result.row(group[0], group[1], group[2], space, group[3])
    except KeyError:
        return None


def best_cells(result: ValidationResult, group: Group) -> set[str]:
    """Spaces whose 98th percentile is lowest in the row, or within the noise floor of it."""
    rows = {s: _row(result, group, s) for s in result.spaces}
    values = {s: r.de94_p98 for s, r in rows.items() if r is not None}
    if not values:
        return set()
    # A deterministic backend has no noise: cells equal at the printed precision tie.
    floor = (result.noise_floor or {}).get("de94_p98", 0.05)
    lowest = min(values.values())
    return {s for s, v in values.items() if v <= lowest + floor}


def _cell(result: ValidationResult, group: Group, space: str, with_paper: bool,
          bold: tuple[str, str]) -> str:
    row = _row(result, group, space)
    if row is None:
        return "–"
    text = f"{row.de94_p50:.1f} / {row.de94_p98:.1f}"
    if space in best_cells(result, group) and len(result.spaces) > 1:
        text = f"{bold[0]}{text}{bold[1]}"
    paper = PAPER_TABLE1.get(group[:3], {}).get(space) if with_paper and group[3] == "sharp" \
        else None
    if paper is not None:
        text += f" ({paper[0]:.1f} / {paper[1]:.1f})"
    return text


def _average(result: ValidationResult, space: str) -> tuple[float, float]:
    rows = [r for r in result.rows if r.space == space and r.adapt_in == "sharp"]
    return (float(np.mean([r.de94_p50 for r in rows])), float(np.mean([r.de94_p98 for r in rows])))


def _average_cell(result: ValidationResult, space: str, with_paper: bool) -> str:
    p50, p98 = _average(result, space)
    text = f"{p50:.1f} / {p98:.1f}"
    if with_paper and space in PAPER_TABLE1_AVERAGE:
        paper = PAPER_TABLE1_AVERAGE[space]
        text += f" ({paper[0]:.1f} / {paper[1]:.1f})"
    return text


def _group_label(group: Group) -> tuple[str, str]:
    lighting, method, dominant, adapt = group
    text = "prefiltered, per-illuminant groups" if method == "groups" else method
    if dominant is not None and lighting == "both":
        text = f"{method}, {dominant} dominant"
    if adapt != "sharp":
        text += ", balanced in the space's own primaries"
    return lighting, text


def _transport(result: ValidationResult) -> str:
    settings = result.settings
    if result.backend == "mitsuba":
        depth = settings["max_depth"]
        what = "direct light only" if depth <= 2 else f"global illumination, max depth {depth}"
        return (f"path-traced in Mitsuba 3 ({what}; {settings['spp']['reference']} spp "
                f"reference, {settings['spp']['rgb']} spp RGB)")
    if result.backend == "cycles":
        return (f"rendered in Cycles (Blender {settings.get('blender', '?')}; "
                f"{settings.get('transport', '')}; {settings.get('spp')} spp), against the "
                f"{settings.get('reference', 'pyrender')} backend's spectral reference")
    return "direct light with shadows plus one mirror bounce"


def _noise_line(result: ValidationResult) -> list[str]:
    noise = result.noise_floor
    if not noise:
        return []
    what = ("the RGB renders against themselves" if result.backend == "cycles"
            else "the spectral reference against itself")
    return [
        f"Noise floor ({what}, independent seeds; worst "
        f"lighting): ΔE94 {noise['de94_p50']:.2f} / {noise['de94_p98']:.2f}, ΔE2000 "
        f"{noise['de2000_p50']:.2f} / {noise['de2000_p98']:.2f} (50 % / 98 %).  In each row "
        "the lowest 98th percentile is in bold, and so is every cell within that floor of "
        "it (a tie).",
        "",
    ]


def table_markdown(result: ValidationResult) -> str:
    """``table.md``: the paper's Table 1 layout, our ΔE94 (50 % / 98 %) beside the paper's."""
    with_paper = result.scene == "ward2002"
    spaces = list(result.spaces)
    header = "| lighting | method | " + " | ".join(label(s) for s in spaces) + " |"
    lines = [
        f"# ΔE*94 against the spectral reference — scene `{result.scene}`",
        "",
        f"{result.resolution[0]}×{result.resolution[1]} pixels, {_transport(result)}; "
        f"reference sampling: {result.spectral.get('sampling', '')}; "
        "each cell is the 50th / 98th percentile over all pixels"
        + (", the paper's Table 1 in brackets (path-traced, with interreflections)."
           if with_paper else "."),
        "",
        header,
        "|" + "---|" * (len(spaces) + 2),
    ]
    for group in groups(result):
        lighting, method = _group_label(group)
        cells = [_cell(result, group, s, with_paper, ("**", "**")) for s in spaces]
        lines.append(f"| {lighting} | {method} | " + " | ".join(cells) + " |")
    averages = [_average_cell(result, space, with_paper) for space in spaces]
    lines.append("| | average (Sharp-balanced rows) | " + " | ".join(averages) + " |")
    lines.append("")
    lines += _noise_line(result)
    exact = result.exactness
    if exact["applies"]:
        verdict = "below the" if exact["passed"] else "ABOVE the"
        lines += [
            f"Exactness (single illuminant or dominant-only light, not gold): worst ΔE94 = "
            f"{exact['worst_de94']:.1e}, {verdict} {exact['threshold_de94']:g} bound.",
            "",
        ]
    elif result.backend == "pyrender":
        lines += [f"Exactness: worst ΔE94 = {exact['worst_de94']:.1e} (coarse bands: not "
                  f"checked against the {exact['threshold_de94']:g} bound).", ""]
    if with_paper:
        lines += [
            "The paper's printed average row is used as printed (its XYZ and sRGB 50 % cells "
            "differ from the mean of its seven rows: 5.2 and 2.5).",
            "",
        ]
    lines += _gold_lines(result)
    return "\n".join(lines)


def _gold_lines(result: ValidationResult) -> list[str]:
    """Colored specular: the conductor's pixels with Schlick's curve and the tabulated one."""
    cases = [c for c in result.exactness["cases"] if "gold_fresnel_table" in c]
    if not cases:
        return []
    spaces = list(dict.fromkeys(c["space"] for c in cases))
    lightings = list(dict.fromkeys((c["lighting"], c["dominant"]) for c in cases))
    lines = [
        "Colored specular (issue 15): the conductor's pixels lit by the dominant lamp only, "
        "ΔE94 50 % / 98 %, with Schlick's curve on the prefiltered normal-incidence color → "
        "with the metal's spectral Fresnel curve prefiltered per angle (a 1D table over "
        "cos θ):",
        "",
        "| lighting | dominant | " + " | ".join(label(s) for s in spaces) + " |",
        "|" + "---|" * (len(spaces) + 2),
    ]
    for lighting, dominant in lightings:
        cells = []
        for space in spaces:
            case = next((c for c in cases if (c["lighting"], c["dominant"], c["space"])
                         == (lighting, dominant, space)), None)
            if case is None or not case["gold_lit_by_dominant"]["pixels"]:
                cells.append("–")
                continue
            before, after = case["gold_lit_by_dominant"], case["gold_fresnel_table"]
            cells.append(f"{before['de94_p50']:.2f} / {before['de94_p98']:.1f} → "
                         f"{after['de94_p50']:.2f} / {after['de94_p98']:.1f}")
        lines.append(f"| {lighting} | {dominant} | " + " | ".join(cells) + " |")
    lines.append("")
    return lines


def table_html(result: ValidationResult) -> str:
    """The same table as an HTML ``<table>``."""
    with_paper = result.scene == "ward2002"
    spaces = list(result.spaces)
    rows = ["<table><tr><th>lighting</th><th>method</th>"
            + "".join(f"<th>{label(s)}</th>" for s in spaces) + "</tr>"]
    for group in groups(result):
        lighting, method = _group_label(group)
        rows.append(f"<tr><td class='l'>{html.escape(lighting)}</td><td class='l'>"
                    f"{html.escape(method)}</td>"
                    + "".join(f"<td>{_cell(result, group, s, with_paper, ('<b>', '</b>'))}</td>"
                              for s in spaces)
                    + "</tr>")
    rows.append("<tr><td></td><td class='l'>average</td>"
                + "".join(f"<td>{_average_cell(result, s, with_paper)}</td>" for s in spaces)
                + "</tr></table>")
    noise = _noise_line(result)
    if noise:
        rows.append(f"<p>{html.escape(noise[0])}</p>")
    return "\n".join(rows)
