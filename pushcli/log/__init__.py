"""Run logs: MCAP files of JSON messages (docs/log.md#log-files); the only place that imports mcap."""
