"""Linear wave theory for wavemakers (pure numpy): the dispersion relation, the paddle stroke that
makes a wave of a given height, the second-order correction of a piston's motion, and irregular
seas from a spectrum.

- Dispersion: omega^2 = g k tanh(k d) (Airy), solved for k by Newton's method.
- First-order wavemaker theory (Biesel & Suquet 1951, "Les appareils générateurs de houle en
  laboratoire", La Houille Blanche 6; in the form of Dean & Dalrymple 1991, "Water Wave Mechanics
  for Engineers and Scientists", section 6.3): a paddle whose horizontal displacement is
  S/2 f(z) sin(omega t), f = 1 at the still-water surface, makes far from it a progressive wave
  of height

      H / S = 4 sinh(kd) / (sinh(2kd) + 2kd) * k * integral_{-d}^{0} f(z) cosh(k (d + z)) dz,

  which gives 2 (cosh 2kd - 1) / (sinh 2kd + 2kd) for a piston (f = 1) and
  4 sinh(kd) / (kd) (kd sinh kd - cosh kd + 1) / (sinh 2kd + 2kd) for a flap hinged at the floor.
  A flap hinged at depth l below the surface has f = (z + l) / l above the hinge, 0 below, for
  which the integral is sinh(kd) - (cosh(kd) - cosh(k (d - l))) / (k l).
- Second-order piston motion (Madsen 1971, "On the generation of long waves", Journal of
  Geophysical Research 76): adding
      X2(t) = H^2 / (32 d) (3 cosh(kd) / sinh^3(kd) - 2 / m1) sin(2 omega t),  m1 = H / S,
  to the first-order motion suppresses the spurious free second harmonic that a sinusoidal
  piston sheds.
- Irregular waves: the JONSWAP spectrum (Hasselmann et al. 1973, "Measurements of wind-wave growth
  and swell decay during the Joint North Sea Wave Project", Deutsche Hydrographische Zeitschrift
  A8(12)), S(f) ~ f^-5 exp(-5/4 (fp/f)^4) gamma^exp(-(f - fp)^2 / (2 sigma^2 fp^2)), sigma 0.07 below
  the peak frequency fp and 0.09 above (gamma = 1: Pierson-Moskowitz), is cut into equal frequency
  bins over a band around fp; each bin is one linear wave of amplitude a = sqrt(2 S(f) df) at the
  bin's centre with a random phase, the amplitudes scaled so that the components' m0 = sum a^2 / 2
  is Hs^2 / 16 (Hm0 = 4 sqrt(m0) = Hs in linear theory). The bins' centres are whole multiples of
  their width df, so the sea repeats after 1 / df. Each component's paddle amplitude is a / (H/S)
  at its own wavenumber (linear superposition of the regular wavemaker).
- Solitary wave (Goring 1978, "Tsunamis: the propagation of long waves onto a shelf", report
  KH-R-38, California Institute of Technology): the first-order solitary wave
  eta = H sech^2(kappa (x - c t)), kappa = sqrt(3 H / (4 d^3)), c = sqrt(g (d + H)), is made by a
  piston whose velocity is the wave's depth-averaged velocity at the paddle,
  dX/dt = c eta(X, t) / (d + eta(X, t)). With u = c (t - t_c) - X + S/2 this integrates to
      X = S/2 (1 + tanh(kappa u)),   c (t - t_c) = u + S/2 tanh(kappa u),   S = 2 H / (kappa d)
  (the stroke, sqrt(16 H d / 3)), solved for u by Newton's method; t_c, when the crest would
  pass the paddle's mid-stroke, puts kappa u = -3.8 at t = 0 (eta there 0.2 % of H), and the
  paddle's displacement is counted from where it is then.
- Waves through an inlet (sph/open_boundary.py): the surface and the horizontal velocity over the
  water column at one place, eta = r a sin(omega t) and u = r a omega cosh(k (z + d)) / sinh(kd)
  sin(omega t) (first order), z + d = sigma (d + eta) the height above the bed of the point a
  fraction sigma up the column, plus for `order` 2 Stokes' second-order terms (Dean & Dalrymple
  1991, section 11.3), -r^2 k a^2 / 4 cosh(kd) (2 + cosh 2kd) / sinh^3(kd) cos(2 omega t) in eta and
  -r^2 3/4 omega k a^2 cosh(2k (z + d)) / sinh^4(kd) cos(2 omega t) in u; r is the wavemakers'
  ramp. A progressive wave carries water forward, on average Q = mean over a period of the
  integral of u over the column (E / (rho c) to second order); a wave made by a paddle in a
  closed flume carries none, its drift balanced by a current back along the flume, so the
  inlet's u carries a uniform -r^2 Q / d as well. On a uniform current U (the mean flow, the
  volume flux over the depth, not ramped) u carries U besides, k follows the Doppler-shifted
  dispersion relation (omega - k U)^2 = g k tanh(k d), and the wave's velocities take the
  intrinsic frequency omega - k U in place of omega (Jonsson 1990, "Wave-current interactions",
  The Sea 9A, to first order in the wave's steepness).
"""
import math

import numpy as np

G = 9.81


def wavenumber(period, depth, g=G, current=0.0):
    """k from (omega - k U)^2 = g k tanh(k d), omega = 2 pi / period: Airy's dispersion relation,
    Doppler-shifted by a uniform `current` U along the wave (U = 0: omega^2 = g k tanh(k d))."""
    omega = 2 * math.pi / period
    k = omega * omega / g / math.sqrt(math.tanh(omega * omega * depth / g))  # Eckart's estimate
    for _ in range(50):
        intrinsic = omega - k * current
        f = g * k * math.tanh(k * depth) - intrinsic * intrinsic
        th = math.tanh(k * depth)
        df = g * th + g * k * depth * (1.0 - th * th) + 2 * current * intrinsic  # with no cosh to overflow
        step = f / df
        k -= step
        if abs(step) < 1e-15 * k:
            break
    return k


def wavelength(period, depth, g=G):
    return 2 * math.pi / wavenumber(period, depth, g)


def group_velocity(period, depth, g=G, current=0.0):
    """c_g = (1 + 2kd / sinh 2kd) / 2 x sigma / k + U, the speed of a wave's energy (2kd / sinh 2kd
    as 4kd e^{-2kd} / (1 - e^{-4kd}), which does not overflow in deep water), on a `current` U
    (sigma = omega - k U, wavenumber's Doppler-shifted k; U = 0: sigma = omega)."""
    k = wavenumber(period, depth, g, current)
    intrinsic = 2 * math.pi / period - k * current
    kd = k * depth
    return 0.5 * (1 + 4 * kd * math.exp(-2 * kd) / -math.expm1(-4 * kd)) * intrinsic / k + current


def height_over_stroke(k, depth, hinge_depth=None):
    """H/S of first-order theory: a piston (`hinge_depth` None) or a flap hinged `hinge_depth`
    below the still-water surface (= depth for a flap hinged at the floor)."""
    kd = k * depth
    front = 4 * math.sinh(kd) / (math.sinh(2 * kd) + 2 * kd)
    if hinge_depth is None:
        return front * math.sinh(kd)
    l = hinge_depth
    return front * (math.sinh(kd) - (math.cosh(kd) - math.cosh(k * (depth - l))) / (k * l))


def madsen_second_order(height, k, depth, ratio):
    """Amplitude of Madsen's second-harmonic piston displacement, for a wave of `height` and the
    first-order H/S `ratio`."""
    kd = k * depth
    return height ** 2 / (32 * depth) * (3 * math.cosh(kd) / math.sinh(kd) ** 3 - 2 / ratio)


def bound_second_harmonic(amplitude, period, depth, g=G):
    """The amplitude of Stokes' second-order bound harmonic of a regular wave of first-order
    `amplitude`, k a^2 / 4 cosh(kd) (2 + cosh 2kd) / sinh^3(kd) (Dean & Dalrymple 1991, "Water wave
    mechanics for engineers and scientists", section 11.3; k a^2 / 2 in deep water)."""
    k = wavenumber(period, depth, g)
    kd = k * depth
    return k * amplitude ** 2 / 4 * math.cosh(kd) * (2 + math.cosh(2 * kd)) / math.sinh(kd) ** 3


def second_order_crest(amplitude, period, depth, g=G):
    """The crest of a wave of first-order `amplitude` with Stokes' second-order bound harmonic,
    a + bound_second_harmonic(a). For a focused group with its amplitude and peak period, the
    narrow-band estimate of its second-order crest."""
    return amplitude + bound_second_harmonic(amplitude, period, depth, g)


def jonswap_shape(f, fp, gamma):
    """The JONSWAP spectrum's shape at frequencies `f` [Hz] (any scale), peak frequency `fp`."""
    f = np.asarray(f, dtype=float)
    sigma = np.where(f <= fp, 0.07, 0.09)
    peak = gamma ** np.exp(-((f - fp) ** 2) / (2 * sigma ** 2 * fp ** 2))
    return f ** -5.0 * np.exp(-1.25 * (fp / f) ** 4) * peak


def spectrum_bins(tp, gamma, n, band):
    """(f [Hz], JONSWAP energy per bin, any scale) of `n` equal frequency bins over `band` (low and
    high frequency in multiples of the peak's 1 / `tp`; the bins' centres whole multiples of their
    width df, the first in (low, low + df]: the band moved by at most df / 2 to make them so, and
    the components repeat after exactly 1 / df)."""
    fp = 1.0 / tp
    df = (band[1] - band[0]) * fp / n
    first = math.floor(band[0] * fp / df + 1e-9) + 1  # the first multiple of df above the low end
    f = (first + np.arange(n)) * df
    return f, jonswap_shape(f, fp, gamma) * df


def sea_components(hs, tp, gamma, n, band, seed):
    """(omega [rad/s], amplitude [m], phase [rad]) of the `n` linear waves (`spectrum_bins`) that
    make a JONSWAP sea of significant height `hs` and peak period `tp`, phases uniform on
    [0, 2 pi) from numpy's default generator with `seed` (the same sea on every rank and run)."""
    f, energy = spectrum_bins(tp, gamma, n, band)
    amplitude = np.sqrt(2 * energy * (hs ** 2 / 16) / (energy.sum()))
    phase = np.random.default_rng(seed).uniform(0.0, 2 * math.pi, n)
    return 2 * math.pi * f, amplitude, phase


def focused_components(crest, tp, gamma, n, band, distance, time, depth, g=G):
    """(omega, amplitude, phase) of the `n` linear waves (`spectrum_bins`) of a focused wave group:
    amplitudes in proportion to the JONSWAP spectrum, a_i = crest S_i / sum S (the "NewWave" shape
    of Tromans, Anaturk & Hagemeijer 1991, "A new model for the kinematics of large ocean waves",
    ISOPE), so that their linear sum's crest is `crest`, and phases phase_i = k_i x_f - omega_i t_f,
    so that every component's crest (linear_surface: a cos(omega t - k x + phase)) is at `distance`
    x_f from the paddle at `time` t_f."""
    f, energy = spectrum_bins(tp, gamma, n, band)
    omega = 2 * math.pi * f
    k = np.array([wavenumber(1.0 / fi, depth, g) for fi in f])
    return omega, crest * energy / energy.sum(), k * distance - omega * time


def linear_surface(t, x, omega, amplitude, phase, depth):
    """Surface elevation at `x` [m] from the paddle and times `t` of the progressive waves of a
    wavemaker with these components, far from it (first order: each a cos(omega t - k x + phase),
    in phase with the paddle's velocity)."""
    t = np.asarray(t, dtype=float)[:, None]
    k = np.array([wavenumber(2 * math.pi / w, depth) for w in omega])
    return (amplitude * np.cos(omega * t - k * x + phase)).sum(axis=1)


def harmonic_components(t, eta, omega, n):
    """Complex amplitudes Z_k of the first `n` harmonics of `omega` in the record `eta` over `t`,
    eta ~ mean + sum_k Re(Z_k exp(i k omega t)) (so that a cos(omega t - k x) gives a exp(-i k x)):
    least squares on 1 and cos, sin of k omega t for k = 1..n (the mean level and the other
    harmonics kept out of each)."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    basis = np.column_stack([np.ones(t.size)] + [f(k * omega * t) for k in range(1, n + 1) for f in (np.cos, np.sin)])
    coef = np.linalg.lstsq(basis, eta, rcond=None)[0]
    return coef[1::2] - 1j * coef[2::2]


def harmonic_amplitudes(t, eta, omega, n):
    """Amplitudes of the first `n` harmonics of `omega` in the record `eta` over `t`
    (|harmonic_components|)."""
    return np.abs(harmonic_components(t, eta, omega, n))


def peak_period(t, eta):
    """The peak period of the record `eta` over equally spaced `t`: 1 / f_p, f_p the frequencies of
    its periodogram weighted by the fourth power of the spectral density, sum f S^4 / sum S^4
    (Young 1995, "The determination of confidence limits associated with estimates of the spectral
    peak frequency", Ocean Engineering 22), which a short record's ragged spectrum moves less than
    its highest bin."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    density = np.abs(np.fft.rfft(eta - eta.mean())) ** 2
    f = np.fft.rfftfreq(eta.size, d=(t[-1] - t[0]) / (t.size - 1))
    return float(np.sum(density ** 4) / np.sum(f * density ** 4))


def up_crossings(t, eta):
    """Times where eta - mean(eta) crosses zero upwards, interpolated between samples."""
    t, x = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    x = x - x.mean()
    up = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    return t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])


def wave_heights(t, eta):
    """The height (crest to trough) of each whole wave of the record, waves cut at the zero
    up-crossings of eta - mean(eta) (the zero up-crossing method of wave statistics)."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    up = up_crossings(t, eta)
    return np.array([np.ptp(eta[(t >= a) & (t < b)]) for a, b in zip(up[:-1], up[1:])])


def incident_and_reflected(t, eta_a, eta_b, x_a, x_b, period, k):
    """Amplitudes (incident, reflected) of a regular wave from two gauges at x_a and x_b (Goda &
    Suzuki 1976, "Estimation of incident and reflected waves in random wave experiments", Coastal
    Engineering 1976): each record's complex amplitude at omega over whole periods,
    Z = a_i exp(-i k x) + a_r exp(i k x), solved for a_i and a_r (k |x_b - x_a| must not be a
    multiple of pi; a quarter wavelength apart is best)."""
    omega = 2 * math.pi / period
    t = np.asarray(t, dtype=float)
    whole = t < t[0] + period * math.floor((t[-1] - t[0]) / period)
    phase = np.exp(-1j * omega * t[whole])
    z = [2 * np.mean((np.asarray(e)[whole] - np.mean(np.asarray(e)[whole])) * phase) for e in (eta_a, eta_b)]
    m = np.array([[np.exp(-1j * k * x_a), np.exp(1j * k * x_a)], [np.exp(-1j * k * x_b), np.exp(1j * k * x_b)]])
    incident, reflected = np.linalg.solve(m, np.array(z))
    return abs(incident), abs(reflected)


def bound_and_free_second_harmonic(t, records, x, period, depth, g=G):
    """Amplitudes (bound, free) of the second harmonic of a regular wave along a line of gauges at
    `x`, from their `records` over `t`: each record's complex amplitude at 2 omega is
    Z(x) = B exp(-i 2 k x) + F exp(-i k_2 x), the harmonic bound to the wave (wavenumber 2 k)
    and a free wave of frequency 2 omega (its own wavenumber k_2, from the dispersion relation),
    solved for B and F by least squares (the gauges must span a good part of the beat length
    2 pi / (k_2 - 2 k); the free wave is what Madsen 1971's second-order stroke removes). Each Z is
    fitted with the first and third harmonics beside it (harmonic_components), so a record need not
    span whole periods."""
    k, k2 = wavenumber(period, depth, g), wavenumber(period / 2, depth, g)
    x = np.asarray(x, dtype=float)
    z = np.array([harmonic_components(t, r, 2 * math.pi / period, 3)[1] for r in records])
    m = np.column_stack([np.exp(-2j * k * x), np.exp(-1j * k2 * x)])
    bound, free = np.linalg.lstsq(m, z, rcond=None)[0]
    return abs(bound), abs(free)


SOLITARY_TAIL = 3.8  # kappa u at the start of a solitary wave's stroke (sech^2 = 0.2 % of the crest)


def solitary_piston(height, depth, g=G):
    """(kappa, c, S, t_c) of Goring's piston for a solitary wave of `height` in `depth`."""
    kappa = math.sqrt(3 * height / (4 * depth ** 3))
    celerity = math.sqrt(g * (depth + height))
    stroke = 2 * height / (kappa * depth)
    t_crest = (SOLITARY_TAIL / kappa + 0.5 * stroke * math.tanh(SOLITARY_TAIL)) / celerity
    return kappa, celerity, stroke, t_crest


def solitary_surface(t, x, height, depth, g=G):
    """eta(x, t) of the solitary wave that piston makes, x from the paddle's mid-stroke."""
    kappa, celerity, _, t_crest = solitary_piston(height, depth, g)
    return height / np.cosh(kappa * (np.asarray(x, dtype=float) - celerity * (np.asarray(t, dtype=float) - t_crest))) ** 2


def inlet_waves(height, period, depth, order, ramp, t_end, levels, rows_per_period=100, g=G, current=0.0):
    """(times, eta, u) of a regular wave at an inlet (the module's docstring): rows every
    period / rows_per_period from 0 to past `t_end`, the surface eta [m] above still water, and u
    (rows, len(levels)) [m/s] at the fractions `levels` of the water column (0 the bed, 1 the
    surface); `ramp` in periods; `current` the mean flow [m/s] (not ramped)."""
    k, omega, a = wavenumber(period, depth, g, current), 2 * math.pi / period, height / 2
    intrinsic = omega - k * current  # the wave's frequency seen from the current
    kd = k * depth
    levels = np.asarray(levels, dtype=float)

    def state(t, r):
        eta = r * a * np.sin(omega * t)
        above_bed = levels[None, :] * (depth + eta[:, None])
        u = r[:, None] * a * intrinsic * np.cosh(k * above_bed) / math.sinh(kd) * np.sin(omega * t)[:, None]
        if order == 2:
            twice = np.cos(2 * omega * t)
            eta = eta - r * r * k * a * a / 4 * math.cosh(kd) * (2 + math.cosh(2 * kd)) / math.sinh(kd) ** 3 * twice
            above_bed = levels[None, :] * (depth + eta[:, None])
            u = u - (r * r * 0.75 * intrinsic * k * a * a * twice)[:, None] * np.cosh(2 * k * above_bed) / math.sinh(kd) ** 4
        return eta, u

    one = np.linspace(0.0, period, 4 * rows_per_period, endpoint=False)  # the drift at full height
    eta, u = state(one, np.ones_like(one))
    column = 0.5 * ((u[:, 1:] + u[:, :-1]) * np.diff(levels)).sum(axis=1)  # the integral over sigma
    drift = np.mean(column * (depth + eta)) / depth
    times = np.arange(int(math.ceil(t_end / period * rows_per_period)) + 2) * (period / rows_per_period)
    tau = np.minimum(times / (ramp * period), 1.0) if ramp > 0 else np.ones_like(times)
    r = 0.5 * (1.0 - np.cos(math.pi * tau))
    eta, u = state(times, r)
    return times, eta, u - (r * r * drift)[:, None] + current
