"""The roles of a case's geometry entries (fluid, boundary, floating), which entries move, and
the bodies' names: what the case's checks, the particle build, the bodies and the driver agree on."""

FLUID_ROLE, FLOATING_ROLE = "fluid", "floating"


def moves(body):
    """Whether a geometry entry's particles are placed from their places at t = 0 as the run goes
    (a prescribed motion, bodies/motion.py, or a floating body, bodies/floating.py)."""
    return bool(body.motion) or body.role == FLOATING_ROLE


def names(case):
    """{geometry index: name} of the boundary bodies (an unnamed one is 'body<index>')."""
    return {k: b.name or f"body{k}" for k, b in enumerate(case.geometry) if b.role != FLUID_ROLE}
