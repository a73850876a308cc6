"""What a saved figure prints: its texts, their sizes at the print width, where they lie.

Test modules use ``record_figures(monkeypatch)``: from then on every figure the package saves
(``outputs.save_figure``, behind ``figure_saved``) is recorded as a ``Printed``: the file, the
figure, the width of the saved image in inches (pixels over dpi, so a tight bounding box
counts) and every non-empty text matplotlib drew into it (tick labels of 3-D axes included),
with its size and its box in the saved image's pixels.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import matplotlib.image
import matplotlib.text

import outputs


@dataclass
class Drawn:
    """One text as drawn: its size [pt], its string and its box (x0, y0, x1, y1) [pixels]."""

    size: float
    text: str
    box: tuple[float, float, float, float]


@dataclass
class Printed:
    """One saved figure: its file, the figure, the saved image's size and the drawn texts."""

    path: Path
    figure: object = None
    width_in: float = 0.0
    size_px: tuple[int, int] = (0, 0)  # (width, height) of the saved image
    texts: list[Drawn] = field(default_factory=list)

    def smallest(self, print_width_in: float) -> tuple[float, str]:
        """The smallest text's size [pt] when the image prints ``print_width_in`` wide, and it."""
        drawn = min(self.texts, key=lambda t: t.size)
        return drawn.size * print_width_in / self.width_in, drawn.text

    def outside(self, slack: float = 1.0) -> list[str]:
        """The texts whose box leaves the saved image by more than ``slack`` pixels."""
        w, h = self.size_px
        return [
            t.text
            for t in self.texts
            if min(t.box[:2]) < -slack or t.box[2] > w + slack or t.box[3] > h + slack
        ]

    def strings(self) -> list[str]:
        return [t.text for t in self.texts]


def overlapping(texts: list[Drawn], slack: float = 2.0) -> list[tuple[str, str]]:
    """The pairs of ``texts`` whose boxes overlap by more than ``slack`` pixels both ways."""
    out = []
    for i, a in enumerate(texts):
        for b in texts[i + 1 :]:
            dx = min(a.box[2], b.box[2]) - max(a.box[0], b.box[0])
            dy = min(a.box[3], b.box[3]) - max(a.box[1], b.box[1])
            if dx > slack and dy > slack:
                out.append((a.text, b.text))
    return out


def record_figures(monkeypatch) -> list[Printed]:
    """Record every figure saved from now on (until the test ends); returns the growing list."""
    saved: list[Printed] = []
    drawing: list[Printed] = []
    save, draw = outputs.save_figure, matplotlib.text.Text.draw

    def recording_draw(self, renderer):
        out = draw(self, renderer)
        if drawing and self.get_visible() and self.get_text().strip():
            box = tuple(self.get_window_extent(renderer).extents)
            drawn = Drawn(float(self.get_fontsize()), self.get_text(), box)
            if drawn not in drawing[-1].texts:  # a layout engine may draw a text twice
                drawing[-1].texts.append(drawn)
        return out

    def recording_save(fig, path, **kwargs):
        drawing.append(Printed(Path(path), fig))
        try:
            out = save(fig, path, **kwargs)
        finally:
            printed = drawing.pop()
        dpi = kwargs.get("dpi", fig.dpi)
        height, width = matplotlib.image.imread(str(out)).shape[:2]
        printed.width_in, printed.size_px = width / dpi, (width, height)
        saved.append(printed)
        return out

    monkeypatch.setattr(matplotlib.text.Text, "draw", recording_draw)
    monkeypatch.setattr(outputs, "save_figure", recording_save)
    return saved
