"""Tests of the body layer (neurodsl.body)."""
