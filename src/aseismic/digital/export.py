"""C export: the controller as C, to compile on the PC and download to the DSP.

:func:`export_c` writes ``NAME.h`` and ``NAME.c``: dependency-free C99 (``<math.h>`` only) holding the
matrices, the converter tables, the supervisory limits, a state struct and

- ``void NAME_init(NAME_state *s)``: state, pipe, latch and statistics to zero;
- ``int NAME_step(NAME_state *s, const NAME_real y[NAME_INPUTS], NAME_real u[NAME_OUTPUTS])``: one
  sample exactly as :meth:`DigitalController.step` (same order of operations, same converter
  arithmetic); returns 1 while the controller is turned off;
- ``void NAME_rearm(NAME_state *s)``: the operator turns the controller back on;
- ``void NAME_rms(const NAME_state *s, double rms[NAME_INPUTS])``: running rms of the measurements.

The first shut-off cause is kept in the state (``trip_sample``, ``trip_reason`` 1 limit / 2 saturation,
``trip_channel`` the input or output index, ``trip_value``). ``precision="single"`` makes
``NAME_real`` a ``float`` (the TMS320C30's native type) and does all arithmetic in float; the
statistics stay in double. The A/D conversion is emulated on the values handed to ``NAME_step``; on a
board whose converters deliver codes already scaled to the channel units it changes nothing (a
value on a level stays on it).
"""

from __future__ import annotations

import keyword
import math
import re
from pathlib import Path

import numpy as np

from aseismic import __version__
from aseismic.atomic import write_text
from aseismic.digital.controller import DigitalController
from aseismic.errors import InputError, InputTypeError

__all__ = ["PRECISIONS", "export_c"]

PRECISIONS = ("double", "single")
_C_KEYWORDS = {
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else", "enum", "extern",
    "float", "for", "goto", "if", "inline", "int", "long", "register", "restrict", "return", "short", "signed",
    "sizeof", "static", "struct", "switch", "typedef", "union", "unsigned", "void", "volatile", "while", "_Bool",
    "_Complex", "_Imaginary", "main",
}


def _check_name(name) -> str:
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]{0,62}", name):
        raise InputError(f"must be a C identifier (letters, digits, _; not starting with a digit), got {name!r}",
                         field="name")
    if name in _C_KEYWORDS or keyword.iskeyword(name):
        raise InputError(f"{name!r} is a reserved word", field="name")
    return name


def _literal(value: float, single: bool) -> str:
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"cannot write {value} into C", field="controller")
    text = repr(value)
    if "e" not in text and "." not in text:
        text += ".0"
    return text + ("f" if single else "")


def _array(ctype: str, name: str, values, single: bool) -> str:
    flat = np.asarray(values, dtype=float).ravel()
    items = [_literal(v, single) for v in flat] or ["0"]
    rows = [", ".join(items[k:k + 4]) for k in range(0, len(items), 4)]
    body = ",\n    ".join(rows)
    return f"static const {ctype} {name}[{len(items)}] = {{\n    {body}\n}};\n"


def _int_array(name: str, values) -> str:
    items = [str(int(v)) for v in values] or ["0"]
    return f"static const int {name}[{len(items)}] = {{{', '.join(items)}}};\n"


def _strings(name: str, values) -> str:
    items = [f'"{v}"' for v in values] or ['""']
    return f"const char *const {name}[{len(items)}] = {{{', '.join(items)}}};\n"


def _describe_converter(converter) -> str:
    if converter is None:
        return "none"
    return f"+/-{converter.span:g}, {'ideal' if converter.bits is None else f'{converter.bits} bit'}"


def _header(c: DigitalController, name: str, precision: str) -> str:
    upper = name.upper()
    n, p, m, d = c.A.shape[0], len(c.inputs), len(c.outputs), c.delay_samples
    real = "float" if precision == "single" else "double"
    limits = c.monitor.limits
    lines = [f" *   input  {k} {label}: A/D {_describe_converter(c.adc[k])}"
             + (f", limit |value| <= {limits[label]:.17g}" if label in limits else "")
             for k, label in enumerate(c.inputs)]
    lines += [f" *   output {k} {label}: D/A {_describe_converter(c.dac[k])}" for k, label in enumerate(c.outputs)]
    channels = "\n".join(lines)
    return f"""/* {name}.h: discrete controller {c.name!r} exported by aseismic {__version__}.
 * x(k+1) = A x(k) + B y(k), u(k) = C x(k) + D y(k) (Dyke 1996, eqs. 2.48-2.49), at {c.fs:.17g} Hz,
 * with A/D and D/A conversion, {d} sample(s) of latency pipe and the supervisory shut-off.
 * Precision: {precision}. Latency {c.latency:.17g} s = {d} period(s) + {c.delay_fraction:.17g} of one
 * (the fraction is the D/A update time after the sampling instant, not modelled here).
{channels}
 */
#ifndef {upper}_H
#define {upper}_H

#define {upper}_STATES {n}
#define {upper}_INPUTS {p}
#define {upper}_OUTPUTS {m}
#define {upper}_DELAY {d}
#define {upper}_PERIOD {c.period:.17g}
#define {upper}_REASON_NONE 0
#define {upper}_REASON_LIMIT 1
#define {upper}_REASON_SATURATION 2

typedef {real} {name}_real;

typedef struct {{
    {name}_real x[{max(n, 1)}];
    {name}_real pipe[{max(d, 1)}][{max(m, 1)}];
    int head;
    long sample;
    int tripped;           /* 1: the command is held at zero (latched) */
    long trip_sample;      /* the first shut-off: its sample (-1: none) */
    int trip_reason;       /* {upper}_REASON_LIMIT or {upper}_REASON_SATURATION */
    int trip_channel;      /* input index (limit) or output index (saturation) */
    {name}_real trip_value;
    long count;
    double sum_squares[{max(p, 1)}];
}} {name}_state;

extern const char *const {name}_input_names[{max(p, 1)}];
extern const char *const {name}_output_names[{max(m, 1)}];

void {name}_init({name}_state *s);
int {name}_step({name}_state *s, const {name}_real y[{max(p, 1)}], {name}_real u[{max(m, 1)}]);
void {name}_rearm({name}_state *s);
void {name}_rms(const {name}_state *s, double rms[{max(p, 1)}]);

#endif
"""


def _source(c: DigitalController, name: str, precision: str) -> str:
    single = precision == "single"
    real = f"{name}_real"
    floor, fabs = ("floorf", "fabsf") if single else ("floor", "fabs")
    half, zero = ("0.5f", "0.0f") if single else ("0.5", "0.0")
    n, p, m, d = c.A.shape[0], len(c.inputs), len(c.outputs), c.delay_samples
    arrays = c.arrays()

    def table(prefix, t):
        kind = np.where(t.step > 0, 2, np.where(np.isfinite(t.span), 1, 0))
        span = np.where(np.isfinite(t.span), t.span, 0.0)
        return (_int_array(f"{prefix}_kind", kind) + _array(real, f"{prefix}_step", t.step, single)
                + _array(real, f"{prefix}_inverse", t.inverse, single) + _array(real, f"{prefix}_low", t.low, single)
                + _array(real, f"{prefix}_high", t.high, single) + _array(real, f"{prefix}_span", span, single))

    monitored = np.isfinite(arrays.limits)
    data = (_array(real, "A", arrays.a, single) + _array(real, "B", arrays.b, single)
            + _array(real, "C", arrays.c, single) + _array(real, "D", arrays.d, single)
            + table("adc", arrays.adc) + table("dac", arrays.dac)
            + _int_array("monitored", monitored.astype(int))
            + _array(real, "limit", np.where(monitored, arrays.limits, 0.0), single))
    if d:
        pipe = f"""        for (j = 0; j < {m}; ++j) {{
            {real} issued = s->pipe[s->head][j];
            s->pipe[s->head][j] = v[j];
            u[j] = issued;
        }}
        s->head = (s->head + 1) % {d};"""
    else:
        pipe = f"        for (j = 0; j < {m}; ++j) u[j] = v[j];"
    return f"""/* {name}.c: generated by aseismic {__version__}; see {name}.h. C99, <math.h> only. */
#include <math.h>
#include "{name}.h"

{_strings(f"{name}_input_names", c.inputs)}{_strings(f"{name}_output_names", c.outputs)}
{data}
/* A value through one converter (kind 0 none, 1 ideal: clipped at the span, 2 quantized: two's-
 * complement codes, code = floor(x / step + 1/2)); *saturated set when it clips. */
static {real} convert({real} x, int kind, {real} step, {real} inverse, {real} low, {real} high, {real} span,
                      int *saturated)
{{
    {real} code;
    *saturated = 0;
    if (kind == 2) {{
        code = {floor}(x * inverse + {half});
        if (code < low) {{ code = low; *saturated = 1; }}
        else if (code > high) {{ code = high; *saturated = 1; }}
        return code * step;
    }}
    if (kind == 1) {{
        if (x > span) {{ *saturated = 1; return span; }}
        if (x < -span) {{ *saturated = 1; return -span; }}
    }}
    return x;
}}

static void trip({name}_state *s, int reason, int channel, {real} value)
{{
    if (!s->tripped) {{
        s->tripped = 1;
        s->trip_sample = s->sample;
        s->trip_reason = reason;
        s->trip_channel = channel;
        s->trip_value = value;
    }}
}}

void {name}_init({name}_state *s)
{{
    int i, j;
    for (i = 0; i < {max(n, 1)}; ++i) s->x[i] = {zero};
    for (i = 0; i < {max(d, 1)}; ++i)
        for (j = 0; j < {max(m, 1)}; ++j) s->pipe[i][j] = {zero};
    for (i = 0; i < {max(p, 1)}; ++i) s->sum_squares[i] = 0.0;
    s->head = 0;
    s->sample = 0;
    s->count = 0;
    s->tripped = 0;
    s->trip_sample = -1;
    s->trip_reason = {name.upper()}_REASON_NONE;
    s->trip_channel = -1;
    s->trip_value = {zero};
}}

void {name}_rearm({name}_state *s)
{{
    s->tripped = 0;
}}

void {name}_rms(const {name}_state *s, double rms[{max(p, 1)}])
{{
    int i;
    for (i = 0; i < {p}; ++i) rms[i] = s->count ? sqrt(s->sum_squares[i] / (double)s->count) : 0.0;
}}

int {name}_step({name}_state *s, const {real} y_in[{max(p, 1)}], {real} u[{max(m, 1)}])
{{
    {real} y[{max(p, 1)}], v[{max(m, 1)}], next[{max(n, 1)}], state_part, input_part;
    int i, j, saturated;
    /* 1. A/D conversion; 2. the monitor */
    for (i = 0; i < {p}; ++i) {{
        y[i] = convert(y_in[i], adc_kind[i], adc_step[i], adc_inverse[i], adc_low[i], adc_high[i], adc_span[i],
                       &saturated);
        s->sum_squares[i] += (double)y[i] * (double)y[i];
        if (monitored[i] && {fabs}(y[i]) > limit[i]) trip(s, {name.upper()}_REASON_LIMIT, i, y[i]);
    }}
    s->count += 1;
    /* 3. the command v = C x + D y and the D/A */
    for (j = 0; j < {m}; ++j) {{
        state_part = {zero};
        for (i = 0; i < {n}; ++i) state_part += C[j * {max(n, 1)} + i] * s->x[i];
        input_part = {zero};
        for (i = 0; i < {p}; ++i) input_part += D[j * {max(p, 1)} + i] * y[i];
        v[j] = state_part + input_part;
        {{
            {real} computed = v[j];
            v[j] = convert(computed, dac_kind[j], dac_step[j], dac_inverse[j], dac_low[j], dac_high[j],
                           dac_span[j], &saturated);
            if (saturated) trip(s, {name.upper()}_REASON_SATURATION, j, computed);
        }}
    }}
    /* 4. shut-off: the command and the pipe to zero */
    if (s->tripped) {{
        for (j = 0; j < {m}; ++j) v[j] = {zero};
        for (i = 0; i < {max(d, 1)}; ++i)
            for (j = 0; j < {max(m, 1)}; ++j) s->pipe[i][j] = {zero};
    }}
    /* 5. the latency pipe, then the state */
    {{
{pipe}
    }}
    for (i = 0; i < {n}; ++i) {{
        state_part = {zero};
        for (j = 0; j < {n}; ++j) state_part += A[i * {max(n, 1)} + j] * s->x[j];
        input_part = {zero};
        for (j = 0; j < {p}; ++j) input_part += B[i * {max(p, 1)} + j] * y[j];
        next[i] = state_part + input_part;
    }}
    for (i = 0; i < {n}; ++i) s->x[i] = next[i];
    s->sample += 1;
    return s->tripped;
}}
"""


def export_c(controller: DigitalController, name: str, directory, precision: str = "double") -> list[Path]:
    """Write ``name.h`` and ``name.c`` for ``controller`` into ``directory`` (made if missing; each
    file written atomically): dependency-free C99 with the controller's state, step and supervisory
    limits (``docs/digital.md``).

    Parameters
    ----------
    controller : DigitalController
        The controller to export.
    name : str
        The C identifier prefix and the files' stem.
    directory : str or os.PathLike
        The folder to write into.
    precision : {"double", "single"}, optional
        The C floating-point type.

    Returns
    -------
    list of pathlib.Path
        ``[name.h, name.c]``.

    Raises
    ------
    InputError
        On ``controller`` when not a DigitalController, ``name`` when not a C identifier,
        ``precision`` when unknown, ``directory`` when empty, not a folder or not writable.

    Examples
    --------
    >>> import tempfile, control as ct, aseismic as asc
    >>> gain = asc.DigitalController(ct.ss([], [], [], [[0.5]], inputs=["a1"], outputs=["u"]), fs=1000.0)
    >>> [path.name for path in asc.export_c(gain, "gain", tempfile.mkdtemp())]
    ['gain.h', 'gain.c']
    """
    if not isinstance(controller, DigitalController):
        raise InputTypeError(f"must be a DigitalController, got {type(controller).__name__}", field="controller")
    name = _check_name(name)
    if precision not in PRECISIONS:
        raise InputError(f"unknown precision {precision!r}; choose from {list(PRECISIONS)}", field="precision")
    if directory is None or str(directory).strip() == "":
        raise InputError("must name a directory, got an empty path", field="directory")
    directory = Path(directory)
    if directory.exists() and not directory.is_dir():
        raise InputError(f"{directory} exists and is not a directory", field="directory")
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot make {directory}: {exc.strerror or exc}", field="directory") from None
    header = write_text(directory / f"{name}.h", _header(controller, name, precision), "directory")
    source = write_text(directory / f"{name}.c", _source(controller, name, precision), "directory")
    return [header, source]
