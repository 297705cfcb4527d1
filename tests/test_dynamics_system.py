"""Pieces of the assembled equations against textbook results.

- the trajectory's distance under a piecewise-linear speed profile (integral by hand);
- a rigid FFRF body reproduces its mass and principal inertia (Shabana ch. 5);
- a spinning wheelset that yaws feels the gyroscopic roll moment I_yy Omega psi_dot
  (the classical result for a symmetric rotor, e.g. Genta, Dynamics of Rotating Systems);
- a body in a steady canted curve gets the lateral force -m (V^2/R cos(phi) - g sin(phi))
  from gravity and the frame's centripetal acceleration (solver.track's formula).
"""

import numpy as np
import pytest

from solver.dynamics.bodies import rigid_ffrf_body
from solver.dynamics.system import vehicle_motion
from solver.flexible.ffrf import ffrf_inertia
from solver.track.layout import GRAVITY, unbalanced_lateral_acceleration


def test_distance_under_a_speed_profile():
    profile = np.array([[0.0, 2.0, 5.0], [10.0, 20.0, 20.0]])
    # 0..2 s: accelerating 10 -> 20 m/s (30 m), then 20 m/s
    assert vehicle_motion(profile, 1.0) == pytest.approx((12.5, 15.0, 5.0))
    assert vehicle_motion(profile, 4.0) == pytest.approx((30.0 + 40.0, 20.0, 0.0))
    assert vehicle_motion(profile, 6.0) == pytest.approx((30.0 + 80.0, 20.0, 0.0))


def test_rigid_body_mass_matrix_is_mass_and_principal_inertia():
    body = rigid_ffrf_body(1850.0, (967.0, 123.0, 967.0))
    mass = np.zeros((6, 6))
    ffrf_inertia(body, np.zeros(6), np.zeros(6), np.zeros((3, 3)), np.zeros((3, 3)), mass,
                 np.zeros(6), True)
    assert mass == pytest.approx(np.diag([1850.0] * 3 + [967.0, 123.0, 967.0]), abs=1e-9)


def test_spinning_yawing_wheelset_feels_the_gyroscopic_roll_moment():
    # Omega = 100 rad/s, yaw rate 0.1 rad/s: the quadratic velocity vector on roll is
    # +I_yy Omega psi_dot (the rotor's angular momentum turned by the yaw), within 1e-9
    iyy, spin, yaw_rate = 123.0, 100.0, 0.1
    body = rigid_ffrf_body(1850.0, (967.0, iyy, 967.0))
    x = np.zeros(6)
    x[4] = 0.3  # any spin angle
    xdot = np.array([0.0, 0.0, 0.0, 0.0, spin, yaw_rate])
    qv = np.zeros(6)
    ffrf_inertia(body, x, xdot, np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((0, 0)), qv, False)
    assert qv[3] == pytest.approx(iyy * spin * yaw_rate, rel=1e-9)
    assert qv[5] == pytest.approx(0.0, abs=1e-9)


def test_frame_force_in_a_steady_curve_is_the_unbalanced_acceleration(tmp_path):
    from solver.contact.geometry import TrackLayout as ContactLayout
    from solver.contact.wheelset import build_wheelset_contact
    from solver.dynamics.assembly import assemble
    from solver.dynamics.integrators.common import PART_COUPLING
    from solver.dynamics.system import evaluate_system
    from flexwheelset.profiles import load_profile
    from solver.track import CurveSection, TrackLayout, sample_irregularities, sample_track
    from solver.vehicle import RigParameters, rig

    speed, radius, cant = 50.0, 1000.0, 0.1
    layout = TrackLayout.from_sections([CurveSection(length_m=2000.0, radius_m=radius,
                                                     direction="left", cant_mm=cant * 1e3)])
    track = sample_track(layout, 300.0, 0.5, -50.0)
    irregular = sample_irregularities([], -50.0, 300.0, 0.5)
    vehicle = rig(RigParameters(load_n=0.0, longitudinal_stiffness=0.0))
    contact = build_wheelset_contact(load_profile("S1002", "wheel"), load_profile("60E1", "rail"),
                                     layout=ContactLayout(flange_back=vehicle.flange_back_m),
                                     radius_left=vehicle.wheel_radius)
    system = assemble(vehicle, contact, track.table, irregular.table,
                      np.array([[0.0], [speed]]), s_start=100.0)
    q, v = np.zeros(6), np.zeros(6)
    v[4] = speed / vehicle.wheel_radius
    force, mass = np.zeros(6), np.zeros((6, 6))
    evaluate_system(system.data, 0.0, q, v, PART_COUPLING, force, mass)
    # the rails must supply m a_u towards the curve centre: the frame force is its opposite
    expected = -1850.0 * unbalanced_lateral_acceleration(speed, radius, cant)
    assert force[1] == pytest.approx(expected, rel=1e-6)
    # and gravity with the centripetal part presses it into the canted track plane
    phi = np.arcsin(cant / 1.5)
    assert force[2] == pytest.approx(-1850.0 * (GRAVITY * np.cos(phi)
                                                + speed**2 / radius * np.sin(phi)), rel=1e-6)
