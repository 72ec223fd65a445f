"""Analysis of runs: metrics on arrays (pure) and, in ``plots``, figures (the only matplotlib importer)."""
