# Talos (PAL Robotics) from the installed example-robot-data package; LIPM parameters
# (mass, CoM height, sigma) are DERIVED from this model by wholebody.body.model.RobotModel,
# not typed in here. Only the description choices live in this file.
name: talos
package: example-robot-data          # package:// root of the mesh paths
robot_dir: robots/talos_data         # inside share/example-robot-data
urdf: talos_reduced_box.urdf         # box feet 0.21 x 0.13 m: clean contacts (talos_full_v2 adds gripper joints)
srdf: talos.srdf                     # holds the half_sitting reference configuration
reference_posture: half_sitting
sole_frames: {left: left_sole_link, right: right_sole_link}
foot_links: {left: leg_left_6_link, right: leg_right_6_link}      # carry the box collision geometry
ankle_joints: {left: leg_left_6_joint, right: leg_right_6_joint}  # F/T sensors in the simulator
trunk_frame: torso_2_link
# sigma_x, sigma_y = half the foot length / width minus this margin: the reference ZMP
# sits under the ankle, so an error of sigma keeps the ZMP at least this far inside one foot
# (the paper's Table I leaves 5 mm / 10 mm for its 0.23 x 0.14 m feet).
sigma_safety_margin_m: 0.01
dt_s: 0.001
