"""Closed, outward-oriented triangle surfaces of simple solids (box, sphere, cylinder), as
(vertices (V, 3), triangles (T, 3)): for tests against the analytic shape, the geometry benchmark
and the bundled structures that tools/make_jacket.py writes."""
from __future__ import annotations

import numpy as np


def box_surface(lo, hi):
    """The six faces of the box [lo, hi], two triangles each."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    corner = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)  # index x + 2y + 4z
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    triangles = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
    return lo + corner * (hi - lo), np.array(triangles, np.int64)


def icosphere(level, radius=1.0, centre=(0.0, 0.0, 0.0)):
    """A sphere: the icosahedron with each triangle split in four `level` times, vertices pushed out
    to the radius (20 * 4^level triangles)."""
    t = (1 + 5 ** 0.5) / 2
    vertices = np.array([(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
                         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)], float)
    triangles = np.array([(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
                          (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
                          (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)], np.int64)
    for _ in range(level):
        edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
        unique, index = np.unique(edges, axis=0, return_inverse=True)
        middle = len(vertices) + index.reshape(3, -1)               # the new vertex on each edge
        vertices = np.concatenate([vertices, 0.5 * (vertices[unique[:, 0]] + vertices[unique[:, 1]])])
        a, b, c = triangles.T
        ab, bc, ca = middle
        triangles = np.concatenate([np.stack(s, axis=1) for s in
                                    ((a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca))])
    vertices /= np.linalg.norm(vertices, axis=1)[:, None]
    return vertices * radius + np.asarray(centre, float), triangles


def cylinder_surface(start, end, radius, segments=32):
    """A cylinder from `start` to `end` (its axis, any direction), its side a prism of `segments`
    faces, closed by two fans."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    axis = (end - start) / np.linalg.norm(end - start)
    helper = np.eye(3)[np.argmin(np.abs(axis))]
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    angle = 2 * np.pi * np.arange(segments) / segments
    ring = radius * (np.cos(angle)[:, None] * e1 + np.sin(angle)[:, None] * e2)
    vertices = np.concatenate([start + ring, end + ring, [start, end]])
    i = np.arange(segments)
    j = (i + 1) % segments
    n = segments
    triangles = np.concatenate([np.stack([i, j, n + j], 1), np.stack([i, n + j, n + i], 1),
                                np.stack([np.full(n, 2 * n), j, i], 1), np.stack([np.full(n, 2 * n + 1), n + i, n + j], 1)])
    return vertices, triangles.astype(np.int64)


def merge(*surfaces):
    """Several surfaces as one (the union, where they do not overlap)."""
    vertices, triangles, offset = [], [], 0
    for v, t in surfaces:
        vertices.append(v)
        triangles.append(t + offset)
        offset += len(v)
    return np.concatenate(vertices), np.concatenate(triangles)
