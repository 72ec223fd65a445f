"""The simulated world: pymunk physics with per-point table friction, the arm, the sensors.

The only place that imports pymunk. Its friction is physics independent of the paper's
ellipsoid model, so the model can be judged against it.
"""
