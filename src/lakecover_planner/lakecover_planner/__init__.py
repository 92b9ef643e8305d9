"""Depth-sensitive lakebed coverage planning for an autonomous surface vehicle."""
