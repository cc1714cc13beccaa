"""Statistics of an ensemble's stored runs: per strategy and response, the median and 16th/84th
percentiles of the peaks, of the rms and of the peak ratios to the uncontrolled run (same record,
amplitude and sample); with ``[criteria]``, the benchmark evaluation criteria; exceedance curves;
tables, figures and the per-run CSV."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from aseismic.design import CRITERIA, RecordMeasures, evaluation_criteria
from aseismic.provenance import provenance
from aseismic.report import write_result
from aseismic.results import Curve, FigureSpec, Panel, Row, StudyResult, Table
from aseismic.simulation.strategies import summary_channels
from aseismic.workflows.ensemble_config import Ensemble

PERCENTILES = (16.0, 50.0, 84.0)
UNITS = {"x": "m", "d": "m", "a": "m/s²", "f": "N"}
MAXIMA = ("x", "d", "a")  # x_max, d_max, a_max: the largest over the floors, as Table 8.1 reports
REFERENCE = "none"


def responses(n: int) -> list[str]:
    """Every reported response: each channel, then the maxima over the floors."""
    return summary_channels(n) + [f"{kind}_max" for kind in MAXIMA]


def _unit(response: str) -> str:
    return UNITS[response[0]]


def _with_maxima(values: dict[str, float], n: int) -> dict[str, float]:
    out = dict(values)
    for kind in MAXIMA:
        out[f"{kind}_max"] = max(values[f"{kind}{i}"] for i in range(1, n + 1))
    return out


def _spread(values: list[float]) -> dict | None:
    if not values:
        return None
    p16, p50, p84 = np.percentile(np.asarray(values, dtype=float), PERCENTILES)
    return {"median": float(p50), "p16": float(p16), "p84": float(p84), "count": len(values)}


def statistics(ensemble: Ensemble, results: list[dict]) -> tuple[dict, dict]:
    """(statistics, samples): per strategy and response the spreads of ``peak``, ``rms`` and
    ``peak_ratio``; and per strategy and response the sorted values the exceedance curves use."""
    n = ensemble.setup.building.n
    names = responses(n)
    ok = [r for r in results if r["status"] == "ok"]
    reference = {(r["record_index"], r["amplitude_index"], r["sample"]): _with_maxima(r["peaks"], n)
                 for r in ok if r["strategy"] == REFERENCE}
    stats, ratios = {}, {}
    for strategy in ensemble.strategies:
        runs = [r for r in ok if r["strategy"] == strategy]
        peaks = [_with_maxima(r["peaks"], n) for r in runs]
        rms = [_with_maxima(r["rms"], n) for r in runs]
        cases = [reference.get((r["record_index"], r["amplitude_index"], r["sample"])) for r in runs]
        entry, ratio_values = {}, {}
        for name in names:
            if not any(name in p for p in peaks):
                continue
            ratio = [p[name] / c[name] for p, c in zip(peaks, cases)
                     if c is not None and name in c and name in p and c[name] > 0]
            entry[name] = {"peak": _spread([p[name] for p in peaks if name in p]),
                           "rms": _spread([v[name] for v in rms if name in v]),
                           "peak_ratio": _spread(ratio) if strategy != REFERENCE else None}
            ratio_values[name] = sorted(ratio)
        stats[strategy] = {"runs": len(runs), "failed": sum(1 for r in results if r["strategy"] == strategy
                                                             and r["status"] != "ok"), "responses": entry}
        ratios[strategy] = ratio_values
    return stats, ratios


def criteria_statistics(ensemble: Ensemble, results: list[dict]) -> dict | None:
    """The benchmark evaluation criteria (``aseismic.design.evaluation_criteria``) of each
    controlled strategy: for every amplitude and parameter sample, each run's criteria against the
    uncontrolled run of its record, maximized over the records (as the benchmarks define them);
    then their spread over the samples, per amplitude (``{strategy: {amplitude index: {criterion:
    spread}}}``, each spread's ``count`` the samples). A (record, amplitude, sample) whose
    uncontrolled or controlled run failed is left out of that sample's maximum; its ``records``
    says how many records each maximum took. None without ``[criteria]`` or a ``"none"`` strategy."""
    if ensemble.criteria is None or REFERENCE not in ensemble.strategies:
        return None
    ok = [r for r in results if r["status"] == "ok" and "measures" in r]
    reference = {(r["record_index"], r["amplitude_index"], r["sample"]): RecordMeasures.from_dict(r["measures"])
                 for r in ok if r["strategy"] == REFERENCE}
    found = {}
    for strategy in (s for s in ensemble.strategies if s != REFERENCE):
        cases: dict[tuple[int, int], list] = {}
        for r in (r for r in ok if r["strategy"] == strategy):
            uncontrolled = reference.get((r["record_index"], r["amplitude_index"], r["sample"]))
            if uncontrolled is not None:
                cases.setdefault((r["amplitude_index"], r["sample"]), []).append(
                    (RecordMeasures.from_dict(r["measures"]), uncontrolled, r["counts"]))
        per_amplitude: dict[int, list[dict]] = {}
        for (amplitude, _), pairs in sorted(cases.items()):
            values = evaluation_criteria([c for c, _, _ in pairs], [u for _, u, _ in pairs],
                                         story_heights=ensemble.criteria.story_heights,
                                         seismic_weight=ensemble.criteria.seismic_weight, **pairs[0][2])
            per_amplitude.setdefault(amplitude, []).append({**values, "records": float(len(pairs))})
        found[strategy] = {amplitude: {key: _spread([v[key] for v in values]) for key in [*CRITERIA, "records"]
                                       if key in values[0]}
                           for amplitude, values in per_amplitude.items()}
    return found


def _criteria_table(criteria: dict, amplitudes: list[float]) -> Table:
    """The criteria's median over the samples, one column per strategy and amplitude."""
    columns = [(s, a) for s in criteria for a in criteria[s]]
    keys = list(dict.fromkeys(key for s, a in columns for key in criteria[s][a]))
    rows = [Row(key, [criteria[s][a][key]["median"] if key in criteria[s][a] else None for s, a in columns],
                [None] * len(columns)) for key in keys]
    labels = [f"{s} ×{amplitudes[a]:g}" for s, a in columns]
    return Table("ensemble-criteria", "evaluation criteria (controlled / uncontrolled, max over records; median over "
                 "samples)", labels, rows)


def _exceedance(sorted_values: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """Values ascending and the fraction of runs at or above each."""
    values = np.asarray(sorted_values, dtype=float)
    return values, 1.0 - np.arange(values.size) / max(values.size, 1)


def result_of(ensemble: Ensemble, results: list[dict], computed: int) -> StudyResult:
    """The ensemble's result; its data is ``summary.json``."""
    stats, ratios = statistics(ensemble, results)
    criteria = criteria_statistics(ensemble, results)
    controlled = [s for s in ensemble.strategies if s != REFERENCE and REFERENCE in ensemble.strategies]
    n = ensemble.setup.building.n
    exceedance = {s: {f"{kind}_max": _exceedance(ratios[s][f"{kind}_max"])[0].tolist() for kind in MAXIMA}
                  for s in controlled}
    details = provenance(None, config=str(ensemble.config), study=str(ensemble.study), seed=ensemble.seed,
                         samples=ensemble.samples, sampling=ensemble.sampling, design=ensemble.design,
                         amplitudes=ensemble.amplitudes, strategies=ensemble.strategies,
                         uncertain=[{"parameter": u.parameter, "spread": u.spread, "distribution": u.distribution}
                                    for u in ensemble.uncertain],
                         records=[{"name": r.name, "dt": r.dt, "samples": len(r.acceleration),
                                   "provenance": _plain(r.provenance)} for r in ensemble.records],
                         study_digest=ensemble.study_digest, store=str(ensemble.store))
    data = {
        "units": "SI",
        "stories": n,
        "runs": len(results),
        "computed": computed,
        "planned": ensemble.planned,
        "failed": sum(1 for r in results if r["status"] != "ok"),
        "statistics": stats,
        **({"criteria": {s: {str(a): v for a, v in c.items()} for s, c in criteria.items()}} if criteria else {}),
        "exceedance_peak_ratios": exceedance,
        "sample_table": {u.parameter: ensemble.factors[:, k].tolist() for k, u in enumerate(ensemble.uncertain)},
        "records": [r.name for r in ensemble.records],
        "store": str(ensemble.store),
        "provenance": details,
    }
    tables = [_ratio_table(stats, controlled, n)] if controlled else []
    tables.append(_peak_table(stats, ensemble.strategies, n))
    if criteria and any(criteria.values()):
        tables.append(_criteria_table(criteria, ensemble.amplitudes))
    figures = _figures(ratios, stats, controlled, n) if controlled else {}
    return StudyResult(name="ensemble", tables=tables, figures=figures, data=data, provenance=details)


def _plain(value):
    if hasattr(value, "items"):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _ratio_table(stats: dict, controlled: list[str], n: int) -> Table:
    columns = [f"{s} {label} (ratio)" for s in controlled for label in ("median", "16th", "84th")]
    rows = []
    for name in responses(n):
        values = []
        for s in controlled:
            spread = stats[s]["responses"].get(name, {}).get("peak_ratio")
            values += [spread[k] for k in ("median", "p16", "p84")] if spread else [None] * 3
        if any(v is not None for v in values):
            rows.append(Row(name, values, [None] * len(values)))
    return Table("ensemble-peak-ratios", "peak response / uncontrolled peak, over records, amplitudes and samples",
                 columns, rows)


def _peak_table(stats: dict, strategies: list[str], n: int) -> Table:
    columns = [f"{s} {label}" for s in strategies for label in ("median", "16th", "84th")]
    rows = []
    for name in responses(n):
        values = []
        for s in strategies:
            spread = stats[s]["responses"].get(name, {}).get("peak")
            values += [spread[k] for k in ("median", "p16", "p84")] if spread else [None] * 3
        rows.append(Row(f"{name} ({_unit(name)})", values, [None] * len(values)))
    return Table("ensemble-peaks", "peak responses (SI; unit in each row label)", columns, rows)


def _figures(ratios: dict, stats: dict, controlled: list[str], n: int) -> dict[str, FigureSpec]:
    panels = []
    for kind in MAXIMA:
        curves = []
        for s in controlled:
            x, p = _exceedance(ratios[s][f"{kind}_max"])
            if x.size:
                curves.append(Curve(s, x, p, "-"))
        panels.append(Panel("fraction of runs ≥ ratio", curves, xlabel=f"peak {kind}_max / uncontrolled"))
    exceedance = FigureSpec("Exceedance of peak ratios to the uncontrolled response", panels, share_x=False)
    floors = np.arange(1, n + 1, dtype=float)
    panels = []
    for kind in MAXIMA:
        curves = []
        for s in controlled:
            spreads = [stats[s]["responses"].get(f"{kind}{i}", {}).get("peak_ratio") for i in range(1, n + 1)]
            if all(spreads):
                for key, style, label in (("median", "-o", s), ("p16", ":", f"{s} 16th"), ("p84", ":", f"{s} 84th")):
                    curves.append(Curve(label, floors, np.array([spread[key] for spread in spreads]), style))
        panels.append(Panel(f"peak {kind} ratio", curves, xlabel="floor"))
    distribution = FigureSpec("Peak ratios to uncontrolled by floor: median and 16th–84th percentiles", panels,
                              share_x=False)
    return {"exceedance": exceedance, "peak-ratios": distribution}


def runs_csv(results: list[dict], n: int) -> str:
    """One row per run: its place, status, parameter factors, then the peak and rms of every channel."""
    channels = summary_channels(n)
    factors = list(dict.fromkeys(name for r in results for name in r["factors"]))
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["key", "record", "amplitude", "sample", "strategy", "status", *factors,
                     *(f"peak {c} ({_unit(c)})" for c in channels), *(f"rms {c} ({_unit(c)})" for c in channels)])
    for r in results:
        peaks, rms = r.get("peaks", {}), r.get("rms", {})
        writer.writerow([r["key"], r["record"], repr(r["amplitude"]), r["sample"], r["strategy"], r["status"],
                         *(repr(r["factors"][name]) for name in factors),
                         *(repr(peaks[c]) if c in peaks else "" for c in channels),
                         *(repr(rms[c]) if c in rms else "" for c in channels)])
    return buffer.getvalue()


def write(result: StudyResult, runs: list[dict], directory) -> list[Path]:
    """Write the result (summary.json, tables, figures) and ``runs`` as runs.csv, as one complete
    directory (staged: it replaces ``directory`` only when whole)."""
    n = result.data["stories"]

    def extra(staging: Path) -> list[Path]:
        path = staging / "runs.csv"
        path.write_text(runs_csv(runs, n))
        return [path]

    return write_result(result, directory, extra=extra)
