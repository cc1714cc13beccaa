"""Fig. 7.3-style hysteresis figures."""

import io

import pytest
from matplotlib.figure import Figure

from aseismic.devices import hysteresis_figure, preset, simulate_prescribed, sinusoid
from aseismic.errors import InputError


def test_figure_has_three_panels_with_one_line_per_result():
    motion = sinusoid(2.5, 0.015, 0.8, 1000)
    results = [simulate_prescribed(preset("table-7.2"), motion.time, motion.displacement, u) for u in (0.0, 1.5)]
    figure = hysteresis_figure(*results, labels=["0 V", "1.5 V"], title="Table 7.2")
    assert isinstance(figure, Figure)
    assert len(figure.axes) == 3
    assert all(len(ax.lines) == 2 for ax in figure.axes)
    assert figure.axes[1].get_xlabel() == "displacement (cm)"
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    assert buffer.getvalue()[:4] == b"\x89PNG"


def test_bad_plot_input():
    with pytest.raises(InputError) as info:
        hysteresis_figure()
    assert info.value.field == "results"
    motion = sinusoid(2.5, 0.015, 0.4, 1000)
    result = simulate_prescribed(preset("bingham-1.5v"), motion.time, motion.displacement)
    with pytest.raises(InputError) as info:
        hysteresis_figure(result, labels=["a", "b"])
    assert info.value.field == "labels"
    with pytest.raises(InputError):
        hysteresis_figure(motion.time)
