"""The controller as the DSP runs it: converters, latency pipe, the supervisory monitor (a limit breach
and a D/A saturation each zero the command from that sample on, latched, with the event recorded),
running rms, and the record runner against the sample-by-sample one."""

import control as ct
import numpy as np
import pytest

from aseismic.digital import (
    LIMIT,
    SATURATION,
    Converter,
    ConverterTable,
    DigitalController,
    DspBoard,
    SupervisoryMonitor,
    convert_values,
    matrices_only,
)
from aseismic.dissertation.chapter_2.board import SEED_BOARD
from aseismic.errors import InputError
from aseismic.excitation import band_limited_white_noise
from aseismic.measure import AntiAliasFilter

FS = 1000.0


def controller(**hardware):
    """A two-input, one-output filter: u = lowpass(a1) − 0.5 f, continuous, emulated at FS."""
    system = ct.ss([[-2 * np.pi * 20.0]], [[2 * np.pi * 20.0, 0.0]], [[40.0]], [[0.0, -0.5]],
                   inputs=["a1", "f"], outputs=["u"])
    return DigitalController(system, fs=FS, **hardware)


def noise(seconds=2.0, rms=1.0, seed=3):
    """2000 samples (at FS) of band-limited noise."""
    return band_limited_white_noise(seconds, 1 / FS, rms, (0.0, 100.0), seed).acceleration[:2000]


def test_converter_levels_and_saturation():
    table = ConverterTable.of([Converter(1.0, 3), Converter(2.0), None])
    values, saturated = convert_values([[0.0, 0.0, 5.0], [0.26, 2.5, -1e9], [0.99, -1.0, 1.0], [-1.2, 1.0, 0.0]],
                                       table)
    step = 2.0 / 8
    # 3 bits over ±1: codes −4…3, step 0.25; zero is a level; 0.99 saturates at 3 · 0.25
    np.testing.assert_array_equal(values[:, 0], [0.0, 1 * step, 3 * step, -4 * step])
    np.testing.assert_array_equal(saturated[:, 0], [False, False, True, True])
    np.testing.assert_array_equal(values[:, 1], [0.0, 2.0, -1.0, 1.0])  # ideal: clipped at ±2 only
    np.testing.assert_array_equal(saturated[:, 1], [False, True, False, False])
    np.testing.assert_array_equal(values[:, 2], [5.0, -1e9, 1.0, 0.0])  # no converter
    assert not saturated[:, 2].any()


def test_quantization_error_is_half_a_step():
    converter = Converter(10.0, 12)
    x = np.linspace(-9.99, 9.99, 100001)
    values, saturated = convert_values(x[:, None], ConverterTable.of([converter]))
    assert not saturated.any()
    assert np.max(np.abs(values[:, 0] - x)) <= converter.step / 2 * (1 + 1e-12)
    assert converter.step == pytest.approx(20.0 / 4096)


def test_seed_board():
    adc, dac = SEED_BOARD.converters({"xp": 0.05, "a1": 20.0, "a2": 20.0, "a3": 20.0, "f": 2000.0}, {"u": 10.0})
    assert [c.bits for c in adc.values()] == [16, 16, 12, 12, 12]
    assert dac["u"].bits == 16 and adc["f"].span == 2000.0
    with pytest.raises(InputError) as error:
        SEED_BOARD.converters({f"a{k}": 1.0 for k in range(7)}, {})
    assert error.value.field == "inputs"
    # the ZOH's T/2 and the latency add up to the seed's 700 μs at 1 kHz
    assert SEED_BOARD.latency(1000.0) + 0.5e-3 == pytest.approx(700e-6)
    assert SEED_BOARD.latency(500.0) == 0.0


def test_a_board_without_bits_is_ideal_and_checks_its_bits():
    adc, dac = DspBoard().converters({"a1": 2.0, "a2": 3.0}, {"u": 10.0})
    assert all(c.bits is None for c in (*adc.values(), *dac.values())) and DspBoard().latency(1000.0) == 0.0
    with pytest.raises(InputError) as error:
        DspBoard(input_bits=(16, 1))
    assert error.value.field == "input_bits[1]"
    with pytest.raises(InputError) as error:
        DspBoard(total_delay=-1.0)
    assert error.value.field == "total_delay"


def test_latency_splits_into_whole_samples_and_a_fraction():
    digital = controller(latency=2.3e-3)
    assert digital.delay_samples == 2 and digital.delay_fraction == pytest.approx(0.3)
    assert controller(latency=SEED_BOARD.latency(FS)).delay_samples == 0
    assert controller(latency=SEED_BOARD.latency(FS)).delay_fraction == pytest.approx(0.2)


def test_whole_sample_latency_delays_the_commands():
    y = {"a1": noise(), "f": noise(seed=4)}
    prompt = controller().run(y).commands["u"]
    late = controller(latency=3e-3).run(y).commands["u"]
    np.testing.assert_array_equal(late[:3], 0.0)
    np.testing.assert_array_equal(late[3:], prompt[:-3])


def test_run_is_step_by_step():
    """The record runner and the sample-by-sample runtime agree, through a trip and a continuation."""
    adc = {"a1": Converter(4.0, 12), "f": Converter(4.0, 16)}
    kwargs = dict(adc=adc, dac={"u": Converter(30.0, 12)}, latency=2e-3, limits={"f": 2.5})
    y = np.column_stack([noise(), noise(seed=4)])
    stepped_controller = controller(**kwargs)
    stepped = np.array([stepped_controller.step(row) for row in y])
    whole = controller(**kwargs)
    first = whole.run({"a1": y[:700, 0], "f": y[:700, 1]})
    second = whole.run({"a1": y[700:, 0], "f": y[700:, 1]}, reset=False)
    together = np.concatenate([first.commands["u"], second.commands["u"]])
    np.testing.assert_allclose(together, stepped[:, 0], rtol=0, atol=1e-12)
    assert whole.monitor.events == stepped_controller.monitor.events and whole.monitor.events
    for name in ("a1", "f"):
        assert whole.monitor.rms[name] == pytest.approx(stepped_controller.monitor.rms[name], rel=1e-12)
        assert whole.monitor.std[name] == pytest.approx(stepped_controller.monitor.std[name], rel=1e-9)
    np.testing.assert_allclose(whole.state, stepped_controller.state, rtol=1e-12)


def test_force_past_its_limit_zeroes_the_command_and_records_the_event():
    y = {"a1": noise(rms=0.5), "f": 0.2 * np.sin(2 * np.pi * 3.0 * np.arange(2000) / FS)}
    breach = 1234
    y["f"][breach] = 1.5  # one sample past the limit
    free = controller().run(y)
    limited = controller(limits={"f": 1.0})
    run = limited.run(y)
    u = run.commands["u"]
    np.testing.assert_array_equal(u[:breach], free.commands["u"][:breach])
    assert u[breach - 1] != 0.0
    np.testing.assert_array_equal(u[breach:], 0.0)  # zero from the breach on: latched
    assert run.tripped_at == breach and len(run.events) == 1
    event = run.events[0]
    assert (event.sample, event.channel, event.value, event.limit, event.reason) == (breach, "f", 1.5, 1.0, LIMIT)
    assert event.time == pytest.approx(breach / FS)
    assert limited.tripped
    # step by step: the command on the next sample after the breach is zero as well
    stepping = controller(limits={"f": 1.0})
    out = [stepping.step([y["a1"][k], y["f"][k]])[0] for k in range(breach + 2)]
    assert out[breach - 1] != 0.0 and out[breach] == 0.0 and out[breach + 1] == 0.0
    assert stepping.monitor.events == list(run.events)


def test_command_that_would_saturate_the_dac_zeroes_it():
    y = {"a1": noise(rms=0.2), "f": np.zeros(2000)}
    free = controller().run(y).commands["u"]
    span = 0.8 * np.max(np.abs(free))
    first = int(np.flatnonzero(np.abs(free) > span)[0])
    digital = controller(dac={"u": Converter(span)})  # ideal D/A: saturates beyond its span only
    run = digital.run(y)
    u = run.commands["u"]
    np.testing.assert_array_equal(u[:first], free[:first])
    np.testing.assert_array_equal(u[first:], 0.0)
    (event,) = run.events
    assert (event.sample, event.channel, event.reason, event.limit) == (first, "u", SATURATION, span)
    assert event.value == pytest.approx(free[first], rel=1e-12)


def test_shut_off_clears_the_latency_pipe_and_rearm_resumes():
    y = {"a1": noise(rms=0.5), "f": np.zeros(2000)}
    y["f"][500] = 9.0
    digital = controller(latency=5e-3, limits={"f": 1.0})
    u = digital.run(y).commands["u"]
    assert np.any(u[400:500] != 0.0)
    np.testing.assert_array_equal(u[500:], 0.0)  # nothing computed before the breach leaks out later
    digital.monitor.rearm()
    resumed = digital.run({"a1": y["a1"][:50], "f": np.zeros(50)}, reset=False).commands["u"]
    np.testing.assert_array_equal(resumed[:5], 0.0)  # the pipe refills first
    assert np.any(resumed[5:] != 0.0) and len(digital.monitor.events) == 1


def test_running_rms_and_std():
    values = np.column_stack([noise(rms=2.0) + 1.0, noise(seed=9)])
    monitor = SupervisoryMonitor(["a1", "f"], period=1 / FS)
    for k, row in enumerate(values[:300]):
        monitor.observe(k, row)
    monitor.accumulate(values[300:])
    assert monitor.rms["a1"] == pytest.approx(np.sqrt(np.mean(values[:, 0] ** 2)), rel=1e-12)
    assert monitor.std["a1"] == pytest.approx(np.std(values[:, 0]), rel=1e-10)
    assert monitor.std["f"] == pytest.approx(np.std(values[:, 1]), rel=1e-10)


def test_anti_aliasing_filters_act_before_sampling():
    """At a fine analog rate a 450 Hz tone is removed by a 200 Hz filter before sampling; without the
    filter it reaches the controller."""
    fine = 10 * FS
    t = np.arange(20000) / fine
    tone = np.sin(2 * np.pi * 450.0 * t)
    filtered = controller(antialias=AntiAliasFilter(200.0)).run({"a1": tone, "f": np.zeros_like(t)}, analog_fs=fine)
    raw = controller().run({"a1": tone, "f": np.zeros_like(t)}, analog_fs=fine)
    settled = slice(1000, None)  # after the filter's start-up transient
    assert np.std(filtered.measurements["a1"][settled]) < 1e-3 * np.std(raw.measurements["a1"][settled])
    assert raw.rms["a1"] > 0.5


def test_inputs_are_validated():
    with pytest.raises(InputError) as error:
        controller(limits={"x9": 1.0})
    assert error.value.field == "limits"
    with pytest.raises(InputError) as error:
        controller(adc={"a1": 3.0})
    assert error.value.field == "adc.a1"
    with pytest.raises(InputError) as error:
        controller(latency=-1.0)
    assert error.value.field == "latency"
    with pytest.raises(InputError) as error:
        controller().step([1.0])
    assert error.value.field == "y"
    with pytest.raises(InputError) as error:
        controller().run({"a1": np.zeros(10)})
    assert error.value.field == "measurements"
    with pytest.raises(InputError) as error:
        controller().run({"a1": np.zeros(10), "f": np.zeros(10)}, analog_fs=1500.0)
    assert error.value.field == "analog_fs"
    system = ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["a1"], outputs=["u"])
    with pytest.raises(InputError) as error:
        DigitalController(system)
    assert error.value.field == "fs"
    with pytest.raises(InputError) as error:
        DigitalController(ct.ss(system.A, system.B, system.C, system.D, 0.01), fs=FS)
    assert error.value.field == "fs"


def test_zero_order_hold_samples_the_design_exactly():
    """method="zoh": A = e^{A_c T}, the continuous design kept; the default is Tustin's."""
    zoh = controller(method="zoh")
    sampled = ct.c2d(zoh.continuous, 1 / FS, method="zoh")
    np.testing.assert_array_equal(zoh.A, np.asarray(sampled.A))
    np.testing.assert_array_equal(zoh.B, np.asarray(sampled.B))
    assert zoh.A[0, 0] == pytest.approx(np.exp(-2 * np.pi * 20.0 / FS), rel=1e-12)
    assert controller().method == "tustin" and controller().A[0, 0] != zoh.A[0, 0]


@pytest.mark.parametrize("change, field", [(dict(method="euler"), "method"),
                                           (dict(method="zoh", prewarp_hz=10.0), "prewarp_hz")])
def test_sampling_methods_are_validated(change, field):
    with pytest.raises(InputError) as error:
        controller(**change)
    assert error.value.field == field


@pytest.mark.parametrize("hardware", [dict(latency=1e-4), dict(limits={"f": 10.0}),
                                      dict(antialias=AntiAliasFilter(100.0)),
                                      dict(adc=SEED_BOARD.converters({"a1": 10.0}, {})[0])])
def test_a_loop_of_matrices_only_refuses_a_controller_with_hardware(hardware):
    assert not controller().has_hardware and matrices_only(controller()).fs == FS
    with pytest.raises(InputError) as error:
        matrices_only(controller(**hardware), "control")
    assert controller(**hardware).has_hardware and error.value.field == "control"
    with pytest.raises(InputError) as error:
        matrices_only("not a controller")
    assert error.value.field == "controller"
