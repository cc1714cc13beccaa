"""``aseismic simulate`` on an FE model's matrices with any number of devices."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fe_frames import plane_frame

from aseismic.errors import InputError
from aseismic.excitation import el_centro
from aseismic.simulation import modal_response
from aseismic.structures import LinearStructure, ground_influence, story_stiffness
from aseismic.units import G
from aseismic.workflows import simulate as workflow

COMMAND = Path(sys.executable).with_name("aseismic")


@pytest.fixture(scope="module")
def frame_files(tmp_path_factory):
    """A 20-story, 300-DOF frame written as MATLAB's dlmwrite would (one row per line)."""
    folder = tmp_path_factory.mktemp("frame")
    frame = plane_frame()
    np.savetxt(folder / "M.txt", frame.mass)
    np.savetxt(folder / "K.txt", frame.stiffness, delimiter=",")
    return folder, frame


def _frame_config(folder, frame, devices=""):
    ground = ", ".join(str(dof + 1) for dof in frame.horizontal)
    text = f"""
[structure]
mass = "M.txt"
stiffness = "K.txt"
rayleigh = {{ modes = [1, 3], ratio = 0.02 }}
ground_dofs = [{ground}]
[structure.dofs]
roof = {frame.roof + 1}
[structure.drifts]
d1 = [{frame.floors[0] + 1}, 0]
[excitation]
record = "el-centro"
{devices}
[output]
directory = "out"
"""
    path = folder / "run.toml"
    path.write_text(text)
    return path


def test_a_frame_from_text_matrices_runs_exactly(frame_files):
    folder, frame = frame_files
    devices = f"""
[[device]]
type = "viscous"
name = "base"
coefficient = 1.0e7
count = 2
between = [{frame.floors[0] + 1}, 0]
"""
    setup, strategies, _ = workflow.load(_frame_config(folder, frame, devices))
    assert strategies == ["none"]
    result = workflow.run(setup, strategies)
    peaks = result.data["cases"]["none"]["peaks"]
    n = frame.mass.shape[0]
    reference = LinearStructure(frame.mass, frame.stiffness, rayleigh=((1, 3), 0.02),
                                ground_influence=ground_influence(n, frame.horizontal), dofs={"roof": frame.roof},
                                ).with_viscous_dampers({"base": ((frame.floors[0], None), 2.0e7)})
    expected = modal_response(reference.state_space(), el_centro(), ["x_roof", "f_base"])
    assert peaks["x_roof"] == pytest.approx(expected.peaks(["x_roof"])["x_roof"], rel=1e-9)
    assert peaks["f_base"] == pytest.approx(expected.peaks(["f_base"])["f_base"], rel=1e-9)
    assert {"d1", "d1_dot", "a_roof", "v_roof"} <= set(peaks)


def test_the_command_writes_the_summary(frame_files):
    folder, frame = frame_files
    config = _frame_config(folder, frame)
    completed = subprocess.run([str(COMMAND), "simulate", str(config)], cwd=folder, capture_output=True, text=True)
    assert completed.returncode == 0, completed.stderr
    assert "x_roof" in completed.stdout
    assert (folder / "out" / "summary.json").is_file()


def _shear_matrices():
    mass = [98.3] * 3
    stiffness = story_stiffness([5.16e5, 6.84e5, 6.84e5])
    damping = [[175.0, -50.0, 0.0], [-50.0, 100.0, -50.0], [0.0, -50.0, 50.0]]
    return mass, stiffness, damping


def _three_named_dofs() -> str:
    """The 3-DOF structure's [structure] table with its floors named "1" … "3", up to its drifts."""
    mass, stiffness, damping = _shear_matrices()
    return f"""[structure]
mass = {_matrix_text(np.diag(mass))}
stiffness = {_matrix_text(stiffness)}
damping = {_matrix_text(damping)}
ground_dofs = [1, 2, 3]
[structure.dofs]
"1" = 1
"2" = 2
"3" = 3
[structure.drifts]
"""


def _matrix_text(matrix):
    return "[" + ", ".join("[" + ", ".join(f"{v:.17g}" for v in row) + "]" for row in np.atleast_2d(matrix)) + "]"


def test_an_mr_damper_on_matrices_runs_as_on_the_shear_building(tmp_path):
    """One passive-on damper under floor 1 of a 3-DOF structure given by its matrices gives the
    shear-building workflow's peaks (same dynamics, same loop); two in parallel hold the first
    story more (its stroke; the roof may move more, as a stiffer first story passes more motion up)."""
    mass, stiffness, damping = _shear_matrices()
    matrices = (f"mass = {_matrix_text(np.diag(mass))}\nstiffness = {_matrix_text(stiffness)}\n"
                f"damping = {_matrix_text(damping)}\n")
    common = ('[excitation]\nrecord = "el-centro"\ntime_scale = 5.0\n'
              '[control]\nstrategies = ["passive-off", "passive-on"]\n')
    damper = 'type = "mr-damper"\npreset = "table-7.2"\nremove_offset = true\nv_max = 2.25\n'

    def cases(text):
        config = tmp_path / "run.toml"
        config.write_text(text)
        return workflow.run(*workflow.load(config)[:2]).data["cases"]

    on_matrices = cases(f"[structure]\n{matrices}ground_dofs = [1, 2, 3]\n[structure.dofs]\ntop = 3\n{common}"
                        f"[[device]]\n{damper}between = [1, 0]\n")
    shear = cases(f"[structure]\n{matrices}{common}[device]\n{damper}floor = 1\n")
    for strategy in ("passive-off", "passive-on"):
        assert on_matrices[strategy]["peaks"]["x_top"] == pytest.approx(shear[strategy]["peaks"]["x3"], rel=1e-6)
        assert on_matrices[strategy]["peaks"]["f_device1"] == pytest.approx(shear[strategy]["peaks"]["f"], rel=1e-6)
    doubled = cases(f"[structure]\n{matrices}ground_dofs = [1, 2, 3]\n[structure.dofs]\ntop = 3\n{common}"
                    f"[[device]]\n{damper}between = [1, 0]\ncount = 2\n")
    stroke = "stroke_f_device1"
    assert doubled["passive-on"]["peaks"][stroke] < 0.8 * on_matrices["passive-on"]["peaks"][stroke]


@pytest.mark.parametrize(("edit", "field"), [
    ('between = [{floor}, 0]', "device[1].between"),
    ('type = "tuned-mass"', "device[1].type"),
    ('coefficient = -1.0', "device[1].coefficient"),
])
def test_bad_device_keys_name_the_key(frame_files, edit, field):
    folder, frame = frame_files
    entry = {"between": f"between = [{frame.floors[0] + 1}, 0]", "type": 'type = "viscous"',
             "coefficient": "coefficient = 1.0e6"}
    key = edit.split(" =")[0]
    entry[key] = edit.format(floor=frame.mass.shape[0] + 5)
    devices = "[[device]]\nname = \"base\"\n" + "\n".join(entry.values())
    with pytest.raises(InputError) as error:
        workflow.load(_frame_config(folder, frame, devices))
    assert error.value.field == field


def test_a_dof_out_of_range_names_its_key(frame_files):
    folder, frame = frame_files
    path = _frame_config(folder, frame)
    path.write_text(path.read_text().replace(f"roof = {frame.roof + 1}", "roof = 9999"))
    with pytest.raises(InputError) as error:
        workflow.load(path)
    assert error.value.field == "structure.dofs.roof"


def test_criteria_are_normalized_by_the_bare_structure(tmp_path):
    """With [criteria], summary.json carries the benchmark criteria of each strategy; a viscous
    damper reduces the drift ratio below 1, and the bare structure's own ratios would be 1."""
    config = tmp_path / "run.toml"
    config.write_text(_three_named_dofs() + """
d1 = [1, 0]
d2 = [2, 1]
d3 = [3, 2]
[criteria]
story_heights = [0.3, 0.3, 0.3]
[excitation]
record = "el-centro"
time_scale = 5.0
[[device]]
type = "viscous"
coefficient = 2000.0
between = [1, 0]
""")
    result = workflow.run(*workflow.load(config)[:2])
    criteria = result.data["criteria"]["none"]
    assert 0.2 < criteria["peak_drift"] < 1.0
    assert criteria["devices"] == 1.0 and criteria["sensors"] == 0.0
    weight = G * sum(_shear_matrices()[0])
    assert criteria["peak_force"] == pytest.approx(result.data["cases"]["none"]["peaks"]["f_device1"] / weight)
    bare = tmp_path / "bare.toml"
    bare.write_text(config.read_text().replace("coefficient = 2000.0", "coefficient = 0.0"))
    assert workflow.run(*workflow.load(bare)[:2]).data["criteria"]["none"]["peak_drift"] == pytest.approx(1.0)


EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "six-story" / "six-story.toml"


def test_the_six_story_example_runs_every_law():
    """Four dampers (two in each of stories 1 and 2) under every law. An MR damper nearly always
    removes energy (its force opposes its stroke rate but for the hysteretic lag at reversals), so
    maximum energy dissipation stays within a few per cent of passive-on, as Jansen and Dyke found."""
    setup, strategies, _ = workflow.load(EXAMPLE)
    assert set(strategies) == {"passive-off", "passive-on", "clipped-optimal", "lyapunov", "maximum-energy",
                               "bang-bang", "modulated-friction"}
    result = workflow.run(setup, strategies)
    criteria = result.data["criteria"]
    for strategy in strategies:
        assert all(np.isfinite(value) for value in criteria[strategy].values()), strategy
        assert criteria[strategy]["devices"] == 4.0
    assert criteria["maximum-energy"]["peak_drift"] == pytest.approx(criteria["passive-on"]["peak_drift"], rel=0.03)
    assert criteria["clipped-optimal"]["controller_states"] == 12.0
    assert criteria["bang-bang"]["controller_states"] == 1.0


@pytest.mark.parametrize("story_type", ["bouc-wen", "bilinear"])
def test_yielding_stories_run_with_their_loops_and_energy(tmp_path, story_type):
    """A yielding first story (Bouc–Wen or bilinear): the loops as a figure, the energy balanced,
    and the criteria normalized by the yielding structure without its damper."""
    config = tmp_path / "run.toml"
    config.write_text(_three_named_dofs() + f"""
d1 = [1, 0]
[criteria]
story_heights = [0.3]
[excitation]
record = "el-centro"
time_scale = 5.0
amplitude = 2.0
[[story]]
type = "{story_type}"
between = [1, 0]
stiffness = 5.16e5
yield_drift = 1.5e-3
[[device]]
type = "viscous"
coefficient = 500.0
between = [2, 1]
""")
    result = workflow.run(*workflow.load(config)[:2])
    energy = result.data["energy"]["none"]
    assert abs(energy["balance"]) < 0.01 * energy["input"]
    assert 0.0 < energy["hysteretic"] < energy["input"]
    assert result.data["cases"]["none"]["peaks"]["d1"] > 1.5e-3  # it yields
    assert "hysteretic_energy" in result.data["criteria"]["none"]
    assert 0.0 < result.data["criteria"]["none"]["ductility"] < 1.0  # story 2's damper damps story 1 too
    assert list(result.figures) == ["hysteresis-loops"]
    (table,) = result.tables
    assert table.columns == ["none"] and "peak_drift" in [row.label for row in table.rows]


@pytest.mark.parametrize(("tail", "field"), [
    ('d1 = [1, 0]\n[criteria]\nstory_heights = [0.3, 0.3]\n', "criteria.story_heights"),
    ('d1 = [1, 0]\n[[story]]\nbetween = [1, 0]\nstiffness = 5.0e6\nyield_drift = 1e-3\n', "story[1].stiffness"),
    ('d1 = [1, 0]\n[[story]]\nbetween = [1, 0]\nstiffness = 5.0e5\nyield_drift = -1e-3\n', "story[1].yield_drift"),
    ('d1 = [1, 0]\n[[device]]\ntype = "mr-damper"\npreset = "table-7.2"\nbetween = [1, 0]\n'
     '[control]\nstrategies = ["clipped-optimal"]\n', "control.r"),
    ('d1 = [1, 0]\n[[device]]\ntype = "mr-damper"\npreset = "table-7.2"\nbetween = [1, 0]\n'
     '[control]\nstrategies = ["modulated-friction"]\n', "control.friction_gain"),
    ('d1 = [1, 0]\n[control]\nstrategies = ["lyapunov"]\n', "control.strategies"),
    ('d1 = [1, 0]\n[[story]]\ntype = "trilinear"\nbetween = [1, 0]\nstiffness = 5.0e5\nyield_drift = 1e-3\n',
     "story[1].type"),
    ('d1 = [1, 0]\n[[story]]\ntype = "bilinear"\nbetween = [1, 0]\nstiffness = 5.0e5\nyield_drift = 1e-3\nn = 3\n',
     "story[1].n"),
])
def test_bad_structure_keys_name_the_key(tmp_path, tail, field):
    """A story stiffer than its K, heights that do not match the drifts, a controlled strategy
    without its number or without a damper: one error on the key as written."""
    config = tmp_path / "run.toml"
    config.write_text(_three_named_dofs() + tail + '[excitation]\nrecord = "el-centro"\n')
    with pytest.raises(InputError) as error:
        workflow.load(config)
    assert error.value.field == field


def test_a_bad_structure_config_is_one_line_and_exit_2(tmp_path):
    config = tmp_path / "run.toml"
    config.write_text(_three_named_dofs() + 'd1 = [1, 9]\n[excitation]\nrecord = "el-centro"\n')
    completed = subprocess.run([str(COMMAND), "simulate", str(config)], capture_output=True, text=True)
    assert completed.returncode == 2
    assert completed.stderr.count("\n") == 1 and "structure.drifts.d1" in completed.stderr


def _actuated(tmp_path, r: float, strategies='["none", "active"]') -> Path:
    config = tmp_path / f"actuated-{r:g}.toml"
    config.write_text(_three_named_dofs() + f"""
d1 = [1, 0]
[criteria]
story_heights = [0.3]
[excitation]
record = "el-centro"
time_scale = 5.0
[[device]]
type = "actuator"
name = "brace"
between = [1, 0]
[control]
strategies = {strategies}
measurements = ["a_1", "a_2", "a_3"]
weights = {{ a_3 = 1.0 }}
r = {r}
""")
    return config


def test_an_actuator_driven_by_lqg_reduces_the_response_more_as_its_force_costs_less(tmp_path):
    """An ideal actuator under the first story, H2/LQG from the three floor accelerations: idle under
    "none" (the bare structure's response), and under "active" less drift the cheaper its force
    (r), with the criteria counting it and its controller's inputs (three accelerations, the force)."""
    runs = {r: workflow.run(*workflow.load(_actuated(tmp_path, r))[:2]).data for r in (1e-1, 1e-3)}
    alone = tmp_path / "alone.toml"
    alone.write_text(_actuated(tmp_path, 1.0).read_text().replace('type = "actuator"\nname = "brace"\n'
                                                                  'between = [1, 0]\n', "").replace("[[device]]\n", "")
                     .replace('strategies = ["none", "active"]', 'strategies = ["none"]'))
    bare = workflow.run(*workflow.load(alone)[:2]).data["cases"]["none"]["peaks"]["x_3"]
    assert runs[1e-1]["cases"]["none"]["peaks"]["x_3"] == pytest.approx(bare, rel=1e-9)
    strong, light = runs[1e-3]["criteria"]["active"], runs[1e-1]["criteria"]["active"]
    assert strong["peak_drift"] < light["peak_drift"] < 1.0
    assert strong["peak_force"] > light["peak_force"] > 0.0
    assert (strong["devices"], strong["sensors"]) == (1.0, 4.0)
    assert runs[1e-3]["cases"]["active"]["peaks"]["f_brace"] > 0.0


def test_active_needs_an_actuator_and_its_control_weight(tmp_path):
    text = _actuated(tmp_path, 1.0).read_text()
    for old, new, field in (('type = "actuator"', 'type = "viscous"\ncoefficient = 1.0', "control.strategies"),
                            ("r = 1.0\n", "", "control.r")):
        config = tmp_path / "bad.toml"
        config.write_text(text.replace(old, new))
        with pytest.raises(InputError) as error:
            workflow.load(config)
        assert error.value.field == field
