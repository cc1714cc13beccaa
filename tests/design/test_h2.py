"""The general H2/LQG design (eqs. 2.16–2.46) against slycot's h2syn, and its errors.

h2syn solves the same H2 problem on the augmented plant P by its own Riccati equations; the optimum is
unique, so our controller's closed-loop H2 norm must equal h2syn's. h2syn needs D22 = 0: where the
command reaches the measurements directly (Models 2 and 3), the loop-shifted plant with D22 = 0 has
the same optimal norm (u = (I + K0 D22)⁻¹ K0 y gives the same closed loop).
"""

import control as ct
import numpy as np
import pytest
from scipy.linalg import matrix_balance, solve_continuous_lyapunov

from aseismic.actuators import model_1, model_2
from aseismic.design import H2Problem, close_loop, h2_design, is_stable
from aseismic.dissertation.chapter_3.actuators import (
    seed_actuator,
    seed_mass_driver,
    seed_mass_driver_building,
    seed_tendon_building,
    seed_tendons,
)
from aseismic.errors import DesignError, InputError
from aseismic.excitation.kanai_tajimi import kanai_tajimi, kanai_tajimi_spectrum
from aseismic.units import INCH, LBF


def h2_norm(system: ct.StateSpace) -> float:
    """By the Lyapunov equation, on the balanced system (unbalanced, these plants lose 1e-4 of the norm)."""
    a, b, c = (np.asarray(m) for m in (system.A, system.B, system.C))
    assert np.abs(np.asarray(system.D)).max() == 0
    _, (scale, _) = matrix_balance(a, permute=False, separate=True)
    a, b, c = a * scale[None, :] / scale[:, None], b / scale[:, None], c * scale[None, :]
    x = solve_continuous_lyapunov(a, -b @ b.T)
    return float(np.sqrt(np.trace(c @ x @ c.T)))


def optimal_norm(design) -> float:
    """h2syn's optimal closed-loop norm on the design plant (D22 shifted out)."""
    p = design.plant
    n_u, n_y = len(design.problem.controls()), len(design.problem.measured())
    shifted = ct.ss(p.A, p.B, p.C, np.asarray(p.D).copy())
    d = np.asarray(shifted.D)
    d[-n_y:, -n_u:] = 0.0
    shifted = ct.ss(p.A, p.B, p.C, d)
    k0 = ct.h2syn(shifted, n_y, n_u)
    return h2_norm(shifted.lft(k0, n_u, n_y))


def achieved_norm(design) -> float:
    p = design.plant
    return h2_norm(p.lft(design.controller, len(design.problem.controls()), len(design.problem.measured())))


MASS_DRIVER_NOISE = {"f": (LBF / INCH) ** 2}


def _problems():
    tendon, actuator = seed_tendons().mechanism(seed_tendon_building()), seed_actuator()
    driver = seed_mass_driver().mechanism(seed_mass_driver_building())
    return {
        "tendon model 1, displacement": H2Problem(model_1(tendon, actuator), "u", "xg_dd", ["xp", "a1"], {"x1": 1.0},
                                                  control_weight=1e-8, relative_weight=5.0),
        "mass driver model 2, acceleration (feedthrough in z and y)": H2Problem(
            model_2(driver, actuator), "u", "xg_dd", ["x1", "xp", "a1", "a2", "f"], {"a1": 1.0}, control_weight=1.0,
            relative_weight=5.0, noise=MASS_DRIVER_NOISE),
        "measured ground acceleration (correlated noise)": H2Problem(
            model_1(tendon, actuator), "u", "xg_dd", ["xp", "a1"], {"a1": 1.0}, control_weight=0.3,
            relative_weight=5.0, measure_disturbance=True),
        "Kanai-Tajimi shaping, weighted combination": H2Problem(
            model_1(tendon, actuator), "u", "xg_dd", ["xp", "a1"], {"z": {"a1": 1.0, "u": 50.0}}, control_weight=0.3,
            disturbance_filter=kanai_tajimi(4 * 15.6, 0.6), relative_weight=3.0, noise={"a1": 2.0}),
        "frequency-dependent W": H2Problem(
            model_1(tendon, actuator), "u", "xg_dd", ["xp", "a1"], {"a1": 1.0}, control_weight=0.3,
            output_weighting=ct.ss([[-2 * np.pi * 10]], [[2 * np.pi * 10]], [[1.0]], [[0.0]], inputs=["a1"],
                                   outputs=["a1_low"]), relative_weight=5.0),
    }


@pytest.mark.parametrize("name", list(_problems()))
def test_design_attains_the_h2_optimum(name):
    design = h2_design(_problems()[name])
    assert achieved_norm(design) == pytest.approx(optimal_norm(design), rel=1e-8)


def test_filters_add_their_states_to_the_controller():
    problems = _problems()
    plain = h2_design(problems["tendon model 1, displacement"]).controller
    assert h2_design(problems["Kanai-Tajimi shaping, weighted combination"]).controller.nstates == plain.nstates + 2
    assert h2_design(problems["frequency-dependent W"]).controller.nstates == plain.nstates + 1


def test_measuring_the_ground_acceleration_lowers_the_optimal_norm():
    """Controller E of chapter 5: the measured disturbance is information; the optimum can only improve."""
    problem = _problems()["measured ground acceleration (correlated noise)"]
    unmeasured = H2Problem(**{**problem.__dict__, "measure_disturbance": False})
    assert achieved_norm(h2_design(problem)) < achieved_norm(h2_design(unmeasured))
    assert h2_design(problem).controller.input_labels == ["xp", "a1", "xg_dd"]


def test_controller_connects_by_name_and_stabilizes_the_plant():
    problem = _problems()["mass driver model 2, acceleration (feedthrough in z and y)"]
    design = h2_design(problem)
    assert design.controller.input_labels == ["x1", "xp", "a1", "a2", "f"]
    assert design.controller.output_labels == ["u"]
    assert is_stable(close_loop(problem.plant, design.controller))


def test_observer_fed_its_own_command_is_the_controller():
    """B̂ = [L, B − LD] (eq. 8.9) with the command fed back equals u = −K x̂ of eq. 2.40."""
    design = h2_design(_problems()["mass driver model 2, acceleration (feedthrough in z and y)"])
    observer = design.observer()
    n_y = len(design.problem.measured())
    a, b, c = np.asarray(observer.A), np.asarray(observer.B), np.asarray(observer.C)
    closed = ct.ss(a + b[:, n_y:] @ c, b[:, :n_y], c, np.zeros((1, n_y)))
    omega = np.array([3.0, 40.0, 300.0])
    np.testing.assert_allclose(closed.frequency_response(omega, squeeze=False).complex,
                               design.controller.frequency_response(omega, squeeze=False).complex, rtol=1e-8)


def test_kanai_tajimi_filter_gives_the_kanai_tajimi_spectrum():
    omega = np.array([0.0, 5.0, 15.6, 40.0])
    filter_ = kanai_tajimi(15.6, 0.6)
    shaped = np.abs(filter_.frequency_response(omega).complex) ** 2 * 2.0
    np.testing.assert_allclose(shaped, kanai_tajimi_spectrum(omega, 15.6, 0.6, s0=2.0), rtol=1e-10)
    assert filter_.input_labels == ["w"] and filter_.output_labels == ["xg_dd"]
    with pytest.raises(InputError) as error:
        kanai_tajimi(-1.0, 0.6)
    assert error.value.field == "omega_g"


def _toy(a, b_u, c):
    a = np.asarray(a, dtype=float)
    b = np.column_stack([np.ones(a.shape[0]), b_u])
    return ct.ss(a, b, c, np.zeros((np.shape(c)[0], 2)), inputs=["w", "u"], outputs=["y", "z"])


def test_unstabilizable_plant_names_the_mode():
    plant = _toy(np.diag([1.0, -1.0]), [0.0, 1.0], [[1.0, 1.0], [1.0, 1.0]])
    with pytest.raises(DesignError) as error:
        h2_design(H2Problem(plant, "u", "w", ["y"], {"z": 1.0}))
    assert error.value.field == "regulator" and "not stabilizable" in str(error.value) and "s = 1" in str(error.value)


def test_undetectable_plant_names_the_mode():
    plant = _toy(np.diag([1.0, -1.0]), [1.0, 1.0], [[0.0, 1.0], [1.0, 1.0]])
    with pytest.raises(DesignError) as error:
        h2_design(H2Problem(plant, "u", "w", ["y"], {"z": 1.0}))
    assert error.value.field == "estimator" and "not detectable" in str(error.value)


def test_riccati_failure_is_reported():
    """An undamped mode the regulated output does not see: no stabilizing Riccati solution."""
    plant = _toy([[0.0, 1.0], [-1.0, 0.0]], [0.0, 1.0], [[1.0, 0.0], [0.0, 0.0]])
    with pytest.raises(DesignError) as error:
        h2_design(H2Problem(plant, "u", "w", ["y"], {"z": 1.0}))
    assert error.value.field == "regulator" and "Riccati" in str(error.value)


@pytest.mark.parametrize("change, field", [
    (dict(regulated={"q9": 1.0}), "regulated.q9"),
    (dict(regulated={"z": {"a7": 1.0}}), "regulated.z"),
    (dict(regulated={}), "regulated"),
    (dict(measurements=["a1", "nope"]), "measurements"),
    (dict(control="v"), "control"),
    (dict(disturbance="ground"), "disturbance"),
    (dict(control_weight=0.0), "control_weight"),
    (dict(control_weight=-1.0), "control_weight"),
    (dict(control_weight=[[1.0, 2.0], [0.0, 1.0]]), "control_weight"),
    (dict(noise={"a1": 0.0}), "noise.a1"),
    (dict(noise={"q": 1.0}), "noise"),
    (dict(relative_weight=0.0), "relative_weight"),
    (dict(output_weighting=ct.ss([[1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["x1"])), "output_weighting"),
    (dict(disturbance_filter=ct.ss([[1.0]], [[1.0]], [[1.0]], [[0.0]])), "disturbance_filter"),
])
def test_bad_problems_are_named(change, field):
    base = dict(plant=model_1(seed_tendons().mechanism(seed_tendon_building()), seed_actuator()), control="u",
                disturbance="xg_dd", measurements=["xp", "a1"], regulated={"x1": 1.0}, control_weight=1.0)
    with pytest.raises(InputError) as error:
        h2_design(H2Problem(**(base | change)))
    assert error.value.field == field


def test_regulating_an_output_the_white_disturbance_reaches_is_refused():
    """Relative acceleration responds directly to white ẍg: its H2 norm would be infinite."""
    plant = model_1(seed_tendons().mechanism(seed_tendon_building()), seed_actuator())
    relative = ct.ss(plant.A, plant.B, np.vstack([plant.C, plant.C[5]]),
                     np.vstack([plant.D, [[1.0, 0.0]]]), inputs=plant.input_labels,
                     outputs=plant.output_labels + ["relative_a1"])
    with pytest.raises(InputError) as error:
        h2_design(H2Problem(relative, "u", "xg_dd", ["xp", "a1"], {"relative_a1": 1.0}))
    assert error.value.field == "regulated"
