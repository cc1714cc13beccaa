"""Bad inputs to the installed command, one case per class of the error contract (issue 13).

Every case must end with exit 2 and exactly one line on stderr, ``aseismic: error: ...``, naming the
config key or the path as written, with no traceback and no output directory that looks complete.
Each case fails while loading or validating, before any long work. The cases run through the
command's entry point (``aseismic.cli.main``) in this process, each in its own directory and
environment: a process of its own costs ~2 s of CPU for its imports alone. One case per command
also runs as the installed command in a process of its own, and must print the same line.
"""

from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import scipy.io

from aseismic.io import write_tests
from aseismic.measured import TestRecord

COMMAND = Path(sys.executable).with_name("aseismic")

STRUCTURE = """[structure]
mass = [98.3, 98.3, 98.3]
stiffness = [[1.20e6, -6.84e5, 0.0], [-6.84e5, 1.37e6, -6.84e5], [0.0, -6.84e5, 6.84e5]]
damping = [[175.0, -50.0, 0.0], [-50.0, 100.0, -50.0], [0.0, -50.0, 50.0]]
"""
SIMULATE = STRUCTURE + """
[excitation]
record = "el-centro"
time_scale = 5.0
amplitude = 1.0

[device]
type = "mr-damper"
preset = "table-7.2"
floor = 1
v_max = 2.25

[control]
strategies = ["none", "passive-on"]
measurements = ["a1", "a2", "a3", "d1"]
weights = { a3 = 1.0 }
r = 1e-17
noise_ratio = 50.0
fs = 1000.0

[output]
directory = "out"
"""
IDENTIFY = """data = "tests.h5"
inputs = ["xg_dd", "u"]
outputs = ["x1", "a1", "a2", "a3", "f"]

[fit]
band = [0.5, 40.0]
poles = { xg_dd = 7, u = 7 }
zeros = { xg_dd = 6, u = 6 }
averages = 8
overlap = 0.5

[reduction]
order = 7
weights = { xg_dd = 1.0, u = 1.0 }

[csi]
force = "f"
poles = 6

[output]
directory = "out"
"""
DEVICE = """data = "damper.h5"
models = ["bingham"]
fit_tests = ["step"]
validation_tests = ["held-out"]

[fit]
max_evaluations = 5
prior = 0.01

[fit.bounds.bingham]
c0 = [100.0, 1e6]

[output]
directory = "out"
"""
LAB_IDENTIFY = IDENTIFY.replace('data = "tests.h5"\n', 'channels = "channels.toml"\n') + """
[[test]]
name = "ground"
file = "ground.csv"
fs = 256.0
excited = "xg_dd"
"""
LAB_CHANNELS = "".join(f'[[channel]]\nname = "{name}"\ncolumn = "{column}"\nunit = "{unit}"\nsensitivity = 0.5\n'
                       f'polarity = -1\n\n' for name, column, unit in
                       (("xg_dd", "TABLE", "g"), ("x1", "LVDT_1", "mm"), ("a1", "ACC1", "g"), ("f", "LOAD", "kN")))
LAB_CSV = "TIME,TABLE,LVDT_1,ACC1,LOAD\n" + "".join(f"{k / 256},{k % 3},{k % 5},{k % 7},{k % 2}\n" for k in range(64))
BOUC_WEN = ('preset = "table-7.2"\nfloor = 1\nv_max = 2.25\n',
            'floor = 1\nv_max = 2.25\n[device.parameters]\nmodel = "bouc-wen"\n'
            'alpha = 8.8e4\nc0 = 5.0e3\nk0 = 2.5e3\nx0 = 0.0\n'
            'gamma = 1e6\nbeta = 1e6\nA = 1e9\nn = 2.0\n')
GAMOTA_FILISKO = ('preset = "table-7.2"\nfloor = 1\nv_max = 2.25\n',
                  'floor = 1\nv_max = 2.25\n[device.parameters]\nmodel = "gamota-filisko"\n'
                  'f_f = 670.0\nc0 = 5000.0\nc1 = 1.0\n'
                  'k1 = 1e9\nk2 = 1e9\nf0 = 0.0\n')


def edit(text: str, *changes: tuple[str, str]) -> str:
    """``text`` with each (old, new) replaced once; an old string that is not there is a broken case."""
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


def case(command, config, *words, files=None, env=None, args=(), id):
    return pytest.param(command, config, words, files or {}, env or {}, args, id=id)


HDF5_BYTES = b"\x89HDF\r\n\x1a\n"


def damaged_hdf5(directory: Path) -> bytes:
    """A real test file with its superblock's addresses overwritten (damaged metadata)."""
    data = bytearray((directory / "damper.h5").read_bytes())
    data[8:64] = b"\xff" * 56
    return bytes(data)


def dataset_not_group(directory: Path) -> bytes:
    import h5py

    path = directory / "scratch-dataset.h5"
    with h5py.File(path, "w") as file:
        file.create_dataset("tests/step", data=np.arange(10.0))
    return path.read_bytes()


def _tests_dataset(directory: Path) -> bytes:
    import h5py

    path = directory / "scratch-tests.h5"
    with h5py.File(path, "w") as file:
        file.create_dataset("tests", data=np.arange(10.0))
    return path.read_bytes()


def hdf5_with(directory: Path, attrs=None, channels=None) -> bytes:
    import h5py

    path = directory / "scratch-attrs.h5"
    with h5py.File(path, "w") as file:
        group = file.create_group("tests/step")
        for key, value in (attrs or {"fs": 2000.0, "excited": "v"}).items():
            group.attrs[key] = value
        for key, value in (channels or {}).items():
            group.create_dataset(key, data=value)
    return path.read_bytes()


def truncated(name: str):
    def make(directory: Path) -> bytes:
        data = (directory / name).read_bytes()
        return data[: len(data) // 2]
    return make


def mat_with(content: dict):
    def make(directory: Path) -> bytes:
        path = directory / "scratch.mat"
        scipy.io.savemat(path, content)
        return path.read_bytes()
    return make


CSV_HEADER = "t,D,V,Y,F,A,fs,\n"
CSV_ROW = "0.0,0.1,0.2,1.0,10.0,0.0,2000,\n"
CSV_ROWS = CSV_ROW + "".join(f"{k / 2000},0.1,0.2,1.0,{10.0 + k},0.0,,\n" for k in range(1, 20))
DEVICE_CSV = DEVICE.replace('"damper.h5"', '"damper.csv"').replace('fit_tests = ["step"]\n'
                                                                   'validation_tests = ["held-out"]\n', "")
DEVICE_MAT = DEVICE.replace('"damper.h5"', '"damper.mat"')
IDENTIFY_MAT = IDENTIFY.replace('"tests.h5"', '"tests.mat"')

CASES = [
    # --- item 4: corrupt data files -------------------------------------------------------------
    case("identify", IDENTIFY, "data", "tests.h5", "empty", files={"tests.h5": b""}, id="hdf5-0-byte"),
    case("identify-device", DEVICE, "data", "damper.h5", files={"damper.h5": b"garbage" * 100}, id="hdf5-garbage"),
    case("identify-device", DEVICE, "data", "damper.h5", files={"damper.h5": HDF5_BYTES + b"\0" * 100},
         id="hdf5-signature-only"),
    case("identify-device", DEVICE, "data", "damper.h5", files={"damper.h5": damaged_hdf5}, id="hdf5-damaged-metadata"),
    case("identify", IDENTIFY, "data", "tests.h5", files={"tests.h5": truncated("tests.h5")}, id="hdf5-truncated"),
    case("identify-device", DEVICE, "tests.step", "group", files={"damper.h5": dataset_not_group},
         id="hdf5-test-is-a-dataset"),
    case("identify-device", DEVICE, "damper.h5", "/tests", files={"damper.h5": _tests_dataset},
         id="hdf5-tests-is-a-dataset"),
    case("identify-device", DEVICE, "tests.step.fs",
         files={"damper.h5": lambda d: hdf5_with(d, {"fs": "fast", "excited": "v"}, {"x": np.ones(5)})},
         id="hdf5-fs-is-text"),
    case("identify-device", DEVICE, "tests.step.fs",
         files={"damper.h5": lambda d: hdf5_with(d, {"fs": [1.0, 2.0], "excited": "v"}, {"x": np.ones(5)})},
         id="hdf5-fs-is-an-array"),
    case("identify-device", DEVICE, "tests.step", "excited",
         files={"damper.h5": lambda d: hdf5_with(d, {"fs": 2000.0}, {"x": np.ones(5)})}, id="hdf5-excited-missing"),
    case("identify-device", DEVICE, "tests.step.x",
         files={"damper.h5": lambda d: hdf5_with(d, None, {"x": np.ones((5, 2)), "v": np.ones(5)})},
         id="hdf5-channel-2d"),
    case("identify-device", DEVICE, "tests.step.x",
         files={"damper.h5": lambda d: hdf5_with(d, None, {"x": np.array([b"a", b"b"]), "v": np.ones(2)})},
         id="hdf5-channel-text"),
    case("identify-device", DEVICE, "damper.h5", "tests.step.", "at least 2",
         files={"damper.h5": lambda d: hdf5_with(d, None, {"x": np.array([1.0]), "v": np.array([1.0])})},
         id="hdf5-one-sample"),
    case("identify-device", DEVICE_MAT, "data", "damper.mat", "empty", files={"damper.mat": b""}, id="mat-0-byte"),
    case("identify", IDENTIFY_MAT, "data", "tests.mat", files={"tests.mat": b"MATLAB 5.0 MAT-file" + b"\x07" * 200},
         id="mat-garbage"),
    case("identify", IDENTIFY_MAT, "data", "tests.mat", files={"tests.mat": truncated("tests.mat")},
         id="mat-truncated"),
    case("identify", IDENTIFY_MAT, "data", "tests", files={"tests.mat": mat_with({"tests": 5.0})},
         id="mat-tests-not-a-struct"),
    case("identify-device", DEVICE_MAT, "tests.step", files={"damper.mat": mat_with({"tests": {"step": 5.0}})},
         id="mat-test-not-a-struct"),
    case("identify-device", DEVICE_CSV, "data", "damper.csv", "empty", files={"damper.csv": b""}, id="csv-0-byte"),
    case("identify-device", DEVICE_CSV, "data", "damper.csv", files={"damper.csv": CSV_HEADER + CSV_ROW},
         id="csv-one-row"),
    case("identify-device", DEVICE_CSV, "data", "damper.csv", files={"damper.csv": CSV_HEADER}, id="csv-header-only"),
    case("identify-device", DEVICE_CSV, "data", "damper.csv",
         files={"damper.csv": CSV_HEADER + CSV_ROWS.replace("10.0,0.0,2000", "ten,0.0,2000")}, id="csv-text-value"),
    case("identify-device", DEVICE_CSV, "data", "damper.csv",
         files={"damper.csv": CSV_HEADER + CSV_ROWS + "1.0,0.1\n"}, id="csv-ragged-row"),
    case("identify-device", DEVICE_CSV, "data", "damper.csv",
         files={"damper.csv": CSV_HEADER + CSV_ROWS.replace(",2000,", ",,")}, id="csv-no-fs"),
    case("identify-device", DEVICE_CSV, "data", "damper.csv",
         files={"damper.csv": b"t,D,V,Y,F,fs\n\xff\xfe\x00\x01\n"}, id="csv-binary"),
    case("identify-device", DEVICE_CSV, "data", "damper.csv",
         files={"damper.csv": CSV_HEADER.replace("F,", "G,") + CSV_ROWS}, id="csv-missing-column"),
    case("identify", IDENTIFY.replace('"tests.h5"', '"tests.txt"'), "data", files={"tests.txt": "1 2 3\n"},
         id="data-unknown-format"),
    case("identify", IDENTIFY.replace('"tests.h5"', '"missing.h5"'), "data", "missing.h5", id="data-missing"),
    case("identify", IDENTIFY.replace('"tests.h5"', '"."'), "data", id="data-is-a-directory"),
    # --- item 5: config values of the wrong shape -----------------------------------------------
    case("simulate", edit(SIMULATE, ("weights = { a3 = 1.0 }", "weights = 1.0")), "control.weights",
         id="sim-weights-scalar"),
    case("simulate", edit(SIMULATE, ("weights = { a3 = 1.0 }", "weights = { a3 = [1.0] }")), "control.weights.a3",
         id="sim-weights-nested"),
    case("simulate", edit(SIMULATE, ("weights = { a3 = 1.0 }", 'ideal_active_weights = "a3"')),
         "control.ideal_active_weights", id="sim-ideal-weights-text"),
    case("simulate", edit(SIMULATE, ('"a1", "a2", "a3", "d1"', '"a1", "a1"')), "control.measurements", "a1",
         id="sim-measurement-duplicated"),
    case("simulate", edit(SIMULATE, ('["a1", "a2", "a3", "d1"]', '[["a1"], "a2"]')), "control.measurements",
         id="sim-measurements-nested"),
    case("simulate", edit(SIMULATE, ('["a1", "a2", "a3", "d1"]', '"a1"')), "control.measurements", "list",
         id="sim-measurements-string"),
    case("simulate", edit(SIMULATE, ('["a1", "a2", "a3", "d1"]', '["a1", "zz"]')), "control.measurements", "zz",
         id="sim-measurement-unknown"),
    case("simulate", edit(SIMULATE, ('["none", "passive-on"]', '[["none"]]')), "control.strategies",
         id="sim-strategies-nested"),
    case("simulate", edit(SIMULATE, ('["none", "passive-on"]', '[]')), "control.strategies", id="sim-strategies-empty"),
    case("simulate", edit(SIMULATE, ('["none", "passive-on"]', '["none", "none"]')), "control.strategies",
         id="sim-strategies-duplicated"),
    case("simulate", edit(SIMULATE, ("mass = [98.3, 98.3, 98.3]", 'mass = "heavy"')), "structure.mass",
         id="sim-mass-text"),
    case("simulate", edit(SIMULATE, ("mass = [98.3, 98.3, 98.3]", "mass = [[[98.3]]]")), "structure.mass",
         id="sim-mass-nested"),
    case("simulate", "excitation = 5\n" + edit(SIMULATE, ("[excitation]\n", "[motion]\n")), "excitation",
         id="sim-table-is-scalar"),
    case("simulate", edit(SIMULATE, ('preset = "table-7.2"', "parameters = 1.0")), "device.parameters",
         id="sim-parameters-scalar"),
    case("simulate", "output = 3\n" + edit(SIMULATE, ("[output]\ndirectory = \"out\"\n", "")),
         "output", id="sim-output-scalar"),
    case("simulate", edit(SIMULATE, ('record = "el-centro"', 'record = "rec.txt"\ndt = 1e6\nunits = "g"')),
         "excitation", "4e+05 s", files={"rec.txt": "0.0 0.1 0.0\n"}, id="sim-record-dt-huge"),
    case("simulate", edit(SIMULATE, ('record = "el-centro"', 'record = "rec.txt"\ndt = 1e-300\nunits = "g"')),
         "excitation.dt", files={"rec.txt": "0.0 0.1 0.0\n"}, id="sim-record-dt-tiny"),
    case("simulate", edit(SIMULATE, ('record = "el-centro"', 'record = "rec.txt"\ndt = "0.02"\nunits = "g"')),
         "excitation.dt", files={"rec.txt": "0.0 0.1 0.0\n"}, id="sim-record-dt-text"),
    case("simulate", edit(SIMULATE, ('record = "el-centro"', 'record = "rec.txt"\ndt = 0.02\nunits = "furlong"')),
         "excitation.units", files={"rec.txt": "0.0 0.1 0.0\n"}, id="sim-record-units"),
    case("simulate", edit(SIMULATE, ('record = "el-centro"', 'record = "rec.txt"\ndt = 0.02\nunits = "g"')),
         "excitation.record", "short", files={"rec.txt": "0.1\n"}, id="sim-record-one-sample"),
    case("simulate", edit(SIMULATE, ('record = "el-centro"', 'record = "missing.txt"\ndt = 0.02\nunits = "g"')),
         "excitation.record", "missing.txt", id="sim-record-missing"),
    case("simulate", edit(SIMULATE, ("time_scale = 5.0", "time_scale = 1e-4")), "excitation",
         "ASEISMIC_MAX_STEPS", id="sim-time-scale-tiny"),
    case("identify", edit(IDENTIFY, ('inputs = ["xg_dd", "u"]', 'inputs = [["xg_dd"], "u"]')), "inputs",
         id="id-inputs-nested"),
    case("identify", edit(IDENTIFY, ('inputs = ["xg_dd", "u"]', 'inputs = ["u", "u"]')), "inputs",
         id="id-inputs-duplicated"),
    case("identify", edit(IDENTIFY, ('outputs = ["x1", "a1", "a2", "a3", "f"]', 'outputs = "a1"')), "outputs",
         id="id-outputs-string"),
    case("identify", edit(IDENTIFY, ("weights = { xg_dd = 1.0, u = 1.0 }", 'weights = "heavy"')),
         "reduction.weights", id="id-weights-text"),
    case("identify", edit(IDENTIFY, ("weights = { xg_dd = 1.0, u = 1.0 }", "weights = { xg_dd = [1.0], u = 1.0 }")),
         "reduction.weights.xg_dd", id="id-weights-nested"),
    case("identify", edit(IDENTIFY, ("poles = { xg_dd = 7, u = 7 }", "poles = [7, 7]")), "fit.poles",
         id="id-poles-list"),
    case("identify", edit(IDENTIFY, ("poles = { xg_dd = 7, u = 7 }", 'poles = { xg_dd = "7", u = 7 }')),
         "fit.poles.xg_dd", id="id-poles-text"),
    case("identify", edit(IDENTIFY, ("zeros = { xg_dd = 6, u = 6 }", "zeros = { xg_dd = 6.5, u = 6 }")),
         "fit.zeros.xg_dd", id="id-zeros-fraction"),
    case("identify", edit(IDENTIFY, ("band = [0.5, 40.0]", "band = [40.0, 0.5]")), "fit.band", id="id-band-reversed"),
    case("identify", edit(IDENTIFY, ("band = [0.5, 40.0]", 'band = ["low", 40.0]')), "fit.band", id="id-band-text"),
    case("identify", edit(IDENTIFY, ("band = [0.5, 40.0]", "band = [[0.5], 40.0]")), "fit.band", id="id-band-nested"),
    case("identify", "csi = 1\n" + edit(IDENTIFY, ("[csi]\nforce = \"f\"\npoles = 6\n", "")), "csi",
         id="id-csi-scalar"),
    case("identify-device", edit(DEVICE, ('fit_tests = ["step"]', 'fit_tests = [["step"]]')), "fit_tests",
         id="dev-fit-tests-nested"),
    case("identify-device", edit(DEVICE, ('fit_tests = ["step"]', 'fit_tests = "step"')), "fit_tests",
         id="dev-fit-tests-string"),
    case("identify-device", edit(DEVICE, ('fit_tests = ["step"]', 'fit_tests = ["step", "step"]')), "fit_tests",
         id="dev-fit-tests-duplicated"),
    case("identify-device", edit(DEVICE, ('fit_tests = ["step"]', 'fit_tests = ["nope"]')), "fit_tests", "nope",
         id="dev-fit-tests-unknown"),
    case("identify-device", edit(DEVICE, ('fit_tests = ["step"]', 'fit_tests = []')), "fit_tests",
         id="dev-fit-tests-empty"),
    case("identify-device", edit(DEVICE, ('models = ["bingham"]', 'models = [["bingham"]]')), "models",
         id="dev-models-nested"),
    case("identify-device", edit(DEVICE, ('models = ["bingham"]', 'models = ["bingham", "bingham"]')), "models",
         id="dev-models-duplicated"),
    case("identify-device", edit(DEVICE, ("[fit.bounds.bingham]\nc0 = [100.0, 1e6]\n",
                                               "[fit.bounds]\nbingham = 1.0\n")), "fit.bounds.bingham",
         id="dev-bounds-scalar"),
    case("identify-device", edit(DEVICE, ("c0 = [100.0, 1e6]", "c0 = 100.0")), "fit.bounds.bingham.c0",
         id="dev-bound-scalar"),
    case("identify-device", edit(DEVICE, ("c0 = [100.0, 1e6]", "c0 = [[100.0], 1e6]")), "fit.bounds.bingham.c0",
         id="dev-bound-nested"),
    case("identify-device", edit(DEVICE, ("c0 = [100.0, 1e6]", "c0 = [100.0, 1e3, 1e6]")), "fit.bounds.bingham.c0",
         id="dev-bound-three"),
    case("identify-device", edit(DEVICE, ("[fit]\n", "[fit]\nstart = 3\n")), "fit.start", id="dev-start-scalar"),
    case("identify-device", edit(DEVICE, ("[fit]\n", '[fit]\nstart = { bingham = "no-such-preset" }\n')),
         "fit.start.bingham", id="dev-start-unknown-preset"),
    case("identify-device", edit(DEVICE, ("[fit]\n", '[fit]\nfixed = { bingham = "c0" }\n')), "fit.fixed.bingham",
         id="dev-fixed-string"),
    case("identify-device", edit(DEVICE, ("[fit]\n", '[fit]\nfixed = { bingham = ["nope"] }\n')),
         "fit.fixed.bingham", id="dev-fixed-unknown"),
    # --- item 6: work limits ----------------------------------------------------------------------
    case("simulate", edit(SIMULATE, BOUC_WEN), "device.parameters", "alpha·A", id="sim-stiff-bouc-wen"),
    case("simulate", edit(SIMULATE, GAMOTA_FILISKO), "device.parameters", "ASEISMIC_MAX_TOTAL_SUBSTEPS",
         id="sim-stiff-gamota-filisko"),
    case("simulate", SIMULATE, "ASEISMIC_MAX_STEPS", env={"ASEISMIC_MAX_STEPS": "1000"}, id="sim-max-steps"),
    case("simulate", SIMULATE, "ASEISMIC_MAX_STEPS", env={"ASEISMIC_MAX_STEPS": "lots"}, id="sim-max-steps-text"),
    case("identify-device", edit(DEVICE, ('models = ["bingham"]', 'models = ["gamota-filisko"]'),
                                 ("[fit.bounds.bingham]\nc0 = [100.0, 1e6]\n", "")),
         "fit.start.gamota-filisko", "ASEISMIC_MAX_TOTAL_SUBSTEPS", env={"ASEISMIC_MAX_TOTAL_SUBSTEPS": "1"},
         id="dev-max-substeps"),
    case("identify-device", edit(DEVICE, ('models = ["bingham"]', 'models = ["bouc-wen"]'),
                                 ("[fit.bounds.bingham]\nc0 = [100.0, 1e6]\n", "")),
         "fit.start.bouc-wen", "ASEISMIC_MAX_TOTAL_SUBSTEPS", env={"ASEISMIC_MAX_TOTAL_SUBSTEPS": "1000"},
         id="dev-max-substeps-bouc-wen"),
    case("identify-device", edit(DEVICE, ('models = ["bingham"]', 'models = ["bouc-wen"]'),
                                 ("[fit.bounds.bingham]\nc0 = [100.0, 1e6]\n", "")),
         "ASEISMIC_MAX_TOTAL_SUBSTEPS", env={"ASEISMIC_MAX_TOTAL_SUBSTEPS": "-3"},
         id="dev-max-substeps-negative"),
    # --- item 7: silent wrong results -------------------------------------------------------------
    case("identify-device", edit(DEVICE, ('models = ["bingham"]', "models = []")), "models", id="dev-models-empty"),
    case("identify", edit(IDENTIFY, ('force = "f"', 'force = "f"\ninputs = ["xg_dd"]')), "csi.inputs",
         id="id-csi-no-command-input"),
    case("identify", edit(IDENTIFY, ('inputs = ["xg_dd", "u"]', 'inputs = ["xg_dd"]'),
                          ("poles = { xg_dd = 7, u = 7 }", "poles = { xg_dd = 7 }"),
                          ("zeros = { xg_dd = 6, u = 6 }", "zeros = { xg_dd = 6 }"),
                          ("weights = { xg_dd = 1.0, u = 1.0 }", "weights = { xg_dd = 1.0 }")), "csi",
         id="id-csi-only-ground-input"),
    case("identify", edit(IDENTIFY, ('force = "f"', 'force = "f"\ninputs = []')), "csi.inputs",
         id="id-csi-inputs-empty"),
    case("simulate", edit(SIMULATE, ("fs = 1000.0", "fs = 1e-3")), "control.fs",
         id="sim-sample-rate-tiny"),
    case("identify-device", edit(DEVICE, ("c0 = [100.0, 1e6]", "c0 = [-100.0, 1e6]")), "fit.bounds.bingham.c0",
         id="dev-bound-negative-damping"),
    case("identify-device", edit(DEVICE, ("c0 = [100.0, 1e6]", "f_f = [-10.0, 1e6]")), "fit.bounds.bingham.f_f",
         id="dev-bound-negative-yield"),
    case("simulate", edit(SIMULATE, ("time_scale = 5.0", 'time_scale = "5"')), "excitation.time_scale",
         id="sim-time-scale-text"),
    case("simulate", edit(SIMULATE, ("r = 1e-17", 'r = "1e-17"')), "control.r", id="sim-r-text"),
    case("simulate", edit(SIMULATE, ("floor = 1", 'floor = "1"')), "device.floor", id="sim-floor-text"),
    case("simulate", edit(SIMULATE, ("v_max = 2.25", 'v_max = "2.25"')), "device.v_max", id="sim-v-max-text"),
    case("simulate", edit(SIMULATE, ("noise_ratio = 50.0", 'noise_ratio = "50"')), "control.noise_ratio",
         id="sim-noise-ratio-text"),
    case("simulate", edit(SIMULATE, ("fs = 1000.0", 'fs = "1000"')), "control.fs",
         id="sim-sample-rate-text"),
    case("simulate", edit(SIMULATE, ("weights = { a3 = 1.0 }", 'weights = { a3 = "1" }')), "control.weights.a3",
         id="sim-weight-text"),
    case("simulate", edit(SIMULATE, ("amplitude = 1.0", 'amplitude = "2"')), "excitation.amplitude",
         id="sim-amplitude-text"),
    case("simulate", edit(SIMULATE, ("stiffness = [[1.20e6,", 'stiffness = [["1.20e6",')), "structure.stiffness",
         id="sim-stiffness-text"),
    case("simulate", edit(SIMULATE, ('type = "mr-damper"', 'type = "mr-damper"\nremove_offset = "yes"')),
         "device.remove_offset", id="sim-remove-offset-text"),
    case("simulate", edit(SIMULATE, (BOUC_WEN[0], BOUC_WEN[1].replace("A = 1e9", 'A = "120"'))),
         "device.parameters.A", id="sim-parameter-text"),
    case("identify", edit(IDENTIFY, ("averages = 8", 'averages = "8"')), "fit.averages", id="id-averages-text"),
    case("identify", edit(IDENTIFY, ("overlap = 0.5", 'overlap = "0.5"')), "fit.overlap", id="id-overlap-text"),
    case("identify", edit(IDENTIFY, ("overlap = 0.5", 'overlap = 0.5\nhold = { u = "foh" }')), "fit.hold.u",
         id="id-hold-unknown"),
    case("identify", edit(IDENTIFY, ("order = 7", 'order = "7"')), "reduction.order", id="id-order-text"),
    case("identify", edit(IDENTIFY, ("poles = 6", 'poles = "6"')), "csi.poles", id="id-csi-poles-text"),
    case("identify", edit(IDENTIFY, ("[reduction]\n", '[reduction]\nrefit = "no"\n')), "reduction.refit",
         id="id-refit-text"),
    case("identify-device", edit(DEVICE, ("max_evaluations = 5", 'max_evaluations = "5"')), "fit.max_evaluations",
         id="dev-evaluations-text"),
    case("identify-device", edit(DEVICE, ("prior = 0.01", 'prior = "0.01"')), "fit.prior", id="dev-prior-text"),
    case("identify-device", edit(DEVICE, ("[fit]\n", '[fit]\nsplit = "0.5"\n')), "fit.split", id="dev-split-text"),
    case("identify-device", edit(DEVICE, ("c0 = [100.0, 1e6]", 'c0 = ["100", 1e6]')), "fit.bounds.bingham.c0",
         id="dev-bound-text"),
    case("identify-device", edit(DEVICE, ("[fit]\n", '[fit]\nsplit = 1.5\n')), "fit.split", id="dev-split-range"),
    case("identify-device", edit(DEVICE, ("prior = 0.01", "prior = -1.0")), "fit.prior", id="dev-prior-negative"),
    # --- item 8: one clear line: no warnings, the right field, the config key -------------------
    case("simulate", edit(SIMULATE, ("stiffness = [[1.20e6,", "stiffness = [[1.20e300,")), "structure.stiffness",
         id="sim-stiffness-1e300"),
    case("simulate", edit(SIMULATE, ("mass = [98.3, 98.3, 98.3]", "mass = [1e-300, 98.3, 98.3]")), "structure.mass",
         id="sim-mass-tiny"),
    case("simulate", edit(SIMULATE, ("amplitude = 1.0", "amplitude = 1e300")), "excitation.amplitude",
         id="sim-amplitude-1e300"),
    case("simulate", edit(SIMULATE, ('["a1", "a2", "a3", "d1"]', '"a1"')), "control.measurements", id="sim-a1-string"),
    case("simulate", edit(SIMULATE, ('preset = "table-7.2"', 'preset = "nope"')), "device.preset",
         id="sim-device-preset-field"),
    case("simulate", edit(SIMULATE, ('record = "el-centro"', 'record = "rec.txt"\ndt = -0.02\nunits = "g"')),
         "excitation.dt", files={"rec.txt": "0.0 0.1 0.0\n"}, id="sim-excitation-dt-field"),
    case("identify-device", edit(DEVICE, ('validation_tests = ["held-out"]', 'validation_tests = ["nope"]')),
         "validation_tests", id="dev-validation-tests-field"),
    case("identify", edit(IDENTIFY, ("poles = 6", "poles = 9")), "csi.poles", id="id-csi-poles-field"),
    case("identify", edit(IDENTIFY, ("averages = 8", "averages = 100000")), "fit.averages",
         id="id-averages-field"),
    case("simulate", edit(SIMULATE, ("stiffness =", "stifness =")), "structure", "did you mean 'stiffness'",
         id="sim-typo-did-you-mean"),
    case("identify", edit(IDENTIFY, ("averages =", "averges =")), "fit", "did you mean 'averages'",
         id="id-typo-did-you-mean"),
    case("identify-device", edit(DEVICE, ("models =", "modles =")), "did you mean 'models'",
         id="dev-typo-did-you-mean"),
    case("reproduce", None, "--dt", args=("table-8.1", "--record", "rec.txt", "--dt", "1e-300", "--units", "g"),
         files={"rec.txt": "0.0 0.1 0.0\n"}, id="reproduce-dt-tiny"),
    case("reproduce", None, "--record", "short",
         args=("table-8.1", "--record", "rec.txt", "--dt", "0.02", "--units", "g"),
         files={"rec.txt": "0.1\n"}, id="reproduce-one-sample"),
    case("reproduce", None, "--dt", args=("table-8.1", "--record", "rec.txt", "--dt", "1e6", "--units", "g"),
         files={"rec.txt": "0.0 0.1 0.0\n"}, id="reproduce-dt-huge"),
    case("identify", LAB_IDENTIFY, "channel[2].column", "'ACC9'", "ground.csv",
         files={"channels.toml": LAB_CHANNELS.replace('"ACC1"', '"ACC9"'), "ground.csv": LAB_CSV},
         id="channel-map-missing-column"),
    case("identify", LAB_IDENTIFY, "channel[1].unit", "'furlong'",
         files={"channels.toml": LAB_CHANNELS.replace('"mm"', '"furlong"'), "ground.csv": LAB_CSV},
         id="channel-map-unknown-unit"),
    case("identify", LAB_IDENTIFY, "channel[0].sensitivity", "> 0",
         files={"channels.toml": LAB_CHANNELS.replace("sensitivity = 0.5", "sensitivity = 0.0", 1),
                "ground.csv": LAB_CSV}, id="channel-map-zero-sensitivity"),
    case("identify", LAB_IDENTIFY.replace("fs = 256.0\n", ""), "test[0].fs",
         files={"channels.toml": LAB_CHANNELS, "ground.csv": LAB_CSV}, id="lab-test-without-fs"),
]

def _damper_tests() -> list[TestRecord]:
    """Small synthetic prescribed-motion tests (shapes and names only matter here)."""
    fs = 500.0
    t = np.arange(250) / fs
    tests = []
    for k, name in enumerate(("step", "held-out")):
        x = 0.01 * np.sin(2 * np.pi * (2.0 + k) * t)
        xdot = np.gradient(x, t)
        v = np.full(t.size, 1.5)
        f = 2e3 * xdot + 500.0 * np.tanh(50 * xdot)
        tests.append(TestRecord(name, fs, "v", {"x": x, "xdot": xdot, "v": v, "f": f}))
    return tests


def _identify_tests() -> list[TestRecord]:
    fs = 256.0
    rng = np.random.default_rng(1)
    names = ("xg_dd", "u", "x1", "a1", "a2", "a3", "f")
    return [TestRecord(test, fs, test, {name: rng.standard_normal(512) for name in names})
            for test in ("xg_dd", "u")]


def _prepare(root: Path, index: int, param) -> tuple[list[str], dict, Path]:
    command, config, _, files, env, args = param.values
    directory = root / f"case-{index}"
    directory.mkdir()
    write_tests(directory / "damper.h5", _damper_tests())
    write_tests(directory / "damper.mat", _damper_tests())
    write_tests(directory / "tests.h5", _identify_tests())
    write_tests(directory / "tests.mat", _identify_tests())
    for name, content in files.items():
        content = content(directory) if callable(content) else content
        path = directory / name
        path.write_bytes(content) if isinstance(content, bytes) else path.write_text(content)
    argv = [str(COMMAND), command]
    if config is not None:
        (directory / "run.toml").write_text(config)
        argv.append("run.toml")
    argv += list(args)
    if command == "reproduce":
        argv += ["--out", "out"]
    environment = {key: value for key, value in os.environ.items() if not key.startswith("ASEISMIC_")}
    return argv, {**environment, **env}, directory


def _in_process(argv: list[str], env: dict, directory: Path, monkeypatch, capsys) -> tuple[int, str]:
    """(exit code, stderr) of ``argv`` run through ``aseismic.cli.main`` in ``directory`` with ``env``."""
    from aseismic import cli

    monkeypatch.chdir(directory)
    for key in [key for key in os.environ if key.startswith("ASEISMIC_")]:
        monkeypatch.delenv(key)
    for key, value in env.items():
        monkeypatch.setenv(key, value)
    capsys.readouterr()
    with pytest.raises(SystemExit) as ended:
        cli.main(argv[1:])
    return ended.value.code, capsys.readouterr().err


def test_there_are_enough_cases():
    assert len(CASES) > 60
    assert len({param.id for param in CASES}) == len(CASES)


def _check(code: int, stderr: str, words, directory: Path) -> None:
    lines = stderr.strip().splitlines()
    assert code == 2, stderr
    assert len(lines) == 1, stderr
    assert lines[0].startswith("aseismic: error: "), lines[0]
    assert "Traceback" not in stderr and "Warning" not in stderr
    for word in words:
        assert word in lines[0], (word, lines[0])
    out = directory / "out"
    assert not (out / "manifest.json").exists() and not list(out.rglob("manifest.json"))
    assert not [p for p in directory.glob(".*incomplete*") if (p / "manifest.json").exists()]


@pytest.mark.parametrize("command, config, words, files, env, args", CASES)
def test_bad_input_is_one_clear_line(tmp_path, monkeypatch, capsys, request, command, config, words, files, env,
                                     args):
    param = next(param for param in CASES if param.id == request.node.callspec.id)
    argv, _, directory = _prepare(tmp_path, 0, param)
    code, stderr = _in_process(argv, env, directory, monkeypatch, capsys)
    _check(code, stderr, words, directory)


INSTALLED = ("hdf5-0-byte", "hdf5-garbage", "sim-max-steps", "reproduce-dt-huge")  # each command once


def test_the_installed_command_prints_the_same_line(tmp_path, monkeypatch, capsys):
    cases = {param.id: param for param in CASES}
    assert {cases[name].values[0] for name in INSTALLED} == {"identify", "identify-device", "simulate", "reproduce"}
    prepared = {name: _prepare(tmp_path, k, cases[name]) for k, name in enumerate(INSTALLED)}

    def run(item):
        argv, env, directory = item
        return subprocess.run(argv, capture_output=True, text=True, cwd=directory, env=env, timeout=120)

    with ThreadPoolExecutor(max_workers=len(prepared)) as pool:
        results = dict(zip(prepared, pool.map(run, prepared.values())))
    for name, (argv, _, directory) in prepared.items():
        result = results[name]
        _check(result.returncode, result.stderr, cases[name].values[2], directory)
        env = cases[name].values[4]
        assert _in_process(argv, env, directory, monkeypatch, capsys) == (result.returncode, result.stderr), name
