"""taichisph: weakly-compressible SPH for free-surface flows on Taichi.

    import taichisph as ts
    case = ts.load_case("cases/dambreak2d.yaml", overrides={"dp": 0.02, "time.end": 0.5})
    sim = ts.Simulation(case)
    sim.run(until=0.5)
    p = sim.particles()   # pos, vel, rho, press, mass, kind, id, body as numpy arrays
"""
__version__ = "0.1.0"

from .config.case import CaseError, load_case  # noqa: E402
from .driver.simulation import Simulation  # noqa: E402
from .sph.integrate import UnstableRun  # noqa: E402

__all__ = ["load_case", "Simulation", "CaseError", "UnstableRun", "__version__"]
