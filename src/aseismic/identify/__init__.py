"""Identification from measured data.

Linear systems (the seed's section 2.2.1): rational fits with common poles and the CSI option
(``rational``, ``csi``), realization, stacking and balanced reduction (``realize``), the refit of
a reduced model to the measurements (``refit``), the whole procedure (``linear``). MR dampers
(section 7.4): output-error fits of the damper models to prescribed-motion tests (``damper``).
Error norms of eqs. 7.12-7.16 (``error_norms``).
"""

from aseismic.identify.csi import force_ratio, structure_poles
from aseismic.identify.damper import DamperFit, DamperTest, damper_norms, default_bounds, fit_damper, predict
from aseismic.identify.error_norms import ErrorNorms, error_norms
from aseismic.identify.linear import CsiOption, LinearIdentification, identify_linear, response_errors
from aseismic.identify.rational import ColumnFit, fit_column
from aseismic.identify.realize import (
    balanced_reduction,
    controller_canonical,
    frequency_response,
    modal_properties,
    stack,
)
from aseismic.identify.refit import refit, weighted_error

__all__ = [
    "ColumnFit",
    "CsiOption",
    "DamperFit",
    "DamperTest",
    "damper_norms",
    "ErrorNorms",
    "LinearIdentification",
    "balanced_reduction",
    "controller_canonical",
    "default_bounds",
    "error_norms",
    "fit_column",
    "fit_damper",
    "force_ratio",
    "frequency_response",
    "identify_linear",
    "modal_properties",
    "predict",
    "refit",
    "response_errors",
    "stack",
    "structure_poles",
    "weighted_error",
]
