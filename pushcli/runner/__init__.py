"""Orchestration, no math: a command's job on a trial (:mod:`~pushcli.runner.job`) in the simulator
(:mod:`~pushcli.runner.trial`) or on a recording (:mod:`~pushcli.runner.playback`); the commands' own
modules (simulate, predict, push, explore, replay, fit, import); offline analysis of logs."""
