"""Code shared by every lakecover package: messages, bags, geodesy, parameters, CLI plumbing."""
