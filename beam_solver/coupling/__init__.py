"""Coupling of the beam to the fluid: acceleration of the interface fixed point."""

from .acceleration import (
    ACCELERATORS,
    IQNILS,
    Accelerator,
    AcceleratorStats,
    Aitken,
    ConstantRelaxation,
)

__all__ = [
    "ACCELERATORS",
    "IQNILS",
    "Accelerator",
    "AcceleratorStats",
    "Aitken",
    "ConstantRelaxation",
]
