"""srwnn: design, verify and export SRWNN adaptive backstepping controllers.

The reference design is the controller of the ICROS journal paper (2007): a self-recurrent
wavelet neural network observes the unknown part of an AUV's yaw dynamics and an adaptive
backstepping law steers the vehicle.
"""

from importlib.metadata import PackageNotFoundError, version

from srwnn.numeric.initial import initial_weights
from srwnn.symbolic.controller import controller_rates_function, controller_step_function
from srwnn.symbolic.params import ControllerParams
from srwnn.symbolic.plant import Plant, YawModel, remus_yaw_model, split_plant
from srwnn.symbolic.scenarios import Scenario, get_scenario, paper_scenario
from srwnn.symbolic.wavelet_network import ParameterLayout, srwnn_function

try:
    __version__ = version("srwnn")
except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
    __version__ = "0.0.0"

__all__ = [
    "ControllerParams",
    "ParameterLayout",
    "Plant",
    "Scenario",
    "YawModel",
    "__version__",
    "controller_rates_function",
    "controller_step_function",
    "get_scenario",
    "initial_weights",
    "paper_scenario",
    "remus_yaw_model",
    "split_plant",
    "srwnn_function",
]
