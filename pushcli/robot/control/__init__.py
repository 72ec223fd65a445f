"""Pushing an object to a goal pose: the initial pushing point (Fig. 7) and the push controller
(eq. 23). The pushing program that uses them is :mod:`pushcli.robot.programs.push`."""
