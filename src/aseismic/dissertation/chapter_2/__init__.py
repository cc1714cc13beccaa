"""Seed chapter 2, the digital implementation: Figs. 2.1 (quantization), 2.2 (aliasing) and 2.3
(spectral leakage)."""

from aseismic.dissertation.registry import register

register("figure-2.1", "Quantization of a sinusoid to ten levels; 8/12/16-bit dynamic range (seed ch. 2)",
         "chapter_2.figure_2_1", kind="figure")
register("figure-2.2", "Aliasing: 1 Hz and 9 Hz sampled at 10 Hz (seed ch. 2)", "chapter_2.figure_2_2", kind="figure")
register("figure-2.3", "Spectral leakage of a 2 Hz sinusoid, raw and Hanning window (seed ch. 2)",
         "chapter_2.figure_2_3", kind="figure")
