"""The damper kernels' partial derivatives (``_kernels.linearization``, for the fit's forward
sensitivities) against central differences of ``derivatives`` and ``force``.

The points are away from the kinks of |v|, |z| and of the Gamota-Filisko slide threshold, where the
partials are those of one smooth piece; the relative step 1e-6 leaves a truncation error ~1e-12 and
a rounding error ~1e-10 of each entry's scale, so 1e-7 of the scale bounds the difference."""

import numpy as np
import pytest

from aseismic.devices import _kernels, preset

TOLERANCE = 1e-7
STEP = 1e-6
MOTION = (0.004, 0.12, 1.7)  # displacement (m), velocity (m/s), command (V)


def state(model, sliding_velocity_sign=1.0):
    """A state away from every kink: z at half its bound, y off the piston, u between 0 and the
    command; for Gamota-Filisko the spring at twice the yield force (the Coulomb element slides)."""
    x = MOTION[0]
    name = type(model).__name__
    if name == "GamotaFiliskoParameters":
        return np.array([x - 0.001, x - 2.0 * model.f_f / model.k2])
    z = 0.5 * model.z_max * sliding_velocity_sign if hasattr(model, "z_max") else 0.0
    return {"BinghamParameters": np.zeros(1), "BoucWenParameters": np.array([z]),
            "ModifiedBoucWenParameters": np.array([x - 0.002, z]),
            "GeneralizedParameters": np.array([x - 0.002, z, 0.8])}[name]


def rates_and_force(model, p, q):
    dq = np.zeros(q.size)
    _kernels.derivatives(model.kind, p, q, *MOTION, dq)
    return np.append(dq[: model.n_states], _kernels.force(model.kind, p, q, *MOTION))


def central_differences(model, p, q):
    """d(rates, force)/dq and d(rates, force)/dp, each column by a central difference."""
    def column(vector, k, f):
        h = STEP * max(abs(vector[k]), 1e-3)
        up, down = vector.copy(), vector.copy()
        up[k] += h
        down[k] -= h
        return (f(up) - f(down)) / (2 * h)

    by_q = np.zeros((model.n_states + 1, model.n_states))
    for k in range(model.n_states):
        by_q[:, k] = column(q, k, lambda v: rates_and_force(model, p, v))
    by_p = np.column_stack([column(p, k, lambda v: rates_and_force(model, v, q)) for k in range(p.size)])
    return by_q, by_p


@pytest.mark.parametrize("name", ["bingham-1.5v", "gamota-filisko-1.5v", "bouc-wen-1.5v", "modified-bouc-wen-1.5v",
                                  "table-7.2"])
def test_partials_match_central_differences(name):
    model = preset(name)
    p, q = model.to_array(), state(model)
    m = max(model.n_states, 1)
    jq, jp, gq, gp = np.zeros((m, m)), np.zeros((m, p.size)), np.zeros(m), np.zeros(p.size)
    _kernels.linearization(model.kind, p, q, 0, *MOTION, jq, jp, gq, gp)
    by_q, by_p = central_differences(model, p, q)
    n = model.n_states
    analytic_q = np.vstack([jq[:n, :n], gq[None, :n]])
    analytic_p = np.vstack([jp[:n], gp[None, :]])
    for analytic, numeric in ((analytic_q, by_q), (analytic_p, by_p)):
        if numeric.size == 0:  # Bingham has no state
            continue
        scale = np.maximum(np.abs(numeric).max(axis=1, keepdims=True), 1e-300)
        assert np.all(np.abs(analytic - numeric) <= TOLERANCE * scale), (analytic, numeric)


def test_the_offset_form_reads_the_state_at_its_offset():
    model = preset("table-7.2")
    p, q = model.to_array(), state(model)
    results = []
    for stored, offset in ((q, 0), (np.concatenate([np.full(3, 7.0), q]), 3)):
        out = np.zeros((3, 3)), np.zeros((3, p.size)), np.zeros(3), np.zeros(p.size)
        _kernels.linearization(model.kind, p, stored, offset, *MOTION, *out)
        results.append(out)
    for a, b in zip(*results):
        np.testing.assert_array_equal(a, b)
