"""Loop 3: drive-train and link-geometry selection on a cached regressor stack."""

from .settings import Objective, Payload, SelectionSettings, parse_objectives
from .space import DesignSpace, design_space
from .evaluate import Evaluation, PopulationEvaluator
from .ga import GAProgress, GAResult, run_ga
from .select import (Design, DesignProblem, DesignResult, design_problem, exhaustive_optimum,
                     select_drivetrain)

__all__ = ["Objective", "Payload", "SelectionSettings", "parse_objectives", "DesignSpace",
           "design_space", "Evaluation", "PopulationEvaluator", "GAProgress", "GAResult",
           "run_ga", "Design", "DesignProblem", "DesignResult", "design_problem",
           "exhaustive_optimum", "select_drivetrain"]
