"""Figures (matplotlib, Agg backend: nothing opens a window)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from aseismic.studies.result import FigureSpec  # noqa: E402


def draw(spec: FigureSpec):
    """The matplotlib Figure of a study's figure specification."""
    figure, axes = plt.subplots(len(spec.panels), 1, figsize=(8, 2.6 * len(spec.panels)), sharex=spec.share_x,
                                squeeze=False)
    for axis, panel in zip(axes[:, 0], spec.panels):
        for curve in panel.curves:
            axis.plot(curve.x, curve.y, curve.style, label=curve.label, linewidth=0.9)
        axis.set_ylabel(panel.ylabel)
        axis.set_xscale(panel.xscale)
        axis.set_yscale(panel.yscale)
        if panel.title:
            axis.set_title(panel.title, loc="left", fontsize="medium")
        if not spec.share_x or axis is axes[-1, 0]:
            axis.set_xlabel(panel.xlabel)
        axis.grid(True, alpha=0.3)
        axis.legend(loc="upper right", fontsize=8)
    if spec.window:
        axes[-1, 0].set_xlim(*spec.window)
    figure.suptitle(spec.title)
    figure.tight_layout()
    return figure


def save_figures(specs: dict[str, FigureSpec], directory: Path) -> list[Path]:
    """Draw each specification and write it as ``NAME.png`` in ``directory``; returns the paths."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, spec in specs.items():
        figure = draw(spec)
        path = directory / f"{name}.png"
        figure.savefig(path, dpi=120)
        plt.close(figure)
        paths.append(path)
    return paths
