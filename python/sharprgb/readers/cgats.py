"""Read CGATS.17 text and its dialects: X-Rite/ColorPort exports, ArgyllCMS ``.ti3`` and ``.sp``.

A CGATS file is keyword lines, a ``BEGIN_DATA_FORMAT`` … ``END_DATA_FORMAT`` list of field names
and a ``BEGIN_DATA`` … ``END_DATA`` block with one set (sample) per line. Spectral fields are
spelled ``SPECTRAL_NM380``, ``SPECTRAL_NM_380``, ``SPECTRAL_380``, ``nm380`` or ``SPEC_380``
(Argyll, whose ``SPECTRAL_START_NM``/``SPECTRAL_END_NM``/``SPECTRAL_BANDS`` keywords give the
exact grid behind rounded names such as ``SPEC_383``), or come as ``SPECTRAL_NM``/``SPECTRAL_DEC``
pairs repeated along each row.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sharprgb.errors import InputError
from sharprgb.readers.common import NumberReader, Parsed, split_quoted, wavelength_of_label

__all__ = ["IDENTIFIERS", "parse_cgats"]

#: First-line identifiers → the dialect they announce.
IDENTIFIERS = {
    "CGATS.17": "CGATS.17",
    "CTI1": "ArgyllCMS .ti1 (CTI1)",
    "CTI2": "ArgyllCMS .ti2 (CTI2)",
    "CTI3": "ArgyllCMS .ti3 (CTI3)",
    "SPECT": "ArgyllCMS .sp (SPECT)",
}
_NAME_FIELDS = ("SAMPLE_NAME", "SAMPLENAME")
_ID_FIELDS = ("SAMPLE_ID", "SAMPLEID", "SAMPLE_LOC")
_PAIR_VALUES = {"SPECTRAL_DEC": False, "SPECTRAL_PCT": True}  # value field → is percent
_INTEGER = re.compile(r"\d{1,9}", re.ASCII)
_KEYWORD_LINE = re.compile(r"(\S+)\s*(.*)", re.DOTALL)
_NUMBERS = NumberReader("")


def _first_token(line: str) -> str:
    parts = line.split(None, 1)
    return parts[0] if parts else ""


def _keyword(line: str) -> tuple[str, str]:
    """Split a keyword line into name and value; the value loses quotes and any ``# comment``."""
    key, rest = _KEYWORD_LINE.fullmatch(line.strip()).groups()
    if rest.startswith('"'):
        end = rest.find('"', 1)
        return key, rest[1:end] if end > 0 else rest[1:]
    return key, rest.split("#", 1)[0].strip()


def _split(line: str, width: int, name_col: int | None) -> list[str] | None:
    """Split a data line into ``width`` fields: on tabs (names may hold spaces), else on
    whitespace with ``"quoted"`` fields; ``None`` when that does not give ``width``.

    A line with a tab between fields is split on tabs only, never re-split on spaces: a row
    with one value too many would otherwise let a name swallow a field and shift the spectrum.
    Space-separated, an unquoted name with spaces in field ``name_col`` is joined up again when
    the words that overflow are all non-numbers (``dark skin``), so a stray extra number is
    never swallowed.
    """
    if "\t" in line.strip():
        cells = line.split("\t")
        while len(cells) > max(width, 1) and not cells[-1].strip():
            cells.pop()  # trailing tabs, as i1Pro exports write them
        cells = [c.strip() for c in cells]
        cells = [c[1:-1] if len(c) >= 2 and c[0] == c[-1] == '"' else c for c in cells]
        return cells if len(cells) == width else None
    cells = split_quoted(line)
    extra = len(cells) - width
    if extra > 0 and name_col is not None and not any(
            _NUMBERS.is_number(c) for c in cells[name_col + 1: name_col + 1 + extra]):
        joined = " ".join(cells[name_col: name_col + 1 + extra])
        cells = [*cells[:name_col], joined, *cells[name_col + 1 + extra:]]
    return cells if len(cells) == width else None


def _format_fields(line: str) -> list[str]:
    if "\t" in line:  # tab-separated: keep empty names (Barbieri writes one) in place
        return [c.strip().strip('"') for c in line.rstrip().split("\t")]
    return split_quoted(line)


def _integer(path: str, keywords: dict, name: str) -> int | None:
    if name not in keywords:
        return None
    value, line = keywords[name][0]
    if not _INTEGER.fullmatch(value):
        raise InputError(path, f"{name} must be a whole number, not {value!r}", line=line,
                         field=name)
    return int(value)


def parse_cgats(lines: list[str], path: str) -> Parsed:
    """Parse the lines of a CGATS-family file into a :class:`Parsed` table.

    Raises
    ------
    InputError
        For a missing section, a truncated data block, a ``NUMBER_OF_FIELDS`` or
        ``NUMBER_OF_SETS`` that does not match, a set with the wrong number of fields, a
        non-number, or no spectral fields.
    """
    keywords: dict[str, list[tuple[str, int]]] = {}
    identifier = None
    fields: list[str] = []
    field_lines: list[int] = []
    format_line = 0
    data_line = 0
    k = 0
    while k < len(lines):
        text, lineno = lines[k].strip(), k + 1
        first = _first_token(text)
        k += 1
        if not text or text.startswith("#"):
            continue
        if first == "BEGIN_DATA_FORMAT":
            format_line = lineno
            while k < len(lines) and _first_token(lines[k]) != "END_DATA_FORMAT":
                if _first_token(lines[k]) == "BEGIN_DATA" or _first_token(lines[k]) == "END_DATA":
                    break
                if lines[k].strip():
                    listed = _format_fields(lines[k])
                    fields += listed
                    field_lines += [k + 1] * len(listed)
                k += 1
            if k >= len(lines) or _first_token(lines[k]) != "END_DATA_FORMAT":
                raise InputError(path, "BEGIN_DATA_FORMAT has no END_DATA_FORMAT",
                                 line=format_line, field="END_DATA_FORMAT")
            k += 1
        elif first == "BEGIN_DATA":
            data_line = lineno
            break
        elif first in ("END_DATA", "END_DATA_FORMAT"):
            raise InputError(path, f"{first} without a matching BEGIN", line=lineno, field=first)
        elif identifier is None and not keywords and not fields and len(text.split()) == 1:
            identifier = text
        else:
            key, value = _keyword(text)
            if key != "KEYWORD":
                keywords.setdefault(key, []).append((value, lineno))
    last = max(1, len(lines) - (lines[-1] == ""))  # a final line break starts no line
    if not data_line:
        raise InputError(path, "no BEGIN_DATA section", line=last, field="BEGIN_DATA")
    if not format_line or not fields:
        raise InputError(path, "BEGIN_DATA comes before any BEGIN_DATA_FORMAT field list",
                         line=data_line, field="BEGIN_DATA_FORMAT")
    end = next((j for j in range(k, len(lines)) if _first_token(lines[j]) == "END_DATA"), None)
    if end is None:
        raise InputError(path, f"truncated file: BEGIN_DATA (line {data_line}) has no END_DATA",
                         line=last, field="END_DATA")
    rows = [(j + 1, lines[j]) for j in range(k, end)
            if lines[j].strip() and not lines[j].lstrip().startswith("#")]
    dialect = IDENTIFIERS.get(identifier or "", None) or (
        f"CGATS (X-Rite/ColorPort style, identifier {identifier})" if identifier
        else "CGATS (X-Rite/ColorPort style, no identifier line)")
    notes: list[str] = []
    if any(_first_token(t) for t in lines[end + 1:]):
        notes.append(f"read the first table only; lines after END_DATA (line {end + 1}) ignored")

    declared = _integer(path, keywords, "NUMBER_OF_FIELDS")
    named = sum(1 for f in fields if f)
    if declared is not None and declared != len(fields):
        if declared != named:
            raise InputError(
                path, f"NUMBER_OF_FIELDS is {declared} but BEGIN_DATA_FORMAT (line {format_line})"
                f" lists {len(fields)} fields", line=keywords["NUMBER_OF_FIELDS"][0][1],
                field="NUMBER_OF_FIELDS")
        notes.append(f"BEGIN_DATA_FORMAT has {len(fields) - named} empty field name(s); "
                     "NUMBER_OF_FIELDS counts the named ones")
    sets = _integer(path, keywords, "NUMBER_OF_SETS")
    if sets is not None and sets != len(rows):
        line = keywords["NUMBER_OF_SETS"][0][1]
        why = "truncated: " if len(rows) < sets else ""
        only = "only " if len(rows) < sets else ""
        raise InputError(path, f"{why}NUMBER_OF_SETS is {sets} but {only}{len(rows)} sets lie "
                         f"between BEGIN_DATA (line {data_line}) and END_DATA (line {end + 1})",
                         line=line, field="NUMBER_OF_SETS")
    if not rows:
        raise InputError(path, "no data sets between BEGIN_DATA and END_DATA", line=data_line)

    table = []
    upper = [f.upper() for f in fields]
    name_col = next((upper.index(f) for f in _NAME_FIELDS if f in upper), None)
    for lineno, text in rows:
        cells = _split(text, len(fields), name_col)
        if cells is None:
            tabbed = "\t" in text.strip()
            found = len(text.strip().split("\t")) if tabbed else len(split_quoted(text))
            missing = fields[found] if found < len(fields) else "NUMBER_OF_FIELDS"
            hint = " (tab-separated)" if tabbed else " (quote names that contain spaces)"
            raise InputError(path, f"set has {found} fields, the format lists {len(fields)}"
                             + hint, line=lineno, field=missing)
        table.append(cells)
    sets_read = _Sets(path, fields, field_lines, [lineno for lineno, _ in rows], table, notes)
    parsed, spectral_columns = _spectra(sets_read, keywords, format_line)
    parsed.dialect = dialect
    if sets_read.number.comma_seen:
        parsed.notes.append("decimal comma read as decimal point")
    parsed.metadata = {
        "identifier": identifier,
        "keywords": {key: "; ".join(v for v, _ in values) for key, values in keywords.items()},
        "fields": {f: tuple(row[c] for row in table) for c, f in enumerate(fields)
                   if f and c not in spectral_columns},
    }
    return parsed


@dataclass
class _Sets:
    """The data block, split: ``table[i][c]`` is field ``c`` of the set on line ``lines[i]``."""

    path: str
    fields: list[str]
    field_lines: list[int]
    lines: list[int]
    table: list[list[str]]
    notes: list[str]
    number: NumberReader = field(init=False)
    upper: list[str] = field(init=False)

    def __post_init__(self) -> None:
        self.number = NumberReader(self.path)
        self.upper = [f.upper() for f in self.fields]

    def names(self) -> list[str]:
        """SAMPLE_NAME, else SAMPLE_ID; ID + name where names repeat; the file stem for one set."""
        name_col = next((self.upper.index(f) for f in _NAME_FIELDS if f in self.upper), None)
        id_col = next((self.upper.index(f) for f in _ID_FIELDS if f in self.upper), None)
        names = []
        for r, row in enumerate(self.table):
            name = row[name_col] if name_col is not None else ""
            name = name or (row[id_col] if id_col is not None else "")
            names.append(name or (Path(self.path).stem if len(self.table) == 1 else f"set {r + 1}"))
        if len(set(names)) < len(names) and name_col is not None and id_col is not None:
            self.notes.append(f"{self.fields[name_col]} repeats: names are "
                              f"{self.fields[id_col]} + {self.fields[name_col]}")
            names = [f"{row[id_col]} {name}".strip()
                     for row, name in zip(self.table, names, strict=True)]
        return names

    def column(self, c: int) -> list[float]:
        """Field ``c`` of every set, as numbers."""
        return [self.number(row[c], line, self.fields[c])
                for line, row in zip(self.lines, self.table, strict=True)]


def _keyword_grid(path: str, keywords: dict) -> np.ndarray | None:
    """The grid ``SPECTRAL_START_NM``/``SPECTRAL_END_NM``/``SPECTRAL_BANDS`` declare, if any."""
    if not all(k in keywords for k in ("SPECTRAL_START_NM", "SPECTRAL_END_NM", "SPECTRAL_BANDS")):
        return None
    number = NumberReader(path)
    start, end = (number(*keywords[k][0], k) for k in ("SPECTRAL_START_NM", "SPECTRAL_END_NM"))
    bands = _integer(path, keywords, "SPECTRAL_BANDS")
    if not (0 < start < end < 100_000) or not 2 <= bands <= 100_000:
        return None  # not a usable grid: the field names decide
    return np.linspace(start, end, bands)


def _spectra(sets: _Sets, keywords: dict, format_line: int) -> tuple[Parsed, set[int]]:
    """Find the spectral fields; return the spectra and the indices of the fields they use."""
    fields, upper, notes = sets.fields, sets.upper, sets.notes
    cols = [c for c, f in enumerate(fields) if upper[c] not in _NAME_FIELDS + _ID_FIELDS
            and wavelength_of_label(f, bare=False) is not None]
    pairs = [(c, c + 1) for c in range(len(fields) - 1)
             if upper[c] == "SPECTRAL_NM" and upper[c + 1] in _PAIR_VALUES]
    if not cols and pairs:
        return _pairs(sets, pairs), {c for pair in pairs for c in pair}
    if not cols:
        raise InputError(sets.path, "no spectral fields (expected names such as SPECTRAL_NM_380, "
                         "SPECTRAL_NM380, nm380 or SPEC_380, or SPECTRAL_NM/SPECTRAL_DEC pairs)",
                         line=format_line, field="BEGIN_DATA_FORMAT")
    wavelengths = np.array([wavelength_of_label(fields[c], bare=False) for c in cols])
    span = f"{fields[cols[0]]}…{fields[cols[-1]]}"
    grid = _keyword_grid(sets.path, keywords)
    if grid is not None:
        if grid.size == wavelengths.size and np.all(np.abs(grid - wavelengths) <= 0.51):
            if not np.array_equal(grid, wavelengths):
                notes.append(f"wavelengths from SPECTRAL_START_NM/END_NM/BANDS: {grid[0]:g}-"
                             f"{grid[-1]:g} nm, step {grid[1] - grid[0]:.4g} nm "
                             "(field names are rounded)")
            wavelengths = grid
        else:
            notes.append(f"SPECTRAL_START_NM/END_NM/BANDS ({grid[0]:g}-{grid[-1]:g} nm, "
                         f"{grid.size} bands) disagree with the fields {span}; "
                         "used the field names")
    values = np.array([sets.column(c) for c in cols]).T
    notes.insert(0, f"spectral fields {span} ({len(cols)} bands)")
    lines = sets.lines
    return Parsed(sets.path, "", sets.names(), lines, wavelengths, [fields[c] for c in cols],
                  [sets.field_lines[c] for c in cols], values,
                  lambda i, j: (lines[i], fields[cols[j]]), notes), set(cols)


def _pairs(sets: _Sets, pairs: list[tuple[int, int]]) -> Parsed:
    """Sets that carry their own wavelengths: ``SPECTRAL_NM 380 SPECTRAL_DEC 0.18 …``."""
    fields, lines = sets.fields, sets.lines
    nm = np.array([sets.column(c_nm) for c_nm, _ in pairs]).T
    moved = np.argwhere((nm != nm[0]) & ~(np.isnan(nm) & np.isnan(nm[0])))
    if moved.size:
        i, j = moved[0]
        raise InputError(sets.path, f"wavelength {nm[i, j]:g} nm in pair {j + 1} differs from "
                         f"{nm[0, j]:g} nm in the first set (line {lines[0]})",
                         line=lines[i], field=fields[pairs[j][0]])
    values = np.array([sets.column(c_value) for _, c_value in pairs]).T
    value_field = fields[pairs[0][1]]
    sets.notes.insert(0, f"{len(pairs)} SPECTRAL_NM/{value_field} pairs per set")
    return Parsed(sets.path, "", sets.names(), lines, nm[0], [fields[c] for c, _ in pairs],
                  [lines[0]] * len(pairs), values,
                  lambda i, j: (lines[i], fields[pairs[j][1]]), sets.notes,
                  percent=value_field.upper() == "SPECTRAL_PCT")
