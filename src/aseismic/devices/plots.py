"""Hysteresis figures of damper responses, like the seed's Fig. 7.3 (force vs time, displacement,
velocity). Built on a bare ``matplotlib.figure.Figure`` with the Agg canvas: no pyplot, no GUI."""

from __future__ import annotations

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from aseismic.errors import InputError

__all__ = ["hysteresis_figure"]


def hysteresis_figure(*results, labels=None, title: str | None = None) -> Figure:
    """Figure with force-time, force-displacement and force-velocity panels of ``results``.

    Each result needs ``time`` (s), ``displacement`` (m), ``velocity`` (m/s) and ``force`` (N), as
    :class:`~aseismic.devices.prescribed.PrescribedResult` has; axes are drawn in s, cm, cm/s and N.
    ``labels``: one legend entry per result. Returns the Figure (save it with ``savefig``).
    """
    if not results:
        raise InputError("give at least one result to plot", field="results")
    if labels is not None and len(labels) != len(results):
        raise InputError(f"must have one label per result ({len(results)}), got {len(labels)}", field="labels")
    for i, result in enumerate(results):
        if not all(hasattr(result, name) for name in ("time", "displacement", "velocity", "force")):
            raise InputError(f"result {i} lacks time/displacement/velocity/force", field="results")
    figure = Figure(figsize=(7.0, 9.0), layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.subplots(3, 1)
    for i, result in enumerate(results):
        label = None if labels is None else str(labels[i])
        axes[0].plot(result.time, result.force, label=label)
        axes[1].plot(result.displacement * 100.0, result.force, label=label)
        axes[2].plot(result.velocity * 100.0, result.force, label=label)
    for ax, xlabel, name in zip(
        axes,
        ("time (s)", "displacement (cm)", "velocity (cm/s)"),
        ("a) force vs. time", "b) force vs. displacement", "c) force vs. velocity"),
    ):
        ax.set_xlabel(xlabel)
        ax.set_ylabel("force (N)")
        ax.set_title(name, loc="left", fontsize="medium")
        ax.grid(True, alpha=0.3)
    if labels is not None:
        axes[0].legend(loc="upper right", fontsize="small")
    if title:
        figure.suptitle(title)
    return figure
