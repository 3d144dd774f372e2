"""Symmetric tensors stored as their independent components, SYM_COMPONENTS[dim]: (xx, xy, yy) in
2D, (xx, xy, xz, yy, yz, zz) in 3D (the strain rate and the sub-particle stress, sph/viscosity/laminar_sps.py)."""
import taichi as ti

SYM_COMPONENTS = {2: ((0, 0), (0, 1), (1, 1)), 3: ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))}


def sym_size(dim):
    return len(SYM_COMPONENTS[dim])


@ti.func
def sym_outer(d, g, dim: ti.template()):
    """The symmetric part of the outer product d g^T, as its SYM_COMPONENTS."""
    pairs = ti.static(SYM_COMPONENTS[dim])
    return ti.Vector([0.5 * (d[pairs[k][0]] * g[pairs[k][1]] + d[pairs[k][1]] * g[pairs[k][0]])
                      for k in ti.static(range(len(pairs)))])


@ti.func
def sym_dot(v, g, dim: ti.template()):
    """The symmetric tensor of components v (SYM_COMPONENTS) applied to the vector g."""
    pairs = ti.static(SYM_COMPONENTS[dim])
    out = g * 0.0
    for k in ti.static(range(len(pairs))):
        a, b = ti.static(pairs[k])
        out[a] += v[k] * g[b]
        if ti.static(a != b):
            out[b] += v[k] * g[a]
    return out
