"""The table model every report table is built as, and its Markdown, LaTeX and CSV forms.

A cell holds the raw value (``str``, ``int``, ``float``, :class:`Seconds` or ``None``); the
formats decide how it reads: Markdown and LaTeX show 5 significant digits and ``min:s`` for
durations, CSV keeps every float's full ``repr`` so the numbers can be reused exactly.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass

MISSING = "–"
"""What an absent value (None, NaN) reads as."""

TIMING_MARK = "†"
TIMING_NOTE = f"{TIMING_MARK} timing/resource field: differs between identical runs."


class Seconds(float):
    """A duration in seconds, shown as ``min:s`` (``h:mm:ss`` past an hour)."""


Cell = str | int | float | None


@dataclass(frozen=True)
class Table:
    """One table: ``key`` names its files (``tables/<key>.md|tex|csv``), ``title`` is its
    caption, ``header`` its column names and ``rows`` its cells (same length as the header)."""

    key: str
    title: str
    header: tuple[str, ...]
    rows: tuple[tuple[Cell, ...], ...]
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for i, row in enumerate(self.rows):
            if len(row) != len(self.header):
                raise ValueError(
                    f"row {i} of table {self.key!r} must have {len(self.header)} cells, "
                    f"but got {len(row)}"
                )

    def cell(self, row_label: str, column: str) -> Cell:
        """The cell in the row whose first cell is ``row_label`` and the column ``column``."""
        col = self.header.index(column)
        for row in self.rows:
            if row[0] == row_label:
                return row[col]
        raise KeyError(f"table {self.key!r} has no row {row_label!r}")


def format_duration(seconds: float, decimals: int = 0) -> str:
    """``1030.4`` -> ``"17:10"``; ``3725`` -> ``"1:02:05"``; with ``decimals`` the seconds keep
    that many decimals (``"17:10.40"``)."""
    width = 2 if decimals == 0 else 3 + decimals
    total = round(seconds, decimals)
    hours, rest = divmod(total, 3600.0)
    minutes, secs = divmod(rest, 60.0)
    sec = f"{secs:0{width}.{decimals}f}"
    if hours:
        return f"{int(hours)}:{int(minutes):02d}:{sec}"
    return f"{int(minutes)}:{sec}"


def format_cell(value: Cell) -> str:
    """How a cell reads in Markdown and LaTeX."""
    if value is None:
        return MISSING
    if isinstance(value, Seconds):
        return format_duration(value) if math.isfinite(value) else MISSING
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return f"{value:,}" if abs(value) >= 10_000 else str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return MISSING if math.isnan(value) else str(value)
        return f"{value:.5g}"
    return str(value)


def csv_cell(value: Cell) -> str:
    """How a cell reads in CSV: exact floats, durations as ``min:s.ss``, empty when absent."""
    if value is None:
        return ""
    if isinstance(value, Seconds):
        return format_duration(value, decimals=2)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _md_escape(text: str) -> str:
    for ch in ("\\", "|", "*", "`"):
        text = text.replace(ch, f"\\{ch}")
    return text.replace("\n", " ")


def to_markdown(table: Table) -> str:
    """A GitHub-flavoured Markdown table under a bold caption, notes below it."""
    lines = [f"**{_md_escape(table.title)}**", ""]
    lines.append("| " + " | ".join(_md_escape(h) for h in table.header) + " |")
    align = ["---"] + ["---:"] * (len(table.header) - 1)
    lines.append("| " + " | ".join(align) + " |")
    for row in table.rows:
        lines.append("| " + " | ".join(_md_escape(format_cell(c)) for c in row) + " |")
    lines += [""] + [f"_{_md_escape(note)}_  " for note in table.notes]
    return "\n".join(lines).rstrip() + "\n"


_LATEX_SPECIAL = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "|": r"\textbar{}",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
    TIMING_MARK: r"\textsuperscript{\dag}",
    MISSING: "--",
}


def latex_escape(text: str) -> str:
    """Escape LaTeX's special characters (``\\ & % $ # _ { } ~ ^ | < >``) and the report marks."""
    return "".join(_LATEX_SPECIAL.get(ch, ch) for ch in text)


def to_latex(table: Table) -> str:
    """A ``table`` float with a ``tabular`` (booktabs rules) and the notes as a footnote line."""
    spec = "l" + "r" * (len(table.header) - 1)
    lines = [
        r"\begin{table}[ht]",
        r"\centering",
        rf"\caption{{{latex_escape(table.title)}}}",
        rf"\label{{tab:{latex_escape(table.key)}}}",
        rf"\begin{{tabular}}{{{spec}}}",
        r"\toprule",
        " & ".join(latex_escape(h) for h in table.header) + r" \\",
        r"\midrule",
    ]
    for row in table.rows:
        lines.append(" & ".join(latex_escape(format_cell(c)) for c in row) + r" \\")
    lines.append(r"\bottomrule")
    lines.append(r"\end{tabular}")
    for note in table.notes:
        lines.append(rf"\par\footnotesize {latex_escape(note)}")
    lines.append(r"\end{table}")
    return "\n".join(lines) + "\n"


def to_csv(table: Table) -> str:
    """The header and rows as CSV (RFC 4180 quoting, ``\\n`` line ends); no caption or notes."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(table.header)
    for row in table.rows:
        writer.writerow([csv_cell(c) for c in row])
    return buffer.getvalue()
