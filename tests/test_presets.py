"""Preset registries (aseismic.presets): names forgiving of case and spaces, unknown names listed in
the error, plugins loaded once from the ``aseismic.presets`` entry points, and the dissertation
registered through its entry point (pyproject.toml) or by being imported."""

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from aseismic import presets
from aseismic.errors import InputError, InputTypeError
from aseismic.presets import DAMPER_MODELS, RIGS, STRUCTURES, LazyFactory, PresetRegistry

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


@pytest.fixture
def registry():
    numbers = PresetRegistry("number")
    numbers.register("Two Point Five", lambda: 2.5, "a test")
    return numbers


def test_names_are_compared_without_case_or_spaces(registry):
    assert registry.names() == ("two-point-five",)
    assert registry.get(" two point FIVE ") == 2.5 and registry.source("Two-Point-Five") == "a test"
    assert "two point five" in registry and "three" not in registry and 3 not in registry


def test_an_unknown_name_lists_the_known_ones_and_names_the_field(registry):
    with pytest.raises(InputError) as error:
        registry.get("three", field="device.preset")
    assert error.value.field == "device.preset" and "two-point-five" in error.value.message
    with pytest.raises(InputTypeError) as error:
        registry.source(2.5, field="preset")
    assert error.value.field == "preset"


def test_a_name_is_registered_once(registry):
    registry.register("two point five", registry._factories["two-point-five"][0], "again")  # the same: no change
    with pytest.raises(InputError) as error:
        registry.register("two-point-five", lambda: 2.5, "another factory")
    assert error.value.field == "name"
    with pytest.raises(InputTypeError):
        registry.register("four", 4.0, "not a factory")


def test_a_lazy_factory_imports_on_call_and_compares_by_target():
    assert LazyFactory("math:hypot", (3.0, 4.0))() == 5.0
    assert LazyFactory("math:hypot", (1.0,)) != LazyFactory("math:hypot")
    assert LazyFactory("math:hypot", (1.0,)) == LazyFactory("math:hypot", (1.0,))


def test_plugins_are_loaded_once_on_the_first_lookup(monkeypatch):
    calls = []

    class Entry:
        value = "my_lab.presets:register"

        def load(self):
            return lambda: calls.append("registered")

    monkeypatch.setattr(presets, "_plugins_loaded", False)
    monkeypatch.setattr(presets.metadata, "entry_points",
                        lambda group: [Entry(), Entry()] if group == presets.ENTRY_POINT_GROUP else [])
    registry = PresetRegistry("thing")
    assert calls == []
    registry.names()
    registry.names()
    assert calls == ["registered"]  # two distributions declaring one function: one call


def test_the_dissertation_is_the_package_s_entry_point():
    declared = tomllib.loads(PYPROJECT.read_text())["project"]["entry-points"][presets.ENTRY_POINT_GROUP]
    assert declared == {"dissertation": "aseismic.dissertation.presets:register"}


def test_the_dissertation_s_presets_are_registered():
    assert {"table-7.2", "table-9.1", "bingham-1.5v"} <= set(DAMPER_MODELS.names())
    assert STRUCTURES.names() == ("three-story-mr-benchmark",)
    assert set(RIGS.names()) == {"notre-dame-bracing", "notre-dame-amd", "nceer-tendon", "notre-dame-damper"}
    assert DAMPER_MODELS.source("table-9.1").startswith("seed Table 9.1")


def test_registering_them_imports_nothing_heavy():
    probe = ("import sys, aseismic.dissertation.presets as p; p.register(); "
             "print(sorted(m for m in sys.modules if m.split('.')[0] in ('numba', 'scipy', 'control', 'matplotlib')))")
    loaded = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    assert loaded.strip() == "[]"
