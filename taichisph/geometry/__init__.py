"""Geometry, pure numpy: the shapes a case is made of (shapes.py: box, tank, mesh, terrain; mesh.py:
mesh files, winding numbers; primitives.py: simple closed surfaces), the initial particles they
give (particles.py) and where each wall particle reads the fluid under mDBC (walls.py)."""
