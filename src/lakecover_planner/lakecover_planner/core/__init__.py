"""ROS-free planning core: bathymetry in, a covering plan out.

Shared by every mode: ``bathymetry`` (grids in), ``survey`` (what must be seen, footprints),
``coverage`` (what a plan sees), ``route``/``passage`` (ordering and water legs), ``navmap``,
``samples`` and ``planner`` (the pipeline). Placement families live in sub-packages, one
per ``mode``: ``stations`` (stop-and-look sensing stations) and ``lines`` (survey lines
logged on the move: decomposition, spacing, pattern, rings, dubins, order, tour, sweep,
plan). A new mode adds a sub-package beside them and a branch in ``planner.make_plan``.
"""
