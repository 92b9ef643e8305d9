"""Every test session on a ROS 2 graph of its own (see lakecover_common.graph_testing)."""

from lakecover_common.graph_testing import isolate_graph

isolate_graph()
