"""Every semi-active law and the passive cases on the six-story building, under three records:
El Centro and two band-limited synthetic records at 0.3 g, each played 5x faster. Prints the
benchmark criteria's worst case over the records (one table) and draws them (one figure).

Run from the repository root: ``python examples/six-story/compare.py``.
"""

import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from aseismic.excitation import band_limited_white_noise, el_centro  # noqa: E402
from aseismic.units import G  # noqa: E402
from aseismic.workflows import simulate as workflow  # noqa: E402

HERE = Path(__file__).parent
SHOWN = ["peak_drift", "peak_acceleration", "peak_base_shear", "normed_drift", "normed_acceleration", "peak_force"]


def records():
    yield el_centro().time_compressed(5.0)
    for seed in (1, 2):
        noise = band_limited_white_noise(40.0, 0.01, 1.0, (0.5, 20.0), seed=seed, name=f"synthetic-{seed}")
        yield noise.scaled(0.3 * G / noise.peak).time_compressed(5.0)


def main():
    setup, strategies, directory = workflow.load(HERE / "six-story.toml")
    worst = {}
    for motion in records():
        result = workflow.run(dataclasses.replace(setup, excitation=motion), strategies)
        for strategy, criteria in result.data["criteria"].items():
            previous = worst.setdefault(strategy, {})
            for key, value in criteria.items():
                previous[key] = max(previous.get(key, value), value)
    print("| strategy | " + " | ".join(SHOWN) + " |")
    print("|---" * (len(SHOWN) + 1) + "|")
    for strategy, criteria in worst.items():
        print(f"| {strategy} | " + " | ".join(f"{criteria[key]:.3f}" for key in SHOWN) + " |")
    figure, axes = plt.subplots(figsize=(9, 4))
    width = 0.8 / len(worst)
    for k, (strategy, criteria) in enumerate(worst.items()):
        axes.bar([i + k * width for i in range(len(SHOWN))], [criteria[key] for key in SHOWN], width, label=strategy)
    axes.set_xticks([i + 0.4 - width / 2 for i in range(len(SHOWN))], SHOWN, rotation=20)
    axes.set_ylabel("controlled / uncontrolled (worst record)")
    axes.legend(fontsize=8)
    figure.tight_layout()
    directory.mkdir(parents=True, exist_ok=True)
    figure.savefig(directory / "criteria.png", dpi=120)
    print(f"figure: {directory / 'criteria.png'}")


if __name__ == "__main__":
    main()
