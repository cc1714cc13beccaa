"""Turn a laboratory run's records into a real lab's files, and write the config that runs
`aseismic experiment` on them without the rig: what a lab that ran the chapter 4 procedure on its
own frame would hand over.

The run is `aseismic experiment examples/laboratory/experiment-rig.toml` (the virtual rig stands
for the lab's frame). Its identification records (records.h5) become one CSV per test in volts,
with the lab's column names, zero offsets and flipped polarities of identification-channels.toml,
and a folder index; its closed-loop logs (tests.h5, SI) become the same in volts through
experiment-channels.toml. experiment.toml is the run's config with [records] in place of the rig
and its calibration. Then

    aseismic experiment aseismic-out/example-laboratory-experiment/experiment.toml

gives the run's designs, C export and Table 4.1 without the rig.

    python examples/laboratory/make_experiment_data.py [RUN_DIRECTORY] [DIRECTORY] [RIG_CONFIG]
"""

import shutil
import sys
from pathlib import Path

from aseismic.io import read_channel_map, read_tests, write_table

HERE = Path(__file__).resolve().parent
SHEETS = {"identification": "identification-channels.toml", "logs": "experiment-channels.toml"}
RIG_TABLES = ("rig", "calibrate")  # the config's tables that only a rig has


def lab_files(records: Path, sheet: Path, directory: Path) -> list[Path]:
    """Each test of ``records`` as the lab's CSV (volts, its column names) and the folder's index."""
    channels = read_channel_map(sheet)
    index, written = ["name,file,excited,fs"], []
    for name, record in read_tests(records).items():
        columns = {"TIME_S": record.time}
        columns |= {channels.channel(key).column: channels.channel(key).readings(values)
                    for key, values in record.channels.items()}
        written.append(write_table(directory / f"{name}.csv", columns, [f"test {name!r}, {record.fs:g} Hz, volts"]))
        index.append(f"{name},{name}.csv,{channels.channel(record.excited).column},{record.fs:g}")
    (directory / "index.csv").write_text("\n".join(index) + "\n")
    return written


def records_config(text: str, records: str, directory: str) -> str:
    """``text`` (an experiment's config) without its rig: its [rig] and [calibrate] tables and
    any drives dropped, ``records`` (a [records] block) in their place, the output in ``directory``."""
    lines, table, placed = [], None, False
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("[") and not stripped.startswith("[["):
            table = stripped.strip("[]").split(".")[0]
        elif stripped.startswith("[["):
            table = None
        if table in RIG_TABLES:
            if not placed:
                lines.extend([records.rstrip("\n"), ""])
                placed = True
            continue
        if stripped.startswith("drives"):
            continue
        if table == "output" and stripped.startswith("directory"):
            line = f'directory = "{directory}"'
        lines.append(line)
    return "\n".join(lines) + "\n"


def main(run: Path, directory: Path, rig_config: Path) -> Path:
    for kind, source in (("identification", run / "records.h5"), ("logs", run / "tests.h5")):
        for path in lab_files(source, HERE / SHEETS[kind], directory / kind):
            print(path)
        shutil.copy(HERE / SHEETS[kind], directory / SHEETS[kind])
    block = (f'[records]\nkind = "bracing"\n'
             f'identification = {{ data = "identification", channels = "{SHEETS["identification"]}" }}\n'
             f'closed_loop = {{ data = "logs", channels = "{SHEETS["logs"]}" }}\n')
    config = directory / "experiment.toml"
    config.write_text(records_config(rig_config.read_text(), block, str(directory / "experiment")))
    print(config)
    return config


if __name__ == "__main__":
    arguments = sys.argv[1:]
    main(Path(arguments[0]) if arguments else Path("aseismic-out/example-laboratory-experiment/rig"),
         Path(arguments[1]) if len(arguments) > 1 else Path("aseismic-out/example-laboratory-experiment"),
         Path(arguments[2]) if len(arguments) > 2 else HERE / "experiment-rig.toml")
