"""The rich console every command prints through.

On a terminal it is rich's own (colour, the terminal's width). Without one (output redirected
to a file or a pipe) it is plain text as wide as each table needs, so no column is cut to fit
80 characters ("algorit...").
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rich.console import Console

PLAIN_WIDTH = 1_000
"""Width of the console without a terminal [characters]: wider than any table it prints
(tables take only the width they need; text is not wrapped below it)."""


def console(*, stderr: bool = False) -> Console:
    """A console for stdout (or stderr): the terminal's, or a plain, wide one without a
    terminal."""
    from rich.console import Console

    probe = Console(stderr=stderr)
    if probe.is_terminal:
        return probe
    return Console(stderr=stderr, width=PLAIN_WIDTH, color_system=None, emoji=False)
