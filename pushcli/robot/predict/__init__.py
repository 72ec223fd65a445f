"""Prediction: the object's pose between camera frames from the fingertip stream (paper Sec. VI)."""
