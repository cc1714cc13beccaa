"""The seed's parameter sets (section 7.3, Tables 7.2 and 9.1) in SI, registered as damper presets."""

import pytest

from aseismic.devices import DAMPER_MODELS, preset
from aseismic.dissertation.presets import DAMPER_SOURCES
from aseismic.errors import InputError

# (preset, field, value in SI) typed from the seed's text, converted by hand:
# N/cm -> x100 N/m, N·s/cm -> x100 N·s/m, cm^-2 -> x1e4 m^-2, cm -> x0.01 m
EXPECTED = {
    "bingham-1.5v": dict(f_f=670.0, c0=5000.0, f0=-95.0),
    "gamota-filisko-1.5v": dict(f_f=670.0, c0=5.0e5, c1=1.3e5, k1=5.0e6, k2=2.0e8, f0=-95.0),
    "bouc-wen-1.5v": dict(c0=5000.0, k0=2500.0, x0=0.038, alpha=88000.0, gamma=1.0e6, beta=1.0e6, A=120.0, n=2.0),
    "modified-bouc-wen-1.5v": dict(
        c0=5300.0, k0=1400.0, c1=93000.0, k1=540.0, x0=0.189, alpha=96300.0, gamma=2.0e6, beta=2.0e6, A=207.0, n=2.0
    ),
    "table-7.2": dict(
        c0a=2100.0, c0b=350.0, k0=4690.0, c1a=28300.0, c1b=295.0, k1=500.0, x0=0.143,
        alpha_a=14000.0, alpha_b=69500.0, gamma=3.63e6, beta=3.63e6, A=301.0, n=2.0, eta=190.0,
    ),
    "table-9.1": dict(
        c0a=800.0, c0b=600.0, k0=5000.0, c1a=29000.0, c1b=500.0, k1=1200.0, x0=0.143,
        alpha_a=10000.0, alpha_b=45000.0, gamma=3.63e6, beta=3.63e6, A=301.0, n=2.0, eta=190.0,
    ),
}


def test_every_preset_is_listed_and_sourced():
    assert set(DAMPER_MODELS.names()) == set(EXPECTED) == set(DAMPER_SOURCES)
    assert all(DAMPER_MODELS.source(name) == source for name, (_, source) in DAMPER_SOURCES.items())


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_preset_values_in_si(name):
    values = preset(name).to_dict()
    assert values.keys() == EXPECTED[name].keys()
    for field, expected in EXPECTED[name].items():
        assert values[field] == pytest.approx(expected, rel=1e-12), field


def test_accumulator_offsets_agree_with_f0():
    """Bouc-Wen's k0 x0 reproduces the Bingham offset f0 = -95 N (seed, after eq. 7.6)."""
    bw = preset("bouc-wen-1.5v")
    assert -bw.k0 * bw.x0 == pytest.approx(preset("bingham-1.5v").f0)


def test_names_are_forgiving_about_case_and_spaces():
    assert preset(" Table-7.2 ") == preset("table-7.2")


def test_unknown_preset_lists_names():
    with pytest.raises(InputError) as info:
        preset("table-7.3")
    assert info.value.field == "preset"
    assert "table-9.1" in str(info.value)
    with pytest.raises(InputError):
        preset(7.2)
