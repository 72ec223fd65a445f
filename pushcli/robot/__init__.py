"""The robot-side stack: it sees only sensor streams and beliefs, never simulator truth.

Every controller here implements :class:`~pushcli.robot.base.RobotStack`, so the same code runs
online in a trial and offline on a recorded log.
"""
