"""ROS-free planning core: bathymetry in, a covering plan out.

Shared by every mode: ``bathymetry`` (grids in), ``survey`` (what must be seen, footprints),
``coverage`` (what a plan sees), ``route``/``passage`` (ordering and water legs), ``navmap``,
``samples`` and ``planner`` (the pipeline). Placement families live in sub-packages:
``stations`` (stop-and-look sensing stations). A new mode adds a sub-package beside it.
"""
