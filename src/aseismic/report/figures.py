"""Figures drawn on :class:`matplotlib.figure.Figure` directly: no pyplot, so the user's backend
(a notebook's, say) is never switched and nothing opens a window."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from aseismic.results import FigureSpec


def draw(spec: FigureSpec) -> Figure:
    """The matplotlib Figure of a study's figure specification."""
    figure = Figure(figsize=(8, 2.6 * len(spec.panels)))
    axes = figure.subplots(len(spec.panels), 1, sharex=spec.share_x, squeeze=False)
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
        path = directory / f"{name}.png"
        draw(spec).savefig(path, dpi=120)
        paths.append(path)
    return paths
