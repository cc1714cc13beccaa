"""Config sections that several configs share: the ``[excitation]``, an MR damper's ``[device]``
table (a preset or its parameters) and the evaluation criteria's ``[criteria]``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aseismic._validate import positive
from aseismic.devices import MODEL_CLASSES, preset
from aseismic.errors import InputError
from aseismic.excitation import el_centro, load_record
from aseismic.workflows.config import Section

MODEL_TYPES = {
    "bingham": MODEL_CLASSES[0], "gamota-filisko": MODEL_CLASSES[1], "bouc-wen": MODEL_CLASSES[2],
    "modified-bouc-wen": MODEL_CLASSES[3], "generalized": MODEL_CLASSES[4],
}
DEFAULT_OUTPUT = "aseismic-out/simulate"
MIN_RECORD_SAMPLES = 2  # a one-sample record holds no motion (every peak would be 0)
MAX_GROUND_ACCELERATION = 1e4  # m/s², 1000 g: far above any earthquake; above it the response overflows


def excitation(section: Section, base: Path):
    """The ground motion an ``[excitation]`` table describes: ``record`` (``"el-centro"`` or a file
    relative to ``base``, with ``format``, ``dt`` and ``units``), scaled by ``amplitude`` and played
    ``time_scale`` times faster; a record too short or too strong is an error naming its key."""
    record = section.typed("record", str, "el-centro")
    if record == "el-centro":
        motion = el_centro()
    else:
        path = Path(record) if Path(record).is_absolute() else base / record
        dt = section.get("dt")
        try:
            motion = load_record(path, format=section.typed("format", str),
                                 dt=None if dt is None else positive(dt, "dt"), units=section.typed("units", str))
        except InputError as exc:  # load_record's fields are the excitation's keys
            raise exc.within(section.name) from None
    time_scale = positive(section.get("time_scale", 1.0), section.field("time_scale"))
    amplitude = positive(section.get("amplitude", 1.0), section.field("amplitude"))
    section.done()
    if len(motion) < MIN_RECORD_SAMPLES:
        raise InputError(f"is too short: {len(motion)} sample(s); a record needs at least {MIN_RECORD_SAMPLES}",
                         field=section.field("record"))
    peak = motion.peak * amplitude
    if peak > MAX_GROUND_ACCELERATION:
        raise InputError(f"gives a peak ground acceleration of {peak:.3g} m/s², above {MAX_GROUND_ACCELERATION:g} "
                         "(a unit slip? amplitude multiplies the record)", field=section.field("amplitude"))
    return motion.scaled(amplitude).time_compressed(time_scale)


def damper_model(section: Section):
    """The MR damper model of a ``[device]`` table: its ``preset`` or ``parameters``, with the offset
    removed when ``remove_offset = true``."""
    kind = section.typed("type", str, required=True)
    if kind != "mr-damper":
        raise InputError(f"unknown device type {kind!r}; only 'mr-damper'", field=section.field("type"))
    name = section.typed("preset", str)
    parameters = section.get("parameters")
    if (name is None) == (parameters is None):
        raise InputError("give exactly one of 'preset' and 'parameters'", field=section.name)
    if name is not None:
        try:
            model = preset(name)
        except InputError as exc:
            raise exc.with_field(section.field("preset")) from None
    else:
        model = _explicit_parameters(Section(parameters, section.field("parameters")))
    if section.typed("remove_offset", bool, False):
        model = model.with_offset_removed()
    return model


def _explicit_parameters(section: Section):
    model = section.typed("model", str, required=True)
    if model not in MODEL_TYPES:
        raise InputError(f"unknown model {model!r}; choose from {sorted(MODEL_TYPES)}", field=section.field("model"))
    values = {key: value for key, value in section.table.items() if key != "model"}
    try:
        return MODEL_TYPES[model].from_dict(values)
    except InputError as exc:
        raise exc.within(section.name) from None


@dataclass(frozen=True)
class CriteriaSettings:
    """``[criteria]``: each story's height (m) and the seismic weight (N), what the evaluation
    criteria need beyond the responses (``aseismic.design.evaluation_criteria``).

    Parameters
    ----------
    story_heights : numpy.ndarray
        ``h_i`` (m), one per story (drift).
    seismic_weight : float
        ``W`` (N).
    """

    story_heights: np.ndarray
    seismic_weight: float


def criteria_settings(section: Section, stories: int, default_weight: float, story: str) -> CriteriaSettings | None:
    """The ``[criteria]`` table: ``story_heights`` (m, one per ``story``, ``stories`` of them, in
    order) and ``seismic_weight`` (N, default ``default_weight``); None when the table is absent.

    Raises
    ------
    InputError
        A height list of the wrong length or a value that is not positive, named by its key.
    """
    if not section.table:
        return None
    heights = section.get("story_heights", required=True)
    if not isinstance(heights, list) or len(heights) != stories or not heights:
        raise InputError(f"must give one height per {story} ({stories}), got {heights!r}",
                         field=section.field("story_heights"))
    heights = np.array([positive(value, f"{section.field('story_heights')}[{k}]") for k, value in enumerate(heights)])
    weight = positive(section.number("seismic_weight", default_weight), section.field("seismic_weight"))
    section.done()
    return CriteriaSettings(heights, weight)
