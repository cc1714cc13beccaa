"""``import aseismic as asc``: the toolkit's public names, loaded lazily."""

import importlib
import subprocess
import sys

import pytest

import aseismic as asc

HEAVY = ("numba", "scipy", "control", "matplotlib")


def test_a_bare_import_loads_no_heavy_library():
    probe = ("import sys, aseismic; "
             f"print(sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r}))")
    loaded = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    assert loaded.strip() == "[]"


@pytest.mark.parametrize("name", asc.__all__)
def test_each_public_name_is_its_module_s_own(name):
    home = importlib.import_module(asc._HOME[name])
    assert name in getattr(home, "__all__", ()), f"{name} is not in {home.__name__}.__all__"
    assert getattr(asc, name) is getattr(home, name)


def test_the_readme_s_names_resolve():
    for name in ("simulate", "h2_design", "ShearBuilding", "DigitalController", "identify_linear", "el_centro"):
        assert callable(getattr(asc, name))


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no_such_name"):
        asc.no_such_name  # noqa: B018
