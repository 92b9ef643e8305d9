"""Station placement: where the boat stops and looks (thesis ch. 2 and our adaptive method).

Each module places a set of sensing stations over a :class:`~lakecover_planner.core.survey.Survey`;
the shared core (coverage, route, passage) scores and orders them.
"""
