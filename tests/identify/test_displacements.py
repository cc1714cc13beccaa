"""Relative displacements from absolute accelerations: exact for a mechanical plant whose
acceleration rows are its velocity states' derivatives."""

import control as ct
import numpy as np
import pytest

from aseismic.dissertation.chapter_4.rig import notre_dame_bracing
from aseismic.errors import InputError
from aseismic.identify.displacements import relative_displacements


def test_the_rigs_floor_displacements_follow_from_its_accelerations():
    plant = notre_dame_bracing().plant(attached=True, table_locked=True)
    derived = relative_displacements(plant, {f"y{i}": (f"a{i}", 2.0) for i in (1, 2, 3)})
    s = 2j * np.pi * np.array([0.5, 5.7, 20.0, 60.0])
    for i in (1, 2, 3):
        truth = np.array([plant[f"x{i}", "u"](point) for point in s])
        found = np.array([derived[f"y{i}", "u"](point) for point in s])
        np.testing.assert_allclose(found, 2.0 * truth, rtol=1e-8)


def test_bad_requests_name_the_field():
    plant = ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["u"], outputs=["a1"])
    with pytest.raises(InputError) as error:
        relative_displacements(plant, {"x1": ("a9", 1.0)})
    assert error.value.field == "accelerations.x1"
    with pytest.raises(InputError) as error:
        relative_displacements(ct.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]]), {"x1": ("y[0]", 1.0)})
    assert error.value.field == "model"
    with pytest.raises(InputError) as error:
        relative_displacements(plant, {"x1": ("a1", -1.0)})
    assert error.value.field == "accelerations.x1.scale"
