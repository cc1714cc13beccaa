"""Compile an exported controller with a small driver and run it on recorded measurements (the C
export tests and the experiments' export checks use it)."""

import shutil
import subprocess

import numpy as np
import pytest

from aseismic.digital import export_c

MAIN = r"""
#include <stdio.h>
#include "NAME.h"

/* Reads the sample count (a double) and count x UPPER_INPUTS doubles; writes the commands (doubles),
 * then trip sample, reason, channel, value and the rms of each input. */
int main(int argc, char **argv)
{
    FILE *in, *out;
    double count, yd[UPPER_INPUTS], ud[UPPER_OUTPUTS], tail[4], rms[UPPER_INPUTS];
    NAME_real y[UPPER_INPUTS], u[UPPER_OUTPUTS];
    NAME_state s;
    long k, n;
    int i;
    if (argc != 3 || !(in = fopen(argv[1], "rb")) || !(out = fopen(argv[2], "wb"))) return 2;
    if (fread(&count, sizeof count, 1, in) != 1) return 3;
    n = (long)count;
    NAME_init(&s);
    for (k = 0; k < n; ++k) {
        if (fread(yd, sizeof(double), UPPER_INPUTS, in) != UPPER_INPUTS) return 4;
        for (i = 0; i < UPPER_INPUTS; ++i) y[i] = (NAME_real)yd[i];
        NAME_step(&s, y, u);
        for (i = 0; i < UPPER_OUTPUTS; ++i) ud[i] = (double)u[i];
        fwrite(ud, sizeof(double), UPPER_OUTPUTS, out);
    }
    tail[0] = (double)s.trip_sample; tail[1] = s.trip_reason; tail[2] = s.trip_channel; tail[3] = s.trip_value;
    fwrite(tail, sizeof(double), 4, out);
    NAME_rms(&s, rms);
    fwrite(rms, sizeof(double), UPPER_INPUTS, out);
    fclose(out);
    return 0;
}
"""


def compiler() -> str:
    found = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if found is None:
        pytest.skip("no C compiler (cc, gcc or clang) on PATH; .ci/run installs gcc")
    return found


def build(controller, name, directory, precision):
    paths = export_c(controller, name, directory, precision=precision)
    (directory / "main.c").write_text(MAIN.replace("UPPER", name.upper()).replace("NAME", name))
    program = directory / name
    flags = ["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2"]
    done = subprocess.run([compiler(), *flags, "-o", str(program), str(directory / "main.c"), str(paths[1]), "-lm"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return program


def run_c(program, controller, measurements):
    y = np.column_stack([measurements[name] for name in controller.inputs])
    source, target = program.parent / "in.bin", program.parent / "out.bin"
    source.write_bytes(np.concatenate([[float(y.shape[0])], y.ravel()]).astype("<f8").tobytes())
    subprocess.run([str(program), str(source), str(target)], check=True)
    raw = np.frombuffer(target.read_bytes(), "<f8")
    m, p = len(controller.outputs), len(controller.inputs)
    commands = raw[: y.shape[0] * m].reshape(-1, m)
    tail = raw[y.shape[0] * m:]
    return commands, tail[:4], tail[4:4 + p]
