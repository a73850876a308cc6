"""Print sizes of the writeup's figures: each is drawn at the width it prints at.

The writeup's page is A4 with 2 cm margins, a text 17.0 cm wide. A figure drawn
``width(f)`` inches wide and included at ``f`` of the text width
(``\\includegraphics[width=f\\linewidth]``) prints at scale one, so every font prints at its size
in points: ``FONT`` for labels, ticks and titles, ``SMALL`` (8 pt) the least of any text.
``RC`` sets these sizes as matplotlib's defaults, for ``matplotlib.pyplot.rc_context(RC)``
around the creation and drawing of a figure.
"""

from __future__ import annotations

TEXT_WIDTH_IN = 17.0 / 2.54  # inches
FONT = 9.0  # points
SMALL = 8.0  # points, the least size of any text in print

RC = {
    "font.size": FONT,
    "axes.titlesize": FONT,
    "axes.labelsize": FONT,
    "xtick.labelsize": SMALL,
    "ytick.labelsize": SMALL,
    "legend.fontsize": SMALL,
    "legend.title_fontsize": SMALL,
    "figure.titlesize": FONT,
}


def width(fraction: float) -> float:
    """Width in inches of ``fraction`` of the writeup's text width (1.0: the full 17.0 cm)."""
    if not 0 < fraction <= 1:
        raise ValueError(f"fraction of the text width must lie in (0, 1], got {fraction!r}")
    return fraction * TEXT_WIDTH_IN
