"""Markdown, LaTeX and CSV forms of a table: cells, escaping, exact CSV floats, durations."""

from __future__ import annotations

import csv
import io

from uavspec.report.table import (
    Seconds,
    Table,
    format_cell,
    format_duration,
    latex_escape,
    to_csv,
    to_latex,
    to_markdown,
)

TABLE = Table(
    key="s1_demo",
    title="Stage 1: 50% of runs & more_stuff",
    header=("Metric", "Slot 0", "Slot 1 (selected)"),
    rows=(
        ("learning_rate *", 0.000123456789, 1e-3),
        ("a|b", 'x, "quoted"', None),
        ("Compute time (min:s) †", Seconds(1030.456), Seconds(3725.0)),
        ("count", 50000, 7),
    ),
    notes=("† timing/resource field",),
)


def test_cell_formats() -> None:
    assert [format_cell(v) for v in (None, float("nan"), 0.000123456789, 50000, 7, True)] == [
        "–", "–", "0.00012346", "50,000", "7", "true",
    ]  # fmt: skip
    assert format_duration(1030.456) == "17:10"
    assert format_duration(3725.0) == "1:02:05"
    assert format_duration(59.999, decimals=2) == "1:00.00"
    assert format_duration(61.25, decimals=2) == "1:01.25"


def test_markdown_escapes_pipes_and_stars() -> None:
    text = to_markdown(TABLE)
    lines = text.splitlines()
    assert lines[0] == "**Stage 1: 50% of runs & more_stuff**"
    assert lines[2] == "| Metric | Slot 0 | Slot 1 (selected) |"
    assert lines[3] == "| --- | ---: | ---: |"
    assert lines[4] == "| learning_rate \\* | 0.00012346 | 0.001 |"
    assert lines[5] == '| a\\|b | x, "quoted" | – |'
    assert lines[6] == "| Compute time (min:s) † | 17:10 | 1:02:05 |"
    assert lines[-1] == "_† timing/resource field_"


def test_latex_escapes_specials() -> None:
    assert latex_escape(r"a_b & 50% $x$ #1 {y} ~^\ †") == (
        r"a\_b \& 50\% \$x\$ \#1 \{y\} \textasciitilde{}\textasciicircum{}\textbackslash{} "
        r"\textsuperscript{\dag}"
    )
    text = to_latex(TABLE)
    assert r"\caption{Stage 1: 50\% of runs \& more\_stuff}" in text
    assert r"\label{tab:s1\_demo}" in text
    assert r"\begin{tabular}{lrr}" in text
    assert r"learning\_rate * & 0.00012346 & 0.001 \\" in text
    assert r'a\textbar{}b & x, "quoted" & -- \\' in text
    assert latex_escape("a<b>c") == r"a\textless{}b\textgreater{}c"
    assert r"Compute time (min:s) \textsuperscript{\dag} & 17:10 & 1:02:05 \\" in text
    assert text.rstrip().endswith(r"\end{table}")


def test_csv_keeps_exact_floats_and_quotes() -> None:
    text = to_csv(TABLE)
    rows = list(csv.reader(io.StringIO(text)))
    assert rows == [
        ["Metric", "Slot 0", "Slot 1 (selected)"],
        ["learning_rate *", "0.000123456789", "0.001"],
        ["a|b", 'x, "quoted"', ""],
        ["Compute time (min:s) †", "17:10.46", "1:02:05.00"],
        ["count", "50000", "7"],
    ]
    assert float(rows[1][1]) == 0.000123456789
    assert text.splitlines()[2] == 'a|b,"x, ""quoted""",'
