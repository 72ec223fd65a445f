"""Robot programs: what the robot does in a trial, action by action (look, go around, touch, push,
back off), on top of the controllers, predictors and estimators it uses.

- :mod:`~pushcli.robot.programs.program`: the base of a program on a planar arm (its sensors, its moves);
- :mod:`~pushcli.robot.programs.explore`: exploration (Sec. V), its record in
  :mod:`~pushcli.robot.programs.explore_record`;
- :mod:`~pushcli.robot.programs.push`: pushing to a goal (Sec. VII: pushing point, approach, eq. 23, recovery);
- :mod:`~pushcli.robot.programs.script`: a scripted finger path (``simulate``, ``predict``).
- :mod:`~pushcli.robot.programs.predict`: a predictor running beside a scripted path, or alone on a recording.
"""
