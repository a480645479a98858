"""Batched 2-D simulator of Turtlebot3 robots: geometry, kinematics, lidar. Knows no task or RL."""

from mrtanav.sim.config import ArenaConfig, GeometryConfig, LidarConfig, MoverConfig, RobotConfig
from mrtanav.sim.kinematics import unicycle_step, wrap_angle
from mrtanav.sim.lidar import Lidar
from mrtanav.sim.world import Simulator

__all__ = ["ArenaConfig", "GeometryConfig", "Lidar", "LidarConfig", "MoverConfig", "RobotConfig",
           "Simulator", "unicycle_step", "wrap_angle"]
