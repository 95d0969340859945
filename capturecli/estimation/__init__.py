"""Estimating the sensed object: sensor models (what the robot measures) and the state estimator."""
