"""The robot-side stack: it sees only sensor streams and beliefs, never simulator truth.

:mod:`~pushcli.robot.base` is the protocol every stack implements (:class:`~pushcli.robot.base.RobotStack`),
so the same code runs online in a trial and offline on a recorded log: the programs
(:mod:`~pushcli.robot.programs`: explore, push, a scripted path, prediction), the predictors
(:mod:`~pushcli.robot.predict`), the push controller (:mod:`~pushcli.robot.control`), the
estimators and the fit of recorded pushes.
"""
