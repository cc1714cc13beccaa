"""Seed Figs. 2.1-2.3: quantization, aliasing and leakage, through the studies' run functions."""

import pytest

from aseismic.cli import main
from aseismic.dissertation.chapter_2 import figure_2_1, figure_2_2, figure_2_3
from aseismic.report import draw


def test_figure_2_1_quantization():
    result = figure_2_1.run()
    assert result.data["dynamic_range_db"] == pytest.approx({"8 bits": 48.2, "12 bits": 72.2, "16 bits": 96.3},
                                                            abs=0.1)
    assert result.data["rms_error"] == pytest.approx(result.data["rms_error_uniform_model"], rel=0.15)
    assert len(draw(result.figures["figure-2.1"]).axes) == 2


def test_figure_2_2_aliasing():
    result = figure_2_2.run()
    assert result.data["alias_of_high_hz"] == 1.0
    assert result.data["max_sample_difference"] < 1e-12 and result.data["max_spectrum_difference"] < 1e-12
    assert len(result.figures["figure-2.2"].panels[1].curves) == 2


def test_figure_2_3_leakage_drops_with_the_hanning_window():
    leaked = figure_2_3.run().data["leaked_energy_fraction"]
    assert leaked["Hanning"] < 0.01 * leaked["raw (rectangular)"]
    assert leaked["raw (rectangular)"] > 0.005


@pytest.mark.parametrize("target", ["figure-2.1", "figure-2.2", "figure-2.3"])
def test_figures_are_reproducible_and_take_no_record(target, tmp_path, capsys):
    main(["reproduce", target, "--out", str(tmp_path)])
    assert (tmp_path / target / f"{target}.png").is_file()
    record = tmp_path / "record.txt"
    record.write_text("0.1 0.2\n")
    with pytest.raises(SystemExit) as exit_:
        main(["reproduce", target, "--record", str(record), "--dt", "0.01", "--units", "g"])
    assert exit_.value.code == 2
    assert "record" in capsys.readouterr().err
