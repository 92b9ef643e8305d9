"""Whole-boat launch, drive recorder, preflight and deployment for the Jetyak."""
