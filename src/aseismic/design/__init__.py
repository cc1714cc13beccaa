"""Controller design: general H2/LQG (seed 2.3) with weighting filters, the chapter-8 LQG, authority
tuning, closed-loop analysis (interconnection by name, Lyapunov rms, loop gain, modes) and the
benchmark problems' evaluation criteria."""

from aseismic.design.analysis import LoopGain, close_loop, covariance, is_stable, loop_gain, max_real_pole, rms_response
from aseismic.design.authority import AuthorityMatch, match_authority
from aseismic.design.criteria import CRITERIA, RecordMeasures, ResponseHistory, evaluation_criteria
from aseismic.design.h2 import DesignPlant, H2Design, H2Problem, h2_design
from aseismic.design.lqg import DESIRED_FORCE, LQGDesign, lqg_controller
from aseismic.linear_systems import Modes, modal_properties

__all__ = ["CRITERIA", "DESIRED_FORCE", "AuthorityMatch", "DesignPlant", "H2Design", "H2Problem", "LQGDesign",
           "LoopGain", "Modes", "RecordMeasures", "ResponseHistory", "close_loop", "covariance",
           "evaluation_criteria", "h2_design", "is_stable", "loop_gain", "lqg_controller", "match_authority",
           "max_real_pole", "modal_properties", "rms_response"]
