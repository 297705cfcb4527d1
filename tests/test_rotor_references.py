"""Rotation effect of the FFRF equations against classical rotor dynamics.

References nobody here wrote:
- two equal rigid discs at the ends of a massless free-free shaft: the symmetric ("bow") bending
  mode is a pure opposite tilt of the discs, omega_0^2 = 2 EI / (L I_d), and its whirl seen from
  the ground obeys I_d s^2 -+ I_p Omega s + k = 0 (gyroscopic disc, Genta, Dynamics of Rotating
  Systems, 2005, sec. 4.4), so forward and backward whirl leave zero speed with the slopes
  +-I_p / (2 I_d);
- a slender free-free shaft (Euler-Bernoulli frequencies (beta L)^2 sqrt(EI / rho A) / (2 pi L^2),
  beta L = 4.7300, 7.8532; Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1):
  whirl seen from the ground independent of speed to first order, the Rayleigh-beam gyroscopic
  slope (r^2 / 4) int w'^2 / int w^2 being ~1e-3. A missing Coriolis term would split the
  ground-frame frequencies by exactly +-f_spin instead;
- the classical ground-frame rotor model M q'' + Omega G q' + K q = 0 (Genta ch. 4, 11) of the
  same beam, for a wheelset-like rotor without closed form: equal to first order, and the
  measured second-order gap of linear modes at 250 km/h.
"""

import numpy as np
import pytest
from numba import njit
from scipy.integrate import quad

from rotor_bodies import (STEEL_DENSITY, STEEL_E, Disc, ground_frame_whirl_hz, rotor_body, shaft_with_discs, slender_shaft,
                          two_disc_rotor)
from solver.flexible.campbell import WhirlBasis, campbell_diagram
from solver.flexible.ffrf import ffrf_inertia, modal_elastic_force, prepare_ffrf
from solver.flexible.grid import contact_elastic_state, prepare_grid

I_POLAR, I_DIAMETRAL = 45.0, 25.0  # the discs of rotor_bodies.two_disc_rotor, kg m^2


def whirl_lines(model, body, spins):
    ffrf = prepare_ffrf(body)
    basis = WhirlBasis.from_grids([body.grids["left"], body.grids["right"]], body.n_modes)
    return campbell_diagram(ffrf, basis, body.frequencies_hz, body.mode_labels, spins)


@pytest.fixture(scope="module")
def two_disc():
    return two_disc_rotor(n_modes=5)


def bow_line(lines):
    return next(line for line in lines if line.mode.startswith("bending x 1"))


def test_two_disc_bow_mode_frequency(two_disc):
    """Free-free bow mode = sqrt(2 EI / (L I_d)) within 0.1 % (the shaft carries 1e-4 of steel's
    density: its mass and rotary inertia shift the frequency by ~1e-5)."""
    model, _ = two_disc
    ei = STEEL_E * np.pi * 0.08**4 / 4
    expected = np.sqrt(2 * ei / (1.5 * I_DIAMETRAL)) / (2 * np.pi)
    assert model.labels[1] == "bending x 1"
    assert model.frequencies_hz[1] == pytest.approx(expected, rel=1e-3)


def test_two_disc_whirl_slopes_are_gyroscopic(two_disc):
    """Ground-frame slopes d f / d f_spin at 1 % of the bow frequency: +-I_p / (2 I_d) = +-0.9
    within 3 % (the second-order term at this speed is ~0.01 x slope)."""
    model, body = two_disc
    f0 = model.frequencies_hz[1]
    spin_hz = 0.01 * f0
    line = bow_line(whirl_lines(model, body, 2 * np.pi * np.array([0.0, spin_hz])))
    assert line.forward_hz[0] == pytest.approx(f0, rel=1e-9)
    expected = I_POLAR / (2 * I_DIAMETRAL)
    assert (line.forward_hz[1] - f0) / spin_hz == pytest.approx(expected, rel=0.03)
    assert (line.backward_hz[1] - f0) / spin_hz == pytest.approx(-expected, rel=0.03)


def test_two_disc_second_order_difference_is_the_missing_stiffening(two_disc):
    """At high spin the linear modes differ from the rigid-disc result by the centrifugal
    softening (I_p / 2) Omega^2 of the linearised rotation field u = beta x r (the exact rotation
    keeps |r|: the geometric stiffening that cancels it is not in linear modes). At Omega =
    omega_0 / 2 that is -7 % forward, -17 % backward against the classical formula; the linear
    result equals the classical one with k - (I_p / 2) Omega^2 within 0.5 % (shaft mass)."""
    model, body = two_disc
    f0 = model.frequencies_hz[1]
    omega0, spin = 2 * np.pi * f0, np.pi * f0
    line = bow_line(whirl_lines(model, body, np.array([spin])))
    a = I_POLAR / (2 * I_DIAMETRAL)

    def classical(stiffness_change):
        root = np.sqrt((a * spin) ** 2 + omega0**2 - stiffness_change / I_DIAMETRAL)
        return np.array([a * spin + root, -a * spin + root]) / (2 * np.pi)

    linear = np.array([line.forward_hz[0], line.backward_hz[0]])
    np.testing.assert_allclose(linear, classical(I_POLAR / 2 * spin**2), rtol=5e-3)
    exact = classical(0.0)
    assert linear[0] / exact[0] - 1 == pytest.approx(-0.070, abs=0.01)
    assert linear[1] / exact[1] - 1 == pytest.approx(-0.167, abs=0.01)


@pytest.fixture(scope="module")
def shaft():
    return slender_shaft(n_modes=4)


def test_slender_shaft_free_free_frequencies(shaft):
    """First two bending frequencies within 0.5 % of Euler-Bernoulli (40 lumped-mass elements
    converge from below by ~0.3 %; the Rayleigh rotary inertia lowers them by ~1e-4)."""
    model, _ = shaft
    radius, length = 0.02, 2.0
    scale = np.sqrt(STEEL_E * radius**2 / (4 * STEEL_DENSITY)) / (2 * np.pi * length**2)
    expected = np.array([4.730041, 4.730041, 7.853205, 7.853205]) ** 2 * scale
    np.testing.assert_allclose(model.frequencies_hz, expected, rtol=5e-3)


def free_free_mode(beta_l):
    """First free-free Euler-Bernoulli mode shape w(x) on [0, 1] and its slope (Blevins)."""
    sigma = (np.cosh(beta_l) - np.cos(beta_l)) / (np.sinh(beta_l) - np.sin(beta_l))
    w = lambda x: np.cosh(beta_l * x) + np.cos(beta_l * x) - sigma * (np.sinh(beta_l * x) + np.sin(beta_l * x))
    dw = lambda x: beta_l * (np.sinh(beta_l * x) - np.sin(beta_l * x) - sigma * (np.cosh(beta_l * x) + np.cos(beta_l * x)))
    return w, dw


def test_slender_shaft_whirl_is_speed_independent(shaft):
    """Ground-frame first bending whirl: (forward - backward) / (2 f_spin) equals the Rayleigh
    beam's gyroscopic slope (r^2 / 4) int w'^2 / int w^2 within 3 %, and at f_spin = f_0 both
    whirls stay within 0.5 % of f_0 (a missing Coriolis term: 0 and 2 f_0, +-100 %)."""
    model, body = shaft
    radius, length = 0.02, 2.0
    f0 = model.frequencies_hz[0]
    w, dw = free_free_mode(4.730041)
    ratio = quad(lambda x: dw(x) ** 2, 0, 1)[0] / quad(lambda x: w(x) ** 2, 0, 1)[0] / length**2
    expected_slope = radius**2 / 4 * ratio
    lines = whirl_lines(model, body, 2 * np.pi * np.array([0.01 * f0, f0]))
    line = lines[0]
    assert line.mode == "bending x 1 / bending z 1"
    slope = (line.forward_hz[0] - line.backward_hz[0]) / (2 * 0.01 * f0)
    assert slope == pytest.approx(expected_slope, rel=0.03)
    np.testing.assert_allclose([line.forward_hz[1], line.backward_hz[1]], f0, rtol=5e-3)


def test_classical_ground_frame_model_reproduces_the_two_disc_formula(two_disc):
    """The ground-frame reference (rotor_bodies.ground_frame_whirl_hz) gives the closed-form
    gyroscopic disc result at Omega = omega_0 / 2 within 0.1 % (shaft mass), so it can serve as the
    reference for a rotor without closed form below."""
    model, _ = two_disc
    f0 = model.frequencies_hz[1]
    a = I_POLAR / (2 * I_DIAMETRAL)
    spin = np.pi * f0
    root = np.sqrt((a * spin) ** 2 + (2 * np.pi * f0) ** 2)
    roots = ground_frame_whirl_hz(model, spin)
    for expected in ((a * spin + root) / (2 * np.pi), (-a * spin + root) / (2 * np.pi)):
        assert np.min(np.abs(roots - expected)) < 1e-3 * expected


def test_wheelset_like_rotor_against_classical_rotor_model():
    """Axle 2 m, r = 0.09 m, wheels 700 kg, I_p = 60, I_d = 32 kg m^2 at +-0.75 m (first bending
    91 Hz like paper Table 1's 92 Hz), r0 = 0.43 m. At 1 km/h the FFRF whirls equal the classical
    ground-frame rotor model's within 0.01 % (first order); at 250 km/h the linear modes lie
    below it by the missing stiffening of the linearised rotation fields: measured -2.2 %
    (forward) and -3.3 % (backward) for the first bending pair, -0.7 / -0.9 % for the second;
    asserted within [-4 %, 0]."""
    discs = [Disc(0.75, 700.0, 60.0, 32.0, 0.43), Disc(-0.75, 700.0, 60.0, 32.0, 0.43)]
    model = shaft_with_discs(2.0, 0.09, 40, discs, 5)
    body = rotor_body(model, 0.75, 0.43, n_y=3, n_theta=72)
    assert model.frequencies_hz[1] == pytest.approx(91.1, abs=0.1)
    for speed_kmh, low, high in ((1.0, -1e-4, 1e-4), (250.0, -0.04, 0.0)):
        spin = speed_kmh / (3.6 * 0.43)
        classical = ground_frame_whirl_hz(model, spin)
        for line in whirl_lines(model, body, np.array([spin])):
            if line.forward_hz is None:
                continue
            for value in (line.forward_hz[0], line.backward_hz[0]):
                reference = classical[np.argmin(np.abs(classical - value))]
                assert low <= value / reference - 1 <= high


@njit(cache=True)
def _tapped_free_flight(body, grid, state, dt, steps, signal):
    """RK4 of the free flexible body M x_ddot = Q_v - K q from `state` = [x, x_dot]; records the
    vertical elastic displacement at the bottom of the wheel (material angle = spin), wheelset
    frame without spin, into signal (steps,)."""
    size = state.shape[0] // 2
    a, g = np.zeros((3, 3)), np.zeros((3, 3))
    mass, forces, modal = np.zeros((size, size)), np.zeros(size), np.zeros(size - 6)
    elastic = np.zeros(12)
    stages = np.zeros((4, 2 * size))
    trial = np.zeros(2 * size)
    for step in range(steps):
        for stage in range(4):
            if stage == 0:
                trial[:] = state
            else:
                trial[:] = state + (dt if stage == 3 else 0.5 * dt) * stages[stage - 1]
            x, xdot = trial[:size], trial[size:]
            ffrf_inertia(body, x, xdot, a, g, mass, forces, True)
            modal_elastic_force(body, x[6:], xdot[6:], xdot[4], modal)
            forces[6:] += modal
            stages[stage, :size] = xdot
            stages[stage, size:] = np.linalg.solve(mass, forces)
        state += dt / 6.0 * (stages[0] + 2.0 * stages[1] + 2.0 * stages[2] + stages[3])
        contact_elastic_state(grid, 0.0, state[4], state[4], state[6:size], state[size + 6:], elastic)
        signal[step] = elastic[2]


@pytest.mark.slow
def test_tapped_time_domain_spectrum_shows_the_campbell_whirls():
    """The wheelset-like rotor spinning at 250 km/h (r0 = 0.43 m), tapped with a modal
    velocity of the first bending mode, integrated in time (RK4, 0.1 ms, 2 s) through the same
    FFRF functions; the spectrum of the vertical elastic displacement at the wheel bottom (a
    point fixed in space) peaks at the forward and backward whirl of `campbell_diagram` within
    1 % (the frequency bin is 0.5 Hz, peaks located on a 16x zero-padded spectrum)."""
    discs = [Disc(0.75, 700.0, 60.0, 32.0, 0.43), Disc(-0.75, 700.0, 60.0, 32.0, 0.43)]
    model = shaft_with_discs(2.0, 0.09, 40, discs, 5)
    body = rotor_body(model, 0.75, 0.43, n_y=3, n_theta=72)
    ffrf = prepare_ffrf(body)
    grid = prepare_grid(body.grids["left"], 5)
    spin = 250 / (3.6 * 0.43)
    line = bow_line(whirl_lines(model, body, np.array([spin])))
    n = 5
    state = np.zeros(2 * (6 + n))
    state[6 + n + 4] = spin
    state[6 + n + 6 + 1] = 0.01  # tap: modal velocity of bending x 1
    dt, steps = 1e-4, 20000
    signal = np.zeros(steps)
    _tapped_free_flight(ffrf, grid, state, dt, steps, signal)
    padded = 16 * steps
    spectrum = np.abs(np.fft.rfft((signal - signal.mean()) * np.hanning(steps), padded))
    frequency = np.fft.rfftfreq(padded, dt)
    for expected in (line.forward_hz[0], line.backward_hz[0]):
        band = (frequency > 0.9 * expected) & (frequency < 1.1 * expected)
        peak = frequency[band][np.argmax(spectrum[band])]
        assert peak == pytest.approx(expected, rel=0.01)
