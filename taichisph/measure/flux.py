"""The volume flux of the water through a section, from a snapshot of the particles (the
dictionary Simulation.particles returns): a slab of the section's width around it, each water
particle's volume m / rho times its velocity across it, summed and divided by the width (the
flux's mean over the slab). In 2D a flux per metre of width [m^2/s], in 3D [m^3/s]; its time mean
over whole wave periods is a wave flume's or a channel's mean flow times its depth."""
import numpy as np


def volume_flux(particles, at, width, axis=0):
    """The water's volume flux along `axis` through the plane `axis` = `at`, averaged over the
    slab |x - at| < width / 2: sum of m / rho u over the water particles in it (not walls, not a
    zone's buffer), over `width`."""
    water = (particles["kind"] == 0) & (particles["zone"] == 0)
    slab = water & (np.abs(particles["pos"][:, axis] - at) < 0.5 * width)
    return float(np.sum(particles["mass"][slab] / particles["rho"][slab] * particles["vel"][slab, axis])) / width
