"""End-effector degrees of freedom of a task, in the alpha-T-beta-R notation."""

from __future__ import annotations

import enum

from .errors import ConfigError

# twist components in the order (vx, vy, vz, wx, wy, wz), world frame
_MASKS = {"2T1R": "110001", "3T1R": "111001", "3T3R": "111111"}


class TaskDoF(enum.Enum):
    PLANAR = "2T1R"
    SCHOENFLIES = "3T1R"
    GENERAL = "3T3R"

    @classmethod
    def parse(cls, text: str, where: str = "dof") -> "TaskDoF":
        try:
            return cls(str(text).strip().upper())
        except ValueError:
            raise ConfigError(f"{where}: unknown DoF {text!r}; expected one of "
                              f"{', '.join(m.value for m in cls)}") from None

    @property
    def mask(self) -> str:
        """0/1 mask over (vx vy vz wx wy wz), e.g. '111001'."""
        return _MASKS[self.value]

    @property
    def indices(self) -> tuple[int, ...]:
        return tuple(i for i, c in enumerate(self.mask) if c == "1")

    @property
    def n_joints(self) -> int:
        """Joints of a non-redundant chain for this task."""
        return self.mask.count("1")

    @property
    def n_translations(self) -> int:
        return self.mask[:3].count("1")

    @property
    def n_rotations(self) -> int:
        return self.mask[3:].count("1")
