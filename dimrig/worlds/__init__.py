"""The worlds that stand in for the real robot and object (the "simulator as a black box").

Each world has the interface of the design: rest_points, edges, grasped, dofs,
sense_points(), gripper_poses(), closest(g), move_grippers(qdot), grasp(g, indices) and
release(g). Only this package and the visualisation import a simulator or a viewer.
"""

from .cloth import BulletCloth
from .planar import PlanarRope, SimulationError
from .rope import BulletRope

__all__ = ["BulletCloth", "BulletRope", "PlanarRope", "SimulationError"]
