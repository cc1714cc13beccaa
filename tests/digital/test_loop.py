"""The compiled closed loop against the sample-by-sample runtime (``step_values``) around random small
plants: quantized converters, a latency pipe, a limit and a D/A saturation that trip mid-run, a
diverging loop, no controller, and bad inputs."""

import control as ct
import numpy as np
import pytest

from aseismic.digital import (
    LIMIT,
    SATURATION,
    Converter,
    DigitalController,
    DiscretePlant,
    convert_values,
    run_closed_loop,
)
from aseismic.errors import InputError, SimulationError

FS = 1000.0
STATES, EXOGENOUS, INPUTS, COMMANDS, OUTPUTS = 4, 2, 2, 2, 3
SAMPLES = 1500
GAINS = np.array([1.0, 2.0])  # from y to what the DSP reads
FIELDS = ("a", "bw", "bh", "bu", "cy", "dyw", "dyh", "co", "dow", "doh", "dou")


def random_plant(seed=1, feedback=0.02, radius=0.95):
    """A random plant of the sizes above, ``a`` of spectral ``radius``; ``feedback`` scales the paths
    of the commands (held and new) into the state and of the held one into the controller's inputs."""
    rng = np.random.default_rng(seed)

    def random(rows, columns, scale=1.0):
        return scale * rng.normal(size=(rows, columns))

    a = random(STATES, STATES)
    return DiscretePlant(radius / np.max(np.abs(np.linalg.eigvals(a))) * a, random(STATES, EXOGENOUS),
                         random(STATES, COMMANDS, feedback), random(STATES, COMMANDS, feedback),
                         random(INPUTS, STATES), random(INPUTS, EXOGENOUS), random(INPUTS, COMMANDS, feedback),
                         random(OUTPUTS, STATES), random(OUTPUTS, EXOGENOUS), random(OUTPUTS, COMMANDS),
                         random(OUTPUTS, COMMANDS))


def random_controller(seed=2, delay_samples=1, adc_bits=(16, 12), dac_bits=(12, 16), dac_span=40.0, limits=None):
    """A stable random two-state discrete controller reading y0, y1, commanding u0, u1 (bits None:
    no converters)."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(2, 2))
    a *= 0.8 / np.max(np.abs(np.linalg.eigvals(a)))
    system = ct.ss(a, rng.normal(size=(2, INPUTS)), rng.normal(size=(COMMANDS, 2)),
                   0.5 * rng.normal(size=(COMMANDS, INPUTS)), 1 / FS, inputs=["y0", "y1"], outputs=["u0", "u1"])
    adc = {} if adc_bits is None else {f"y{i}": Converter(15.0, bits) for i, bits in enumerate(adc_bits)}
    dac = {} if dac_bits is None else {f"u{j}": Converter(dac_span, bits) for j, bits in enumerate(dac_bits)}
    return DigitalController(system, adc=adc, dac=dac, latency=delay_samples / FS, limits=limits)


def exogenous(seed=3):
    return np.random.default_rng(seed).normal(size=(SAMPLES, EXOGENOUS))


def reference(controller, plant, w, gains):
    """The loop of :mod:`aseismic.digital.loop` in Python, one ``step_values`` per sample."""
    controller.reset()
    adc = controller.arrays().adc
    z, held = np.zeros(STATES), np.zeros(COMMANDS)
    commands, outputs, converted = [], [], []
    for row in w:
        y = plant.cy @ z + plant.dyw @ row + plant.dyh @ held
        converted.append(convert_values(gains * y, adc)[0])
        u = controller.step_values(gains * y)
        if not np.all(np.isfinite(u)) or np.max(np.abs(u)) > 1e6:
            raise SimulationError(f"the closed loop diverged at t = {len(commands) / FS:.3f} s: a command or the "
                                  "plant's state became non-finite or too large", field="controller")
        commands.append(u)
        outputs.append(plant.co @ z + plant.dow @ row + plant.doh @ held + plant.dou @ u)
        z = plant.a @ z + plant.bw @ row + plant.bh @ held + plant.bu @ u
        held = u
    return np.array(commands), np.array(outputs), np.array(converted)


def assert_same_run(controller, plant, w, gains=GAINS):
    """The compiled run equals the reference, and both controllers carry on alike."""
    run = run_closed_loop(controller, plant, w, gains)
    stepped = twin(controller)
    commands, outputs, converted = reference(stepped, plant, w, gains)
    scale = np.max(np.abs(outputs))
    np.testing.assert_allclose(run.commands, commands, rtol=1e-12, atol=1e-12 * np.max(np.abs(commands)))
    np.testing.assert_allclose(run.outputs, outputs, rtol=1e-12, atol=1e-12 * scale)
    np.testing.assert_allclose(run.converted, converted, rtol=1e-12, atol=1e-12 * np.max(np.abs(converted)))
    assert len(run.events) == len(stepped.monitor.events)
    for event, expected in zip(run.events, stepped.monitor.events):
        assert (event.sample, event.channel, event.limit, event.reason) == (expected.sample, expected.channel,
                                                                            expected.limit, expected.reason)
        assert event.value == pytest.approx(expected.value, rel=1e-12)
    assert run.events == tuple(controller.monitor.events)
    assert controller.sample == stepped.sample == SAMPLES and controller.tripped == stepped.tripped
    for name in controller.inputs:
        assert controller.monitor.rms[name] == pytest.approx(stepped.monitor.rms[name], rel=1e-12)
    np.testing.assert_allclose(controller.state, stepped.state, rtol=1e-12, atol=1e-12)
    for row in np.random.default_rng(9).normal(size=(4, INPUTS)):  # the latency pipe carries on alike
        np.testing.assert_allclose(controller.step(row), stepped.step(row), rtol=1e-12, atol=1e-12)
    return run, commands


def twin(controller):
    """A second controller with the same system and hardware (its own runtime)."""
    return DigitalController(controller.system, adc=dict(zip(controller.inputs, controller.adc)),
                             dac=dict(zip(controller.outputs, controller.dac)), latency=controller.latency,
                             limits=controller.monitor.limits)


@pytest.mark.parametrize("delay_samples", [0, 1, 2])
def test_quantized_loop_with_a_latency_pipe_is_step_values(delay_samples):
    run, commands = assert_same_run(random_controller(delay_samples=delay_samples), random_plant(), exogenous())
    assert run.tripped_at is None and not run.events
    assert np.all(commands[:delay_samples] == 0.0) and np.any(commands[delay_samples] != 0.0)
    assert np.unique(np.round(commands[:, 0] / Converter(40.0, 12).step, 6)).size > 20  # quantized, and busy


def test_a_limit_breach_mid_run_trips_the_loop_as_step_values_does():
    plant, w = random_plant(), exogenous()
    free = run_closed_loop(random_controller(), plant, w, GAINS)
    assert free.tripped_at is None
    limit = 0.9 * np.max(np.abs(free.converted[:, 1]))
    expected = int(np.flatnonzero(np.abs(free.converted[:, 1]) > limit)[0])
    assert 50 < expected < SAMPLES - 50
    run, _ = assert_same_run(random_controller(limits={"y1": limit}), plant, w)
    assert run.tripped_at == expected
    (event,) = run.events
    assert (event.sample, event.channel, event.reason) == (expected, "y1", LIMIT)
    np.testing.assert_array_equal(run.commands[expected:], 0.0)
    assert np.any(run.commands[expected - 1] != 0.0)


def test_a_saturating_command_trips_the_loop_as_step_values_does():
    plant, w = random_plant(), exogenous()
    free = run_closed_loop(random_controller(delay_samples=2, dac_bits=(None, None)), plant, w, GAINS)
    assert free.tripped_at is None
    span = 0.8 * np.max(np.abs(free.commands[:, 0]))
    run, _ = assert_same_run(random_controller(delay_samples=2, dac_span=span, dac_bits=(None, None)), plant, w)
    assert run.tripped_at is not None and run.events[0].reason == SATURATION
    np.testing.assert_array_equal(run.commands[run.tripped_at:], 0.0)


def test_a_diverging_loop_raises_at_the_sample_step_values_diverges():
    plant, w = random_plant(radius=1.02), exogenous()
    with pytest.raises(SimulationError) as expected:
        reference(random_controller(adc_bits=None, dac_bits=None), plant, w, 1.0)
    with pytest.raises(SimulationError) as found:
        run_closed_loop(random_controller(adc_bits=None, dac_bits=None), plant, w)
    assert found.value.message == expected.value.message and found.value.field == "controller"


def test_an_unstable_plant_without_a_controller_raises_at_the_sample_its_state_passes_the_limit():
    """Its command stays zero, so only the plant's state can tell (issue 24: a run never returns a
    state of 1e307): the loop stops at the first sample whose state is beyond DIVERGENCE_LIMIT."""
    from aseismic._validate import DIVERGENCE_LIMIT

    plant, w = random_plant(radius=1.5), exogenous()
    z, first = np.zeros(STATES), None
    for k, row in enumerate(w):
        z = plant.a @ z + plant.bw @ row
        if first is None and not np.all(np.abs(z) <= DIVERGENCE_LIMIT):
            first = k + 1
    assert first is not None and first < SAMPLES
    with pytest.raises(SimulationError) as error:
        run_closed_loop(None, plant, w)
    assert error.value.field == "controller" and f"at sample {first}:" in error.value.message


def test_without_a_controller_the_command_is_zero():
    plant, w = random_plant(), exogenous()
    run = run_closed_loop(None, plant, w)
    z, outputs = np.zeros(STATES), []
    for row in w:
        outputs.append(plant.co @ z + plant.dow @ row)
        z = plant.a @ z + plant.bw @ row
    np.testing.assert_array_equal(run.commands, 0.0)
    np.testing.assert_allclose(run.outputs, outputs, rtol=1e-12, atol=1e-12 * np.max(np.abs(outputs)))


def test_bad_inputs_name_the_field():
    plant = random_plant()
    matrices = {field: getattr(plant, field) for field in FIELDS}
    with pytest.raises(InputError) as error:
        DiscretePlant(**{**matrices, "bu": np.zeros((STATES, COMMANDS + 1))})
    assert error.value.field == "bu"
    with pytest.raises(InputError) as error:
        DiscretePlant(**{**matrices, "a": np.full((STATES, STATES), np.nan)})
    assert error.value.field == "a"
    with pytest.raises(InputError) as error:
        DiscretePlant(**{**matrices, "co": np.zeros(STATES)})
    assert error.value.field == "co"
    controller = random_controller()
    one_output = DigitalController(ct.ss([[0.5]], [[1.0, 1.0]], [[1.0]], [[0.0, 0.0]], 1 / FS, inputs=["y0", "y1"],
                                         outputs=["u"]))
    bad_calls = {"plant": (controller, matrices, exogenous(), None),
                 "exogenous": (controller, plant, exogenous()[:, :1], None),
                 "gains": (controller, plant, exogenous(), [1.0]),
                 "controller": (one_output, plant, exogenous(), None)}
    for field, arguments in bad_calls.items():
        with pytest.raises(InputError) as error:
            run_closed_loop(*arguments)
        assert error.value.field == field
