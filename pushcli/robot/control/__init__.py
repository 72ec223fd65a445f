"""Pushing an object to a goal pose: the initial pushing point, the push controller (eq. 23) and the
pushing program (approach, push, recovery)."""
