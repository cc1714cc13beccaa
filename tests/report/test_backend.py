"""Drawing figures leaves the user's matplotlib backend as it was and never imports pyplot."""

import subprocess
import sys

PROBE = """
import sys
import matplotlib
matplotlib.use("svg")
import aseismic, aseismic.report
from aseismic.report import draw
from aseismic.results import Curve, FigureSpec, Panel
figure = draw(FigureSpec("t", [Panel("y", [Curve("c", [0.0, 1.0], [1.0, 2.0])])]))
print(matplotlib.get_backend(), "matplotlib.pyplot" in sys.modules, type(figure).__name__)
"""


def test_backend_untouched_and_no_pyplot():
    result = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["svg", "False", "Figure"]
