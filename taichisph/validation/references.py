"""Reference solutions and measured data for validation (tests and tools/validate.py).

- Transient Poiseuille flow between plates (Morris, Fox & Zhu 1997, eq. 22).
- Taylor-Green vortex velocity field and its decay exp(-8 pi^2 t / Re) (unit box, U = 1).
- The velocity field of a linear standing gravity wave as its surface passes through still water.
- The published measurements shipped inside the package (`taichisph/data/`, CSV files whose `#`
  lines name their source; see the README there), and the dam-break front error against Martin &
  Moyce (1952) with the usual gate-opening shift.
"""
import math
from importlib import resources

import numpy as np


def poiseuille_velocity(y, t, width, nu, force, terms=60):
    """u(y, t) between no-slip walls at y = 0 and y = width, started from rest (Morris et al.)."""
    u = force / (2 * nu) * y * (width - y)
    for n in range(terms):
        k = 2 * n + 1
        u -= (4 * force * width ** 2 / (nu * math.pi ** 3 * k ** 3) * np.sin(math.pi * y * k / width)
              * math.exp(-k ** 2 * math.pi ** 2 * nu * t / width ** 2))
    return u


def standing_wave_velocity(pos, amplitude, wavenumber, depth, crest_x, g=9.81):
    """Linear theory (Dean & Dalrymple 1991, "Water Wave Mechanics for Engineers and Scientists",
    section 4.5) for eta = a cos(k (x - x_c)) sin(omega t), floor at y = 0, still water at y = d, at
    t = 0: u = -a omega cosh(k y) / sinh(k d) sin(k (x - x_c)), v = a omega sinh(k y) / sinh(k d)
    cos(k (x - x_c)), with omega^2 = g k tanh(k d); the surface is flat and rising at the crest."""
    k, d = wavenumber, depth
    omega = math.sqrt(g * k * math.tanh(k * d))
    scale = amplitude * omega / math.sinh(k * d)
    phase = k * (pos[:, 0] - crest_x)
    y = pos[:, 1]
    return scale * np.column_stack([-np.cosh(k * y) * np.sin(phase), np.sinh(k * y) * np.cos(phase)])


def taylor_green_velocity(pos, t=0.0, re=100.0, u0=1.0):
    """u = -U cos(2 pi x) sin(2 pi y), v = U sin(2 pi x) cos(2 pi y), decaying as exp(-8 pi^2 t/Re)."""
    x, y = 2 * math.pi * pos[:, 0], 2 * math.pi * pos[:, 1]
    decay = math.exp(-8 * math.pi ** 2 * t / re)
    return u0 * decay * np.column_stack([-np.cos(x) * np.sin(y), np.sin(x) * np.cos(y)])


def taylor_green_pressure(pos, rho0=1000.0, u0=1.0):
    """p = -rho U^2/4 (cos 4 pi x + cos 4 pi y), the pressure that balances the vortex at t = 0."""
    return -rho0 * u0 ** 2 / 4 * (np.cos(4 * math.pi * pos[:, 0]) + np.cos(4 * math.pi * pos[:, 1]))


def data_files():
    """The names of the measurement files shipped in the package."""
    return sorted(f.name for f in resources.files("taichisph.data").iterdir() if f.name.endswith(".csv"))


def read_csv(name):
    """A shipped measurement file (`#` comment lines, a header, numbers) as {column: array}."""
    text = resources.files("taichisph.data").joinpath(name).read_text()
    lines = [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    header = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {h: data[:, k] for k, h in enumerate(header)}


def front_error(time, front, width=1.0, g=9.81, max_shift=0.2):
    """Largest relative error of Z = x/L against Martin & Moyce's table over 1 <= T <= 3, with
    T = t sqrt(2g/L), at the best gate shift in [0, max_shift]; returns (error, shift)."""
    T = np.asarray(time) * math.sqrt(2 * g / width)
    Z = np.asarray(front) / width
    mm = read_csv("mm1952_n2eq2_front_table.csv")
    sel = (mm["T"] >= 1.0) & (mm["T"] <= 3.0)
    best = (math.inf, 0.0)
    for shift in np.linspace(0.0, max_shift, 21):
        err = float(np.max(np.abs(np.interp(mm["T"][sel] - shift, T, Z) - mm["Z"][sel]) / mm["Z"][sel]))
        best = min(best, (err, float(shift)))
    return best
