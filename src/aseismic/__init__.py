"""aseismic: seismic structural control with acceleration feedback.

``import aseismic as asc`` gives the toolkit's public names: structures and devices, actuators,
semi-active laws, H2/LQG design, identification, the digital controller, the closed-loop simulator,
excitation, measurement, file formats and the virtual laboratory. They are loaded on first use, so
that ``import aseismic`` alone imports none of numba, scipy, python-control or matplotlib and the
``aseismic`` command starts fast.

Examples
--------
>>> import aseismic as asc
>>> building = asc.ShearBuilding(mass=[1000.0], damping=[[0.0]], stiffness=[[1.0e6]])  # kg, N·s/m, N/m
>>> round(float(building.natural_frequencies_hz()[0]), 3)
5.033
"""

# Nothing is imported here: the ``aseismic`` command installs its interrupt handler in aseismic.cli,
# after this module has run, and an import here (importlib alone is ~10 imports) was a window in
# which Ctrl-C left a traceback through this file.

_PUBLIC = {
    "aseismic.errors": ["AseismicError", "InputError", "InputTypeError", "DesignError", "IdentificationError",
                        "SimulationError"],
    "aseismic.measured": ["TestRecord"],
    "aseismic.structures": ["BilinearStory", "BoucWenStory", "LinearStructure", "RayleighDamping", "ShearBuilding",
                            "ground_influence", "hysteretic_energy", "story_stiffness"],
    "aseismic.devices": ["BilinearParameters", "BinghamParameters", "BoucWenParameters", "DamperModel",
                         "GamotaFiliskoParameters", "GeneralizedParameters", "ModifiedBoucWenParameters", "Motion",
                         "PrescribedResult",
                         "simulate_prescribed", "sinusoid", "stable_step"],
    "aseismic.actuators": ["ClosedLoopActuator", "ForceLaw", "HydraulicActuator", "MassDriver", "Mechanism",
                           "Tendons", "active_bracing", "building_alone", "csi_models", "dc_force_gain"],
    "aseismic.semiactive": ["ClippedOptimal", "CommandLaw", "ConstantVoltage", "DissipativeSwitch",
                            "ModulatedFriction", "PrescribedCommand"],
    "aseismic.design": ["AuthorityMatch", "DesignPlant", "H2Design", "H2Problem", "LQGDesign", "LoopGain", "Modes",
                        "RecordMeasures", "ResponseHistory", "close_loop", "covariance", "evaluation_criteria",
                        "h2_design", "is_stable", "loop_gain", "lqg_controller", "match_authority", "max_real_pole",
                        "modal_properties", "rms_response"],
    "aseismic.identify": ["ColumnFit", "CsiOption", "DamperFit", "DamperTest", "ErrorNorms", "LinearIdentification",
                          "balanced_reduction", "controller_canonical", "damper_norms", "default_bounds",
                          "error_norms", "fit_column", "fit_damper", "force_ratio", "frequency_response",
                          "identify_linear", "predict", "refit", "response_errors", "stack", "structure_poles",
                          "weighted_error"],
    "aseismic.digital": ["ClosedLoopRun", "ControllerRun", "Converter", "ConverterTable", "DigitalController",
                         "DiscretePlant", "DspBoard", "Event", "LoopGainTest", "SupervisoryMonitor", "convert_values",
                         "experimental_loop_gain", "export_c", "run_closed_loop", "tustin"],
    "aseismic.simulation": ["CommandDriver", "PlacedDevice", "Response", "energy_balance", "modal_response", "simulate",
                            "step_for_rate"],
    "aseismic.excitation": ["GroundMotion", "band_limited_white_noise", "el_centro", "kanai_tajimi",
                            "kanai_tajimi_spectrum", "load_record"],
    "aseismic.measure": ["AntiAliasFilter", "FrequencyResponse", "acquire", "dynamic_range_db", "estimate_transfer",
                         "hold_factor", "quantize", "segment_length", "without_hold"],
    "aseismic.io": ["Channel", "ChannelMap", "FrfTable", "read_channel_map", "read_damper_csv", "read_drive",
                    "read_frf_table", "read_matrix", "read_model", "read_table", "read_test", "read_tests",
                    "write_drive",
                    "write_frf_table", "write_frf_uff", "write_model", "write_table", "write_tests"],
    "aseismic.presets": ["LazyFactory", "PresetRegistry"],
    "aseismic.lab": ["csi_bracing_plant", "damper_test", "periodic_response", "random_command", "random_motion",
                     "scaled_motion", "shake_table_test", "triangle_motion"],
}
_HOME = {name: module for module, names in _PUBLIC.items() for name in names}

__all__ = sorted(_HOME)


def __getattr__(name: str):
    """A public name, imported from its module on first use (and ``__version__``, read from the
    installed metadata: importing ``importlib.metadata`` is most of a bare import's time, and the
    ``aseismic`` command's start-up is short so that an interrupt during it finds the command's
    handler already installed)."""
    if name == "__version__":
        value = _version()
    elif name in _HOME:
        from importlib import import_module

        value = getattr(import_module(_HOME[name]), name)
    else:
        raise AttributeError(f"module 'aseismic' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("aseismic")
    except PackageNotFoundError:  # running from a source tree that is not installed
        return "0.0.0+unknown"
