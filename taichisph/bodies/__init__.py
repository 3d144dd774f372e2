"""Bodies: prescribed motion laws and wavemakers (motion.py, with the wave theory of theory/waves.py),
floating rigid bodies (floating.py) and the report of every body's state and load (report.py)."""
