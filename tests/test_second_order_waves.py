"""Second-order wave generation: a piston driven to second order (`order: 2`, Madsen 1971) leaves
out most of the free second harmonic that the same piston driven to first order sheds."""
import pytest

from conftest import validation


@pytest.mark.slow
def test_second_order_generation_removes_most_of_the_free_second_harmonic(tmp_path):
    """The piston of cases/validation/second_harmonic2d.yaml at dp = 0.04 m, driven to first and
    to second order, ramped over one period and measured over two: the free second harmonic
    along the gauges under order 2 is at most a third of order 1's (measured: 0.30 mm against
    1.95 mm, 15 %; with Madsen's term of the wrong sign, 4.4 mm, 226 %). At dp 0.02 it is 44 %
    (docs/formulation.md), which the quick tier reports.
    taichisph/validation/specs/second_harmonic.py splits it from the bound harmonic."""
    validation("second_harmonic2d", tmp_path)
