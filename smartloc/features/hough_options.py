"""Options of the Hough gate (kept apart from the numba kernels so registering is cheap)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["HoughOptions"]


class HoughOptions(BaseModel):
    """Options of the Hough feature gate."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    theta_step_deg: float = Field(1.0, gt=0, le=10, description="θ bin width, degrees [G].")
    rho_step_m: float = Field(0.1, gt=0, le=1, description="ρ bin width, metres [G].")
    nms_theta_deg: float = Field(5.0, ge=0, description="Suppression half-window in θ, deg [G].")
    nms_rho_m: float = Field(0.2, ge=0, description="Suppression half-window in ρ, metres [G].")
    threshold_votes: float = Field(
        100.0, gt=0, description="T_H: votes a peak needs at reference_beams beams [G]."
    )
    reference_beams: int = Field(
        361, ge=2, description="Beam count T_H is stated for (180° at 0.5°) [G]."
    )
    scale_with_beams: bool = Field(
        True, description="Scale T_H linearly with the scan's beam count."
    )
    max_range_m: float | None = Field(
        None, gt=0, description="Ignore returns beyond this range, metres (None: the sensor's)."
    )
