"""Parameter dataclasses: validation, kernel layout, dictionaries, rest states."""

import dataclasses
import math

import numpy as np
import pytest

from aseismic.devices import (
    MODEL_CLASSES,
    BilinearParameters,
    BinghamParameters,
    BoucWenParameters,
    GamotaFiliskoParameters,
    GeneralizedParameters,
    ModifiedBoucWenParameters,
    _kernels,
    preset,
)
from aseismic.errors import InputError

GOOD = {
    BinghamParameters: dict(f_f=670.0, c0=5000.0, f0=-95.0),
    GamotaFiliskoParameters: dict(f_f=670.0, c0=5e3, c1=1.3e5, k1=5e6, k2=2e8, f0=-95.0),
    BoucWenParameters: dict(c0=5e3, k0=2.5e3, x0=0.038, alpha=8.8e4, gamma=1e6, beta=1e6, A=120.0, n=2.0),
    ModifiedBoucWenParameters: preset("modified-bouc-wen-1.5v").to_dict(),
    GeneralizedParameters: preset("table-7.2").to_dict(),
    BilinearParameters: dict(alpha=1.8e6, z_max=1.5e-3),
}


def test_kinds_match_kernel_ids_and_state_counts():
    assert [cls.kind for cls in MODEL_CLASSES] == list(range(6))
    assert [cls(**GOOD[cls]).n_states for cls in MODEL_CLASSES] == [0, 2, 1, 2, 3, 1]


@pytest.mark.parametrize("cls", MODEL_CLASSES)
def test_dict_round_trip_and_array_order(cls):
    model = cls(**GOOD[cls])
    assert cls.from_dict(model.to_dict()) == model
    array = model.to_array()
    assert array.dtype == np.float64
    assert list(array) == [getattr(model, f.name) for f in dataclasses.fields(cls)]


def test_array_layout_matches_kernel_force():
    """The kernel's force, fed to_array(), equals the equations written out by hand."""
    x, v = 0.004, -0.1
    b = BinghamParameters(**GOOD[BinghamParameters])
    assert _kernels.force(b.kind, b.to_array(), np.zeros(0), x, v, 0.0) == pytest.approx(-b.f_f + b.c0 * v + b.f0)
    bw = BoucWenParameters(**GOOD[BoucWenParameters])
    z = 0.003
    expected = bw.c0 * v + bw.k0 * (x - bw.x0) + bw.alpha * z
    assert _kernels.force(bw.kind, bw.to_array(), np.array([z]), x, v, 0.0) == pytest.approx(expected)
    g = GeneralizedParameters(**GOOD[GeneralizedParameters])
    y, z, u = 0.001, 0.002, 1.2
    alpha, c0, c1 = g.at_voltage(u)
    ydot = (alpha * z + c0 * v + g.k0 * (x - y)) / (c0 + c1)
    expected = c1 * ydot + g.k1 * (x - g.x0)
    assert _kernels.force(g.kind, g.to_array(), np.array([y, z, u]), x, v, 9.0) == pytest.approx(expected)


@pytest.mark.parametrize(
    "cls, field, value",
    [
        (BinghamParameters, "c0", -1.0),
        (BinghamParameters, "f_f", -10.0),
        (GamotaFiliskoParameters, "c1", -5.0),
        (GamotaFiliskoParameters, "c0", 0.0),
        (BoucWenParameters, "n", 0.5),
        (BoucWenParameters, "A", 0.0),
        (BoucWenParameters, "gamma", -1.0),
        (BoucWenParameters, "beta", -2e6),
        (ModifiedBoucWenParameters, "c0", -53.0),
        (ModifiedBoucWenParameters, "n", 0.99),
        (GeneralizedParameters, "c0b", -3.5),
        (GeneralizedParameters, "c1a", -283.0),
        (GeneralizedParameters, "eta", 0.0),
        (GeneralizedParameters, "n", 0.0),
        (GeneralizedParameters, "k1", math.nan),
        (GeneralizedParameters, "x0", math.inf),
        (BoucWenParameters, "alpha", "stiff"),
    ],
)
def test_bad_parameters_name_the_field(cls, field, value):
    with pytest.raises(InputError) as info:
        cls(**{**GOOD[cls], field: value})
    assert info.value.field == field


def test_from_dict_rejects_unknown_and_missing_keys():
    data = preset("table-7.2").to_dict()
    with pytest.raises(InputError) as info:
        GeneralizedParameters.from_dict({**data, "c2": 1.0})
    assert info.value.field == "c2"
    del data["eta"]
    with pytest.raises(InputError) as info:
        GeneralizedParameters.from_dict(data)
    assert info.value.field == "eta"
    with pytest.raises(InputError):
        BinghamParameters.from_dict([1, 2, 3])


def test_the_elastic_plastic_spring_follows_the_motion_until_it_yields():
    """The bilinear spring's rate (the reference path's): ż = ẋ inside ±z_max or unloading, 0 when
    loading beyond; its force α z; one exact clipped step in the kernels' advance."""
    spring = BilinearParameters(**GOOD[BilinearParameters])
    p, dq = spring.to_array(), np.zeros(1)
    for z, v, rate in ((0.0, 0.2, 0.2), (spring.z_max, 0.2, 0.0), (spring.z_max, -0.2, -0.2),
                       (-spring.z_max, -0.2, 0.0), (-spring.z_max, 0.2, 0.2)):
        _kernels.derivatives(spring.kind, p, np.array([z]), 0.0, v, 0.0, dq)
        assert dq[0] == rate, (z, v)
    assert _kernels.force(spring.kind, p, np.array([1e-3]), 0.5, 9.0, 0.0) == pytest.approx(spring.alpha * 1e-3)
    q = np.array([1e-3])
    _kernels.advance(spring.kind, p, q, 0.0, 0.0, 2e-3, 0.0, 0.0, 1e-3, np.zeros(5))
    assert q[0] == spring.z_max  # 1 mm + 2 mm, clipped at 1.5 mm


def test_models_are_frozen_and_values_are_floats():
    model = BoucWenParameters(**{**GOOD[BoucWenParameters], "n": 2})
    assert isinstance(model.n, float)
    with pytest.raises(dataclasses.FrozenInstanceError):
        model.c0 = 1.0


def test_initial_states_are_rest_states():
    for cls in MODEL_CLASSES:
        model = cls(**GOOD[cls])
        state = model.initial_state()
        assert state.shape == (model.n_states,) and not state.any()
    gf = GamotaFiliskoParameters(**GOOD[GamotaFiliskoParameters])
    np.testing.assert_array_equal(gf.initial_state(0.01), [0.01, 0.01])
    g = GeneralizedParameters(**GOOD[GeneralizedParameters])
    np.testing.assert_array_equal(g.initial_state(0.01, 2.0), [0.01, 0.0, 2.0])
    np.testing.assert_array_equal(g.initial_state(0.0, -0.3), [0.0, 0.0, 0.0])
    # at rest every state derivative vanishes
    dq = np.ones(3)
    _kernels.derivatives(g.kind, g.to_array(), g.initial_state(0.01, 2.0), 0.01, 0.0, 2.0, dq)
    np.testing.assert_allclose(dq, 0.0, atol=1e-12)


def test_with_offset_removed():
    model = preset("table-7.2")
    flat = model.with_offset_removed()
    assert flat.x0 == 0.0 and model.x0 == pytest.approx(0.143)
    assert dataclasses.replace(flat, x0=model.x0) == model


def test_z_max():
    bw = preset("bouc-wen-1.5v")
    assert bw.z_max == pytest.approx(math.sqrt(120 / 2e6))
