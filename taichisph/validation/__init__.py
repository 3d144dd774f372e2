"""Theory and measurements used only to validate the solver (tests and tools/validate.py): exact
solutions and published data (references.py), linear potential theory of a heaving box
(radiation.py), and the measures each validation case is judged by (measures.py)."""
