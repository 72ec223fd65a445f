"""Run the command line: ``python -m pushcli``."""

from pushcli.cli import main

main()
