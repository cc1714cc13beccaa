"""Large inputs stay accepted by the work limits of issue 13: a 50-story building and a 10⁶-sample
record load (the limits on steps, memory and device sub-steps pass them), and the building runs."""

from __future__ import annotations

import numpy as np

from aseismic.workflows import simulate as workflow


def _config(tmp_path, structure: str, excitation: str) -> str:
    path = tmp_path / "run.toml"
    path.write_text(f"{structure}\n{excitation}\n[device]\ntype = \"mr-damper\"\npreset = \"table-7.2\"\n"
                    "[control]\nstrategies = [\"none\", \"passive-on\"]\nmeasurements = [\"a1\", \"d1\"]\n"
                    "weights = { a1 = 1.0 }\n")
    return path


def test_a_50_story_building_loads_and_runs(tmp_path):
    n = 50
    k = np.diag(np.full(n, 2.0e6)) - np.diag(np.full(n - 1, 1.0e6), 1) - np.diag(np.full(n - 1, 1.0e6), -1)
    k[-1, -1] = 1.0e6
    structure = (f"[structure]\nmass = {[100.0] * n}\nstiffness = {k.tolist()}\ndamping = {(k * 1e-4).tolist()}\n")
    setup, strategies, _ = workflow.load(_config(tmp_path, structure, "[excitation]\ntime_scale = 5.0\n"))
    result = workflow.run(setup, ["passive-on"])
    peaks = result.data["cases"]["passive-on"]["peaks"]
    assert setup.building.n == n and 0 < peaks["x50"] < 1.0


def test_a_million_sample_record_loads(tmp_path):
    record = tmp_path / "long.txt"
    rng = np.random.default_rng(0)
    np.savetxt(record, 0.05 * rng.standard_normal(10**6))
    structure = ("[structure]\nmass = [98.3, 98.3]\nstiffness = [[1.2e6, -6.84e5], [-6.84e5, 6.84e5]]\n"
                 "damping = [[175.0, -50.0], [-50.0, 50.0]]\n")
    excitation = f'[excitation]\nrecord = "{record}"\ndt = 0.005\nunits = "g"\n'
    setup, _, _ = workflow.load(_config(tmp_path, structure, excitation))
    assert len(setup.excitation) == 10**6 and setup.excitation.duration > 4999.0
