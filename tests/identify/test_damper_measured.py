"""The measured test of the seed's prototype damper (shared/data/mr-damper/ranran_50.csv).

Acceptance: Table 7.2 predicts it with E_t ~ 0.23-0.24; fitted on the first 60 %, the generalized
model predicts the last 40 % with E_t <= 0.20. The fit must also hold on tests it has not seen: here
checked by windows of the record the fit did not use, by a fit on the other end of the record, by
parameters that stay off their bounds, and by runs at twice the measured velocity (~1.1 m/s).
"""

import numpy as np
import pytest

from aseismic.devices import GeneralizedParameters, preset, simulate_prescribed
from aseismic.identify import DamperTest, damper_norms, default_bounds, fit_damper, predict
from aseismic.io import read_damper_csv
from aseismic.lab.damper_tests import scaled_motion

WINDOWS = [(0.0, 0.2), (0.2, 0.4), (0.4, 0.6), (0.6, 0.8), (0.8, 1.0), (0.0, 1.0)]


@pytest.fixture(scope="module")
def measured(ranran_csv):
    return DamperTest.from_record(read_damper_csv(ranran_csv))


@pytest.fixture(scope="module")
def first_60(measured):
    return fit_damper([measured.part(0.0, 0.6)], GeneralizedParameters)


def window_errors(model, measured):
    return {w: damper_norms(model, measured.part(*w)).E_t for w in WINDOWS}


def test_table_7_2_on_the_measured_test(measured):
    assert 0.23 <= damper_norms(preset("table-7.2"), measured).E_t <= 0.24


def test_fit_on_the_first_60_percent_predicts_the_rest(measured, first_60):
    """Measured: 0.182 on the last 40 % (Table 7.2: 0.241)."""
    rest = measured.part(0.6, 1.0)
    predicted = damper_norms(first_60.model, rest)
    print(f"fit {first_60.seconds:.1f} s, {first_60.evaluations} runs; last 40 %: E_t {predicted.E_t:.4f}")
    assert predicted.E_t <= 0.20
    assert predicted.E_t < damper_norms(preset("table-7.2"), rest).E_t


def test_fit_beats_table_7_2_on_every_window(measured, first_60):
    """Fifths of the record (the last two unseen by the fit) and the whole: 0.176-0.185 against
    0.228-0.241 for Table 7.2."""
    fitted, table = window_errors(first_60.model, measured), window_errors(preset("table-7.2"), measured)
    print({w: (round(fitted[w], 4), round(table[w], 4)) for w in WINDOWS})
    for w in WINDOWS:
        assert fitted[w] < 0.9 * table[w], w


def regimes(test):
    """Sample masks for conditions other tests may dwell in: low or high command, a command held
    (within 0.2 V for 30 ms, as at constant voltage), slow or fast piston, large stroke."""
    command = test.command
    held_for = int(round(0.03 / np.mean(np.diff(test.time))))
    window = np.lib.stride_tricks.sliding_window_view(command, held_for)
    held = np.zeros(command.size, bool)
    held[held_for - 1 :] = np.ptp(window, axis=1) < 0.2
    speed = np.abs(test.velocity)
    stroke = np.abs(test.displacement - test.displacement.mean())
    return {"u < 0.5 V": command < 0.5, "u > 1.5 V": command > 1.5, "held u > 1.5 V": held & (command > 1.5),
            "held u < 0.3 V": held & (command < 0.3), "|v| < 5 cm/s": speed < 0.05, "|v| > 20 cm/s": speed > 0.2,
            "|x - mean| > 3 mm": stroke > 0.003}


def test_fit_beats_table_7_2_in_every_regime_of_the_record(measured, first_60):
    """rms error / sigma_f on the samples of each regime (fit vs Table 7.2), e.g. held command
    above 1.5 V 0.25 vs 0.34, slow piston 0.17 vs 0.23, large stroke 0.23 vs 0.29."""
    sigma = np.std(measured.force)
    fitted, table = predict(first_60.model, measured), predict(preset("table-7.2"), measured)
    for name, mask in regimes(measured).items():
        assert mask.sum() > 1000, name
        error = {k: np.sqrt(np.mean((f[mask] - measured.force[mask]) ** 2)) / sigma
                 for k, f in (("fit", fitted), ("table", table))}
        print(name, {k: round(v, 4) for k, v in error.items()})
        assert error["fit"] < error["table"], name


def test_fit_on_the_last_60_percent_predicts_the_first_40(measured):
    fit = fit_damper([measured.part(0.4, 1.0)], GeneralizedParameters)
    first = measured.part(0.0, 0.4)
    assert damper_norms(fit.model, first).E_t < 0.9 * damper_norms(preset("table-7.2"), first).E_t
    assert damper_norms(fit.model, first).E_t <= 0.20


def test_fitted_parameters_stay_off_their_bounds(first_60):
    """Without the prior, k0, c1b and beta go to their bounds (the record does not determine
    them); the default mild prior holds them near Table 7.2."""
    bounds = default_bounds(first_60.start)
    fitted = first_60.model.to_dict()
    for name, value in fitted.items():
        if name in ("A", "n"):
            continue
        low, high = bounds[name]
        assert low + 1e-3 * (high - low) < value < high - 1e-3 * (high - low), name
        assert 0.1 < value / first_60.start.to_dict()[name] < 10, name


@pytest.mark.parametrize("speed, amplitude", [(2.0, 1.0), (1.0, 2.0)])
def test_fitted_model_integrates_stably_at_twice_the_measured_velocity(measured, first_60, speed, amplitude):
    """The first quarter of the record played twice as fast or twice as large: peak |v| ~ 1.1 m/s.
    The automatic step converges (halving it changes the force by < 1e-4 of its spread)."""
    part = measured.part(0.0, 0.25)
    motion = scaled_motion(part.time, part.displacement, part.velocity, speed, amplitude)
    assert np.max(np.abs(motion.velocity)) > 1.0
    for model in (first_60.model, preset("table-7.2")):
        run = simulate_prescribed(model, motion.time, motion.displacement, part.command, velocity=motion.velocity)
        finer = simulate_prescribed(model, motion.time, motion.displacement, part.command,
                                    velocity=motion.velocity, step=run.step / 2)
        assert np.all(np.isfinite(run.force)) and np.max(np.abs(run.force)) < 1e4
        assert np.sqrt(np.mean((run.force - finer.force) ** 2)) < 1e-4 * np.std(finer.force)
