"""The exact loads in still water (docs/loads.md), under dynamic and modified boundaries, as the
validation specs static_loads2d and static_loads3d measure them at dp 0.04 (12 particles over the
depth): the thrust on a tank's wall, a submerged box's buoyancy as its force gauge reads it, as a
floating body held in place feels it and (mDBC) as the sensors on its faces integrate to, a light
box's Archimedes draft, each within 2 %, and no water lost (taichisph/validation/specs/loads.py).
In 3D the test tier runs mDBC only (its 3D mirror nodes and systems are 3D's own; DBC's pair terms
are those the 2D test judges), in the tank's first 1.2 m without the light box and to 0.6 s: at dp 0.04 its
draft (3 dp) is shorter than the kernel's support (3.46 dp), and the spec's full tier judges it at
dp 0.02."""
import pytest

from conftest import validation


@pytest.mark.slow
@pytest.mark.parametrize("dim", [2, 3])
def test_still_water_loads_are_exact_within_two_percent(tmp_path, dim):
    report = validation(f"static_loads{dim}d", tmp_path, unjudged={"draft"} if dim == 3 else ())
    assert {r.run.params["boundary"] for r in report.records} == ({"dbc", "mdbc"} if dim == 2 else {"mdbc"})
