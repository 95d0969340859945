"""Robots as data (docs/robots.md): a robot file names a MJCF or URDF model and what of it the tool drives;
the loader builds pinocchio's and MuJoCo's models from that one file. (capturecli/robot/ holds the dual UR5
the stages still run on; phase 2 of issue 12 moves them onto these.)"""
