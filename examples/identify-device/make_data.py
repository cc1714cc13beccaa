"""Make the example's MR damper tests from a known model: the generalized model with the seed's
Table 7.2 parameters, the three tests of section 7.4 (step voltage under triangular motion, random
motion at 2.25 V, random motion and random command) and a fourth held out, with 2 % force noise.
Writes aseismic-out/example-identify-device/damper-tests.h5.

    python examples/identify-device/make_data.py [DIRECTORY]
"""

import sys
from pathlib import Path

from aseismic.devices import preset
from aseismic.dissertation.chapter_7_8.damper_tests import section_7_4_tests
from aseismic.io import write_tests


def main(directory: Path) -> None:
    print(write_tests(directory / "damper-tests.h5", section_7_4_tests(preset("table-7.2"), noise=0.02, seed=0)))


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("aseismic-out/example-identify-device"))
