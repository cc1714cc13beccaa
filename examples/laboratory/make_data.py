"""Make the example laboratory's files from a known model, as its acquisition system and analyzer
would write them: the seed's three-story benchmark with a hydraulic actuator under the first floor
(CSI included), a ground test and a command test of band-limited white noise (1 % sensor noise,
16-bit), written as one CSV per test in volts with the lab's column names, sensitivities, offsets
and polarities of channels.toml; a folder index (index.csv); the analyzer's H1 estimates in V/V
(frf-*.csv, dB and degrees with coherence); and the true model (truth.h5). Then

    aseismic identify examples/laboratory/identify.toml
    aseismic identify examples/laboratory/identify-frf.toml

    python examples/laboratory/make_data.py [DIRECTORY] [SECONDS]
"""

import sys
from pathlib import Path

from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.io import read_channel_map, write_frf_table, write_model, write_table
from aseismic.lab import csi_bracing_plant, shake_table_test
from aseismic.measure import estimate_transfer

OUTPUTS = ["x1", "a1", "a2", "a3", "f"]
HERE = Path(__file__).resolve().parent
FS = 256.0


def main(directory: Path, seconds: float = 300.0) -> None:
    sheet = read_channel_map(HERE / "channels.toml")
    plant = csi_bracing_plant(three_story_mr_benchmark())
    tests = [shake_table_test(plant, "xg_dd", OUTPUTS, seconds, FS, rms=1.0, band=(0.0, 50.0), seed=1, name="ground"),
             shake_table_test(plant, "u", OUTPUTS, seconds, FS, rms=1e-3, band=(0.0, 50.0), seed=2, name="command")]
    index = ["name,file,excited,fs"]
    for record in tests:
        columns = {"TIME_S": record.time}
        columns |= {sheet.channel(name).column: sheet.channel(name).readings(values)
                    for name, values in record.channels.items()}
        print(write_table(directory / f"{record.name}.csv", columns,
                          [f"example laboratory, test {record.name!r}, {FS:g} Hz, volts (CMD in mV)"]))
        index.append(f"{record.name},{record.name}.csv,{sheet.channel(record.excited).column},{FS:g}")
        response = estimate_transfer(record, OUTPUTS, averages=24, overlap=0.5)
        volts = {sheet.channel(o).column: response[o] / sheet.response_factor(o, record.excited) for o in OUTPUTS}
        coherence = {sheet.channel(o).column: response.coherence[response.index(o)] for o in OUTPUTS}
        print(write_frf_table(directory / f"frf-{record.name}.csv", response.frequency, volts, coherence))
    (directory / "index.csv").write_text("\n".join(index) + "\n")
    print(write_model(directory / "truth.h5", plant[OUTPUTS, :]))


if __name__ == "__main__":
    arguments = sys.argv[1:]
    main(Path(arguments[0]) if arguments else Path("aseismic-out/example-laboratory"),
         float(arguments[1]) if len(arguments) > 1 else 300.0)
