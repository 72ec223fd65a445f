"""Sweeps: many trials from one YAML, run in local processes or on a Dask cluster, recorded, reported.

- :mod:`~pushcli.sweep.plan`: the trials a sweep config stands for (its draws, checked);
- :mod:`~pushcli.sweep.run`: ``pushcli sweep``, planning, running and recording them (resumable);
- :mod:`~pushcli.sweep.executors`: where they run (a process pool, or Dask);
- :mod:`~pushcli.sweep.worker`: one trial as a worker runs it (a worker imports only this);
- :mod:`~pushcli.sweep.results`: the sweep's folder, its ``results.csv`` and ``sweep.json``;
- :mod:`~pushcli.sweep.report`: ``pushcli report``, success rates and error quantiles per varied value.

A sweep runs trials through :mod:`pushcli.runner`'s commands; nothing below it imports this package.
"""
