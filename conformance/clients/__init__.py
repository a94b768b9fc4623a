"""Implementations that speak the runner's answer protocol (spec/09, spec/11)."""
