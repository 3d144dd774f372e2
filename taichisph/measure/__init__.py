"""What a run measures: the gauges (gauges.py) and the loads on bodies (body_loads.py)."""
