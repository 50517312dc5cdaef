"""Tool-point accuracy: gear torsion, link-tube compliance and encoder error (docs/drivetrain.md).

The model is linear in what changes between drive-train designs, so loop 3 evaluates a whole
population at once: the gear twist is an elementwise map of the joint torques, the tool error
of the gears one batched product with J(t), and each tube's tip twist its load wrenches scaled
by two scalars (1 / (E A), 1 / (E I); torsion 1 / (G J) = (E / 2 G) / (E I) for a round tube).
"""

from .beam import distributed_bases, tip_bases, tip_compliance
from .curve import gear_tangent_stiffness, gear_twist
from .model import Deflection, ToolDeflection, TubeLoad

__all__ = ["distributed_bases", "tip_bases", "tip_compliance", "gear_tangent_stiffness",
           "gear_twist", "Deflection", "ToolDeflection", "TubeLoad"]
