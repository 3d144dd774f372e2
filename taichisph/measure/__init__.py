"""What a run measures: the gauges (gauges.py), the loads on bodies (body_loads.py) and the water's
volume flux through a section (flux.py)."""
