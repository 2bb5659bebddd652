"""The robot's posture: the variable-length arc model, the serpenoid gait, backbone curves.

Following Kanada et al. (IEEE RA-L 2025, "Modeling and Control"), the body is N circular
arcs of variable lengths:

- :mod:`~wptskin.posture.arc_model`: motor displacements d <-> segment lengths and angles
  (L_i, theta_i), both ways, and the sidelines;
- :mod:`~wptskin.posture.backbone`: :class:`ArcChain`, the centreline with exact frames,
  on which coils are placed;
- :mod:`~wptskin.posture.serpenoid`: the serpenoid curve, its arc approximation and the
  motor trajectories of serpentine locomotion;
- :mod:`~wptskin.posture.fitting`: how well the arc chain fits the serpenoid, and the
  paper's fitting study;
- :mod:`~wptskin.posture.obstacle`: obstacle-aided locomotion (a held shape moving
  rearward, with resets);
- :mod:`~wptskin.posture.shapes`: straight, C and S postures and the gait posture.

All quantities are SI (m, rad, s). The package uses numpy and scipy only.
"""

from wptskin.posture.arc_model import (
    arcs_from_displacements,
    arcs_from_sidelines,
    displacements_from_arcs,
    sidelines,
    sidelines_from_arcs,
)
from wptskin.posture.backbone import ArcChain, chain_points
from wptskin.posture.fitting import FittingStudy, cycle_rmse, fitting_rmse, fitting_study
from wptskin.posture.obstacle import ObstacleSequence, obstacle_sequence, obstacle_velocities
from wptskin.posture.serpenoid import (
    motor_trajectories,
    segment_angles,
    segment_angles_paper,
    serpenoid_curvature,
    serpenoid_heading,
    serpenoid_points,
    winding_angle,
)
from wptskin.posture.shapes import arc_chain, c_shape, gait_posture, s_shape, straight

__all__ = [
    "ArcChain",
    "chain_points",
    "arcs_from_displacements",
    "displacements_from_arcs",
    "sidelines",
    "sidelines_from_arcs",
    "arcs_from_sidelines",
    "serpenoid_curvature",
    "winding_angle",
    "segment_angles",
    "segment_angles_paper",
    "gait_posture",
    "motor_trajectories",
    "serpenoid_heading",
    "serpenoid_points",
    "fitting_rmse",
    "cycle_rmse",
    "FittingStudy",
    "fitting_study",
    "obstacle_velocities",
    "obstacle_sequence",
    "ObstacleSequence",
    "straight",
    "c_shape",
    "s_shape",
    "arc_chain",
]
