"""Orchestration, no math: run a trial, and (later) replay a log and run sweeps."""
