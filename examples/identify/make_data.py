"""Make the example's shake-table tests from a known model: the seed's three-story benchmark with a
hydraulic actuator under the first floor (CSI included), 600 s of band-limited white noise per
test, 1 % rms sensor noise, 16-bit quantization. Writes aseismic-out/example-identify/tests.h5 and
the true model (truth.h5), for comparison with what ``aseismic identify`` finds.

    python examples/identify/make_data.py [DIRECTORY]
"""

import sys
from pathlib import Path

from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.io import write_model, write_tests
from aseismic.lab import csi_bracing_plant, shake_table_test

OUTPUTS = ["x1", "a1", "a2", "a3", "f"]


def main(directory: Path) -> None:
    plant = csi_bracing_plant(three_story_mr_benchmark())
    tests = [
        shake_table_test(plant, "xg_dd", OUTPUTS, 600.0, 256.0, rms=1.0, band=(0.0, 50.0), seed=1, name="ground"),
        shake_table_test(plant, "u", OUTPUTS, 600.0, 256.0, rms=1e-3, band=(0.0, 50.0), seed=2, name="command"),
    ]
    print(write_tests(directory / "tests.h5", tests))
    print(write_model(directory / "truth.h5", plant[OUTPUTS, :]))


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("aseismic-out/example-identify"))
