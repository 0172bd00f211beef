"""Shared plumbing of the gear test-rig workflow: config validation, atomic output, CLI."""
