"""Second-order wave generation: a piston driven to second order (`order: 2`, Madsen 1971) leaves
out most of the free second harmonic that the same piston driven to first order sheds."""
import pytest

from conftest import validation


@pytest.mark.slow
def test_second_order_generation_removes_most_of_the_free_second_harmonic(tmp_path):
    """The piston of cases/validation/second_harmonic2d.yaml at dp = 0.04 m and coefsound 10,
    driven to first and to second order, ramped over one period and measured over two: the free
    second harmonic along the gauges under order 2 is at most a third of order 1's (measured:
    0.67 mm against 2.78 mm, 24 %; 15 % at the case's coefsound 20; with Madsen's term of the
    wrong sign, 4.3 mm, 153 %). At dp 0.02 it is 44 % (docs/formulation.md), which the quick tier reports.
    taichisph/validation/specs/second_harmonic.py splits it from the bound harmonic."""
    validation("second_harmonic2d", tmp_path)
