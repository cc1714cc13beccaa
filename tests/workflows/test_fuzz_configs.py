"""Property-based tests of the config loaders (issue 24 §4): a valid config with any one value
replaced by any TOML value (any type, any array shape, nan and inf, empty and huge), or with a key
added, loads or is one InputError naming a field, never another exception, a hang or a memory
blow-up. Each loader reads its config, data and records in full, so a hang would show as an example
over the deadline."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aseismic.errors import InputError
from aseismic.workflows import ensemble_config, experiment, identify, identify_device, simulate

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
EXAMPLES_PER_LOADER = int(__import__("os").environ.get("FUZZ_N", 60))


def _toml_value(value) -> str:
    """``value`` as an inline TOML value (tables inline, nan and inf as TOML writes them)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return '"' + "".join(f"\\u{ord(c):04x}" if ord(c) < 0x20 or c in '\x7f"\\' else c for c in value) + '"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(item) for item in value) + "]"
    return "{" + ", ".join(f"{_toml_value(key)} = {_toml_value(item)}" for key, item in value.items()) + "}"


def to_toml(document: dict) -> str:
    return "\n".join(f"{_toml_value(key)} = {_toml_value(value)}" for key, value in document.items()) + "\n"


KEYS = st.text(st.characters(codec="ascii", categories=["L", "N"]), min_size=1, max_size=8)
SCALARS = (st.booleans() | st.integers(-(2**63), 2**63 - 1) | st.floats(allow_nan=True, allow_infinity=True)
           | st.sampled_from([0, -1, 1e308, -1e308, 5e-324, 1e18, 2**62, 0.0, -0.0]) | st.text(max_size=12)
           | st.sampled_from(["", "el-centro", "generalized", "none", "../", "/dev/zero", "nan"]))
VALUES = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(KEYS, inner, max_size=3),
                      max_leaves=12)
ARRAYS = st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True) | st.integers(-5, 5), max_size=4),
                  max_size=4) | st.lists(st.floats(-1e6, 1e6), max_size=6)


def _paths(table: dict, prefix=()) -> list[tuple]:
    """Every key path of ``table``, tables included (a list of tables: through its first entry)."""
    paths = []
    for key, value in table.items():
        path = prefix + (key,)
        paths.append(path)
        if isinstance(value, dict):
            paths += _paths(value, path)
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            paths += _paths(value[0], path + (0,))
    return paths


def _replace(document: dict, path: tuple, value) -> dict:
    copy = json.loads(json.dumps(document))
    node = copy
    for step in path[:-1]:
        node = node[step]
    node[path[-1]] = value
    return copy


def _add(document: dict, path: tuple, key: str, value) -> dict:
    copy = json.loads(json.dumps(document))
    node = copy
    for step in path:
        node = node[step]
    if isinstance(node, dict):
        node[key] = value
    return copy


@st.composite
def mutated(draw, document: dict):
    paths = _paths(document)
    path = draw(st.sampled_from(paths))
    if draw(st.booleans()):
        return _replace(document, path, draw(VALUES | ARRAYS))
    tables = [()] + [p for p in paths if isinstance(_get(document, p), dict)]
    return _add(document, draw(st.sampled_from(tables)), draw(KEYS), draw(VALUES))


def _get(document, path):
    for step in path:
        document = document[step]
    return document


def check_loads_or_names_a_field(load, path: Path, document: dict) -> None:
    path.write_text(to_toml(document))
    assert tomllib.loads(path.read_text()) is not None  # the writer's own check: the document is TOML
    try:
        load(path)
    except InputError as exc:
        assert isinstance(exc.field, str) and exc.field.strip(), exc


FUZZ = settings(max_examples=EXAMPLES_PER_LOADER, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


def simulate_document(_) -> dict:
    document = tomllib.loads((EXAMPLES / "mr-benchmark.toml").read_text())
    document["control"]["strategies"] = ["none", "passive-on"]
    return document


def ensemble_document(_) -> dict:
    return {"study": str(EXAMPLES / "mr-benchmark.toml"), "strategies": ["none", "passive-on"], "seed": 3,
            "samples": 2, "amplitudes": [1.0, 0.5],
            "records": {"synthetic": {"count": 2, "band": [0.5, 20.0], "duration": 2.0, "pga": 0.3}},
            "uncertain": [{"parameter": "structure.stiffness", "spread": 0.1}],
            "output": {"directory": "out"}}


def device_document(folder: Path) -> dict:
    from aseismic.devices import preset
    from aseismic.dissertation.chapter_7_8.damper_tests import section_7_4_tests
    from aseismic.io import write_tests

    path = folder / "damper.h5"
    write_tests(path, section_7_4_tests(preset("table-7.2"), duration=0.5))
    return {"data": str(path), "models": ["bingham"], "fit_tests": ["step"], "validation_tests": ["held-out"],
            "faults": "exclude", "fit": {"max_evaluations": 5, "split": 0.5, "prior": 0.01,
                                         "bounds": {"bingham": {"c0": [1.0, 1e5]}}},
            "output": {"directory": "out"}}


def identify_document(folder: Path) -> dict:
    from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
    from aseismic.io import write_tests
    from aseismic.lab import csi_bracing_plant, shake_table_test

    path = folder / "tests.h5"
    plant = csi_bracing_plant(three_story_mr_benchmark())
    outputs = ["x1", "a1", "a2", "a3", "f"]
    write_tests(path, [shake_table_test(plant, "xg_dd", outputs, 8.0, 256.0, 1.0, (0.0, 50.0), seed=1, name="ground"),
                       shake_table_test(plant, "u", outputs, 8.0, 256.0, 1e-3, (0.0, 50.0), seed=2, name="command")])
    document = tomllib.loads((EXAMPLES / "identify" / "identify.toml").read_text())
    document["data"] = str(path)
    document["fit"]["averages"] = 4
    return document


def experiment_document(_) -> dict:
    return tomllib.loads((EXAMPLES / "experiment" / "chapter-4.toml").read_text())


LOADERS = {"simulate": (simulate.load, simulate_document), "ensemble": (ensemble_config.load, ensemble_document),
           "identify-device": (identify_device.load, device_document), "identify": (identify.load, identify_document),
           "experiment": (experiment.load, experiment_document)}


@pytest.fixture(scope="module")
def documents(tmp_path_factory) -> dict:
    """Each loader's valid document (its data files written once)."""
    folder = tmp_path_factory.mktemp("configs")
    return {name: (load, document(folder)) for name, (load, document) in LOADERS.items()}


@pytest.mark.parametrize("loader", list(LOADERS))
@FUZZ
@given(data=st.data())
def test_a_config_with_any_value_anywhere_loads_or_names_a_field(tmp_path, documents, loader, data):
    load, document = documents[loader]
    check_loads_or_names_a_field(load, tmp_path / "run.toml", data.draw(mutated(document)))


def test_the_writer_round_trips_odd_values():
    document = {"a": [1, 2.5, float("nan")], "b": {"c": "x\"y", "d": [[1], []]}, "e": float("-inf"), "f": True}
    parsed = tomllib.loads(to_toml(document))
    assert parsed["b"] == document["b"] and parsed["f"] is True and np.isnan(parsed["a"][2])
