"""Analysis of simulated activity (rhythm metrics) and, with a body, of gaits."""

from .rhythm import Burst, bursts, phase_lag, rhythm_summary

__all__ = ["Burst", "bursts", "phase_lag", "rhythm_summary"]
