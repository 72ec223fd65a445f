"""Task programs: what the robot does in a trial, action by action (look, go around, touch, push,
back off), on top of the controllers, predictors and estimators it uses.

- :mod:`~pushcli.robot.tasks.program`: the base of a program on a planar arm (its sensors, its moves);
- :mod:`~pushcli.robot.tasks.explore`: exploration (Sec. V), its record in
  :mod:`~pushcli.robot.tasks.explore_record`;
- :mod:`~pushcli.robot.tasks.push`: pushing to a goal (Sec. VII: pushing point, approach, eq. 23, recovery);
- :mod:`~pushcli.robot.tasks.script`: a scripted finger path (``simulate``, ``predict``).
"""
