"""The options of ``acc rank``, checked by one pydantic model: each bound and default is
stated once, and a bad value is refused naming its option."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .rank import PAPER_COVERAGES, PAPER_X_MID

__all__ = ["RankOptions", "option_errors"]

Finite = Annotated[float, Field(allow_inf_nan=False)]
PositiveFinite = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]


class RankOptions(BaseModel):
    """What ``acc rank`` takes besides the record: circuit constants (None: from the
    npz), the ranges of each study and the limit-cycle test."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    study: Literal["tip", "length", "free"]
    clamp_x: Finite | None = None
    theta: Finite | None = None
    capacitance: PositiveFinite | None = None
    resistance: PositiveFinite | None = None
    length: PositiveFinite = 0.1
    x_mid: list[Finite] = Field(default_factory=lambda: list(PAPER_X_MID), min_length=1)
    coverage: list[Annotated[float, Field(gt=0.0, le=100.0, allow_inf_nan=False)]] = Field(
        default_factory=lambda: list(PAPER_COVERAGES), min_length=1
    )
    min_length: PositiveFinite = 0.05
    rtol: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.02
    min_periods: Annotated[int, Field(ge=1)] = 3


def option_errors(exc: ValidationError) -> list[str]:
    """One line per refused option: ``--rtol: Input should be less than 1 (got '2')``."""
    lines = []
    for err in exc.errors():
        name = str(err["loc"][0])
        lines.append(f"--{name.replace('_', '-')}: {err['msg']} (got {err.get('input')!r})")
    return lines
