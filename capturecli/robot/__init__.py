"""The robot: the dual UR5 the stages run on (ur5.py, mjcf.py, model.py, scene.py, ik.py, grasp.py) and robots as
data (docs/robots.md: description.py, source.py, kinematics.py, physics.py, loader.py, summary.py): a robot file
names a MJCF or URDF model and what of it the tool drives, and pinocchio's and MuJoCo's models are built from
that one file. Phase 2 of issue 12 moves the stages onto the robot files."""
