"""Seed Fig. 7.3 from the generalized model: loops at four voltages."""

import pytest

from aseismic.dissertation.chapter_7_8 import figure_7_3
from aseismic.errors import InputError
from aseismic.report import draw, save_figures


@pytest.fixture(scope="module")
def result():
    return figure_7_3.run()


def test_peak_force_grows_about_linearly_with_voltage(result):
    peaks = list(result.data["peak_force_last_cycle"].values())
    assert peaks == sorted(peaks)
    steps = [b - a for a, b in zip(peaks, peaks[1:])]
    assert max(steps) < 1.15 * min(steps)  # the seed: "approximately linear for voltages between 0-2.25 V"
    assert 1000 < peaks[2] < 1600  # 1.5 V


def test_figure_has_the_three_panels(result, tmp_path):
    spec = result.figures["figure-7.3"]
    assert [panel.xlabel for panel in spec.panels] == ["time (s)", "displacement (cm)", "velocity (cm/s)"]
    assert all(len(panel.curves) == 4 for panel in spec.panels)
    figure = draw(spec)
    assert len(figure.axes) == 3
    (path,) = save_figures(result.figures, tmp_path)
    assert path.read_bytes()[:4] == b"\x89PNG"


def test_options_are_checked():
    with pytest.raises(InputError) as error:
        figure_7_3.run(figure_7_3.Options(parameters="table-7.9"))
    assert error.value.field == "preset"
