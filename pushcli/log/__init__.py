"""Run logs: MCAP files of JSON messages (DESIGN §5); the only place that imports mcap."""
