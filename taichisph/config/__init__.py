"""The case file: its schema (schema.py, the kinds of value; case.py, every key), the sections
that need more than a key's rule (floating.py, mesh.py, motion.py), loading and checking a case
before any work starts. Plain Python and numpy: no Taichi, no outputs."""
