"""Full-body robot description: URDF assets, the model shared by pinocchio, PlaCo and
PyBullet, and the PlaCo whole-body IK wrapper."""

from .assets import RobotAssets, talos_assets
from .model import FootGeometry, RobotModel, load_robot_model

__all__ = ["RobotAssets", "talos_assets", "FootGeometry", "RobotModel", "load_robot_model"]
