"""Write cases/structures/jacket.stl: a model four-legged jacket platform (1:50 scale or so) of
cylinders, a closed triangle surface for `{boundary: {mesh: {file: ...}}}`.

Four battered legs from a 0.30 m square at the sea bed to a 0.20 m square at the top (0.60 m up),
radius 0.025 m; horizontal braces joining the legs at 0.15 m and 0.40 m; an X of diagonal braces
on each face between them; braces of radius 0.018 m. The members overlap where they meet: the
winding number of the union is at least 1 inside any of them, so the solid is their union. The
base centre is the origin (z up); place it in a case with `transform: {translate: [...]}`.

    python tools/make_jacket.py                 # writes cases/structures/jacket.stl
    python tools/make_jacket.py --out my.stl --segments 48
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from taichisph.geometry.mesh import write_stl  # noqa: E402
from taichisph.geometry.primitives import cylinder_surface, merge  # noqa: E402

OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "cases", "structures", "jacket.stl")
BASE, TOP, HEIGHT = 0.15, 0.10, 0.60          # half-widths of the leg squares, height [m]
LEG_RADIUS, BRACE_RADIUS = 0.025, 0.018
BRACE_LEVELS = (0.15, 0.40)


def leg_point(corner, z):
    """Where leg `corner` (signs (sx, sy)) is at height z: the legs lean in from BASE to TOP."""
    half = BASE + (TOP - BASE) * z / HEIGHT
    return np.array([corner[0] * half, corner[1] * half, z])


def jacket(segments=32):
    corners = [(-1, -1), (1, -1), (1, 1), (-1, 1)]              # round the square
    members = [cylinder_surface(leg_point(c, 0.0), leg_point(c, HEIGHT), LEG_RADIUS, segments) for c in corners]
    low, high = BRACE_LEVELS
    for k, a in enumerate(corners):
        b = corners[(k + 1) % 4]
        for z in BRACE_LEVELS:
            members.append(cylinder_surface(leg_point(a, z), leg_point(b, z), BRACE_RADIUS, segments))
        members.append(cylinder_surface(leg_point(a, low), leg_point(b, high), BRACE_RADIUS, segments))
        members.append(cylinder_surface(leg_point(b, low), leg_point(a, high), BRACE_RADIUS, segments))
    return merge(*members)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=OUT)
    parser.add_argument("--segments", type=int, default=32, help="faces around each cylinder")
    args = parser.parse_args(argv)
    vertices, triangles = jacket(args.segments)
    write_stl(args.out, vertices, triangles,
                     "taichisph model jacket: made by tools/make_jacket.py; metres, z up")
    print(f"wrote {args.out}: {len(triangles)} triangles")


if __name__ == "__main__":
    main()
