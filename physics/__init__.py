"""verlet-tui's physics core: pure Python, standard library only."""

from .metrics import Metrics, measure
from .params import PARAM_SPECS, SPECS_BY_NAME, Params, ParamSpec, unknown_name
from .scenes import SCENES, Scene
from .world import World

__all__ = ["PARAM_SPECS", "SPECS_BY_NAME", "SCENES", "Metrics", "ParamSpec", "Params", "unknown_name", "Scene", "World", "measure"]
