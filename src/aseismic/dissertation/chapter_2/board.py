"""The seed's DSP board (section 2.4.1): two 16-bit inputs and outputs on the main board, four 12-bit
inputs and two 12-bit outputs on the daughter board (L596–598), and a delay of latency plus
zero-order hold "on the order of 700 μsec" (L623). Its spans are not given: the experiment gives
them (±10 V, :data:`~aseismic.lab.rig.FULL_SCALE_V`)."""

from aseismic.digital import DspBoard

__all__ = ["SEED_BOARD", "SEED_TOTAL_DELAY_S"]

SEED_TOTAL_DELAY_S = 700e-6
"""The seed's delay of latency plus zero-order hold, "on the order of 700 μsec" (L623)."""

SEED_BOARD = DspBoard(input_bits=(16, 16, 12, 12, 12, 12), output_bits=(16, 16, 12, 12),
                      total_delay=SEED_TOTAL_DELAY_S)
"""The board every experiment of chapters 4–6 runs its controllers on (its latency an inference:
the text does not split the 700 μs between the computation and the hold)."""
