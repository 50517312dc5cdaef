"""The CasADi layer: MDH kinematics, Newton-Euler, regressors, base parameters, compiled evaluation.

`build_model(chain)` returns a `ChainModel` with named CasADi SX functions (built once per chain);
`compiled(f)` turns any of them into a fast evaluator over whole trajectories.
"""

from .model import ChainModel, build_model
from .inertia import (PARAM_NAMES, barycentric_to_delta, delta_to_barycentric,
                      delta_names)
from .baseparams import BaseParameters, identify_base_parameters
from .compiled import compiled

__all__ = ["ChainModel", "build_model", "PARAM_NAMES", "barycentric_to_delta",
           "delta_to_barycentric", "delta_names", "BaseParameters",
           "identify_base_parameters", "compiled"]
