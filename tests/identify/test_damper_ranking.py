"""Table 7.1: the four models of section 7.3 fitted to the 2.5 Hz, 1.5 cm sinusoid at 1.5 V.

Our data are simulated from the generalized model with Table 7.2 (+ 2 % noise); the seed's were
measured, and its parameters were chosen by hand ("the parameters chosen are ..."). What holds here,
and why the order of the three imperfect models differs from the seed's:

- the proposed (modified Bouc-Wen) model is best (seed: 0.035 against 0.15-0.20); here it is the
  generalized model at constant command, so it reaches the noise (0.020), twice below the next;
- Bingham comes last (seed: second). That is not an effect of our data: the Bingham model is a limit
  of both the Bouc-Wen model (A large, z_max small, alpha z_max = f_f, k0 x0 = -f0) and the
  Gamota-Filisko model (k1, k2 rigid), so their best fits cannot be worse than the best Bingham fit on
  any record. The seed's order (Bingham 0.154 ahead of Bouc-Wen 0.167 and Gamota-Filisko 0.196) is
  one of parameters chosen by hand, not of best fits;
- Gamota-Filisko comes second (seed: last). From the seed's fit (c0 corrected) the fit stops in a
  local minimum (0.086, k1 still stiff); from the same start with a 100 times softer k1 it reaches
  0.038: a soft Kelvin solid (k1 || c1) in series with the Bingham element gives the low-velocity
  roll-off, as the seed remarks ("a decrease in the damping, c1, can produce the nonlinear
  roll-off"), at the price of microsecond steps that the automatic step takes care of;
- the data do differ from the seed's: the seed's own 1.5 V fits score E_t ~ 0.4 on them (Table 7.2 at
  1.5 V gives about 30 % less force than the section 7.3 fits), so the magnitudes are not comparable.
"""

import dataclasses

import pytest

from aseismic.devices import (
    BinghamParameters,
    BoucWenParameters,
    GamotaFiliskoParameters,
    ModifiedBoucWenParameters,
    preset,
    sinusoid,
)
from aseismic.dissertation.chapter_7_8.dampers import GAMOTA_FILISKO_C0
from aseismic.identify import DamperTest, damper_norms, default_bounds, fit_damper, predict
from aseismic.identify.damper import default_start
from aseismic.identify.error_norms import error_norms
from aseismic.lab.damper_tests import damper_test

SEED_TABLE_7_1 = {BinghamParameters: 0.154, GamotaFiliskoParameters: 0.196, BoucWenParameters: 0.167,
                  ModifiedBoucWenParameters: 0.0351}
MODELS = tuple(SEED_TABLE_7_1)


@pytest.fixture(scope="module")
def sine():
    """Two cycles (as the seed's norms) of the Fig. 7.3 test at 1.5 V, from Table 7.2 with 2 % force
    noise."""
    motion = sinusoid(2.5, 0.015, 0.8, 2000.0)
    return DamperTest.from_record(damper_test(preset("table-7.2"), motion, 1.5, 0.02, 5, "sine-1.5V"))


@pytest.fixture(scope="module")
def best_fits(sine):
    """Plain least squares (no prior) from the seed's fits, within the default bounds; for
    Gamota-Filisko the better of two starts: the seed's fit with c0 corrected, and the same with a
    100 times softer k1."""
    fits = {cls: fit_damper([sine], cls, prior=0.0, max_evaluations=100) for cls in MODELS}
    start = default_start(GamotaFiliskoParameters)
    soft = fit_damper([sine], GamotaFiliskoParameters, start=dataclasses.replace(start, k1=start.k1 / 100),
                      bounds=default_bounds(start), prior=0.0, max_evaluations=100)
    print(f"Gamota-Filisko from the seed's fit: {fits[GamotaFiliskoParameters].norms['sine-1.5V'].E_t:.4f}, "
          f"with k1 / 100: {soft.norms['sine-1.5V'].E_t:.4f}")
    if soft.cost < fits[GamotaFiliskoParameters].cost:
        fits[GamotaFiliskoParameters] = soft
    return fits


def test_gamota_filisko_starts_from_a_consistent_c0(sine):
    """The printed c0 = 5000 N·s/cm gives forces ~40 times the measured ones; the start uses the
    Bingham fit's 50 N·s/cm and then scores like the seed's other 1.5 V fits."""
    printed = preset("gamota-filisko-1.5v")
    start = default_start(GamotaFiliskoParameters)
    assert start == dataclasses.replace(printed, c0=GAMOTA_FILISKO_C0)
    assert damper_norms(printed, sine).E_t > 10
    assert damper_norms(start, sine).E_t < 0.45


def test_seed_fits_do_not_describe_the_simulated_data(sine):
    """The data differ from the seed's measurement: its own 1.5 V fits are ~0.4 off."""
    for cls in MODELS:
        assert 0.3 < damper_norms(default_start(cls), sine).E_t < 0.5, cls.__name__


def test_four_models_rank_as_far_as_best_fits_allow(best_fits, sine):
    """Ours: proposed 0.020, Gamota-Filisko 0.038, Bouc-Wen 0.085, Bingham 0.100. Seed: 0.035,
    0.196, 0.167, 0.154. Deviation: the order of the three imperfect models is reversed (see the
    module docstring)."""
    e = {cls: fit.norms["sine-1.5V"].E_t for cls, fit in best_fits.items()}
    print({cls.__name__: (round(e[cls], 4), SEED_TABLE_7_1[cls], round(best_fits[cls].seconds, 1)) for cls in MODELS})
    proposed = e[ModifiedBoucWenParameters]
    assert proposed < 0.03  # the 2 % noise alone gives 0.020
    others = [e[cls] for cls in MODELS if cls is not ModifiedBoucWenParameters]
    assert 1.5 * proposed < min(others)  # the model error alone: Gamota-Filisko 0.032, proposed ~0
    assert 3 * proposed < min(e[BoucWenParameters], e[BinghamParameters])
    assert max(others) < 0.15
    assert e[GamotaFiliskoParameters] < e[BoucWenParameters] < e[BinghamParameters]


def test_bingham_is_a_limit_of_bouc_wen_and_gamota_filisko(best_fits, sine):
    """A Bouc-Wen model with a 0.1 mm z_max and a Gamota-Filisko model with rigid springs come
    within E_t 0.05 of the Bingham fit's force and score at least as well on the data."""
    bingham = best_fits[BinghamParameters].model
    reference = predict(bingham, sine)
    z_max, a = 1e-4, 100.0
    bouc_wen = BoucWenParameters(c0=bingham.c0, k0=1.0, x0=-bingham.f0, alpha=bingham.f_f / z_max,
                                 gamma=a / (2 * z_max**2), beta=a / (2 * z_max**2), A=a, n=2.0)
    gamota = GamotaFiliskoParameters(f_f=bingham.f_f, c0=bingham.c0, c1=1e5, k1=1e9, k2=1e9, f0=bingham.f0)
    for limit in (bouc_wen, gamota):
        force = predict(limit, sine)
        assert error_norms(sine.time, reference, force, sine.displacement, sine.velocity).E_t < 0.06
        assert damper_norms(limit, sine).E_t <= damper_norms(bingham, sine).E_t
