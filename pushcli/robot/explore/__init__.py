"""Exploration: the robot measures weight and friction by acting on the object (paper Sec. V).

:mod:`~pushcli.robot.explore.estimators` holds the pure estimators over recorded sensor arrays;
the actions that record those arrays are built on the trial loop's robot-stack interface.
"""
