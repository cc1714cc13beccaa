"""Controller design: H2/LQG from floor accelerations, authority tuning."""

from aseismic.design.authority import weight_for_target
from aseismic.design.lqg import DESIRED_FORCE, LQGDesign, lqg_controller

__all__ = ["DESIRED_FORCE", "LQGDesign", "lqg_controller", "weight_for_target"]
