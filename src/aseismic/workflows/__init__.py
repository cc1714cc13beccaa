"""Workflows driven by configuration files."""
