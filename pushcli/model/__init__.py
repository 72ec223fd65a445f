"""The paper's model of planar pushing, in pure numpy.

Modules, one concept each: :mod:`~pushcli.model.se2` (planar transforms),
:mod:`~pushcli.model.shapes` (support footprints), :mod:`~pushcli.model.limit_surface`
(eqs. 1-3, 8), :mod:`~pushcli.model.kinematics` (eqs. 6-17, 22), :mod:`~pushcli.model.contact`
(eqs. 18-21), :mod:`~pushcli.model.params` (an object's parameters) and
:mod:`~pushcli.model.arm` (planar arm kinematics). Every physics formula pushcli uses lives here
once; the simulator, the robot-side stack and the tests import it.
"""
