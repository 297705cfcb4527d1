"""The co-running track (solver.track.co_running): rail and slab masses under each wheel on
pad and foundation, against references computed here from the same parameters only:
- the wheel-rail forces load the rails, which add to the irregularities and nothing else;
- statics: each rail deflects by the wheel load times the series compliance of its supports;
- dynamics: the rig's vertical bounce is an eigenfrequency of the linear chain wheelset -
  Hertz spring - rail - pad - slab - foundation;
- the 0.4 m harmonic wave on the car still peaks at the passing frequency;
- the mass matrix is block-diagonal in the blocks the integrators rely on;
- bad input names the field.
"""

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from solver.case import load_case
from solver.contact.wheelset import F_ACTIVE, F_ANGLE, F_FY, F_FZ, F_NORMAL, F_PEN
from solver.dynamics.integrators import GeneralizedAlpha
from solver.dynamics.integrators.common import PART_ALL
from solver.dynamics.case import RunCase
from solver.dynamics.run import prepare_run, run_case
from solver.dynamics.system import EVENT_NAMES, EVENT_LIFT_OFF, evaluate_system
from flexwheelset.errors import InputError
from solver.results import read_results
from solver.results.summary import MAX_SEGMENT, summarize
from solver.track.co_running import RAIL_Y, RAIL_Z, SLAB_Z, CoRunningTrack

CASES = Path(__file__).resolve().parents[1] / "cases" / "validation"
CO_RUNNING = 'track.rails="co-running"'


def _prepared(name, *overrides):
    return prepare_run(load_case(CASES / f"{name}.toml", RunCase, list(overrides)).value)


def _wheel_forces(out):
    """Per side the wheel's summed lateral and vertical contact force (N, on the wheel)."""
    active = out[:, :, F_ACTIVE] != 0.0
    return (np.where(active, out[:, :, F_FY], 0.0).sum(axis=1),
            np.where(active, out[:, :, F_FZ], 0.0).sum(axis=1))


def test_the_rails_take_the_wheel_forces_and_add_their_displacement_to_the_irregularity():
    # exact (bit for bit): with the rails at rest in their design position the co-running
    # system's wheelset forces are the rigid rails', and each rail's force is minus its wheel's
    rigid = _prepared("static", "case.duration_s=0.01").system
    track = _prepared("static", "case.duration_s=0.01", CO_RUNNING).system
    n_rigid, n_track = rigid.q0.size, track.q0.size
    assert n_track == n_rigid + 4 * 2 * 4  # 4 wheelsets, 2 wheels, rail and slab y, z
    keep = [track.coordinate_names.index(name) for name in rigid.coordinate_names]
    q, v = np.zeros(n_track), np.zeros(n_track)
    q[keep], v[keep] = rigid.q0, rigid.v0
    f_rigid, f_track = np.zeros(n_rigid), np.zeros(n_track)
    evaluate_system(rigid.data, 0.0, rigid.q0, rigid.v0, PART_ALL, f_rigid,
                    np.zeros((n_rigid, n_rigid)))
    mass = np.zeros((n_track, n_track))
    evaluate_system(track.data, 0.0, q, v, PART_ALL, f_track, mass)
    np.testing.assert_array_equal(f_track[keep], f_rigid)
    params = track.co_running
    for w in range(4):
        fy, fz = _wheel_forces(track.data.contact_out[w])
        for side, name in enumerate("left right".split()):
            first = track.coordinate_names.index(f"wheelset{w + 1}.{name}_rail_y")
            assert first == track.data.ws_rail_start[w] + 4 * side
            assert f_track[first + RAIL_Y] == -fy[side]
            assert f_track[first + RAIL_Z] == -fz[side]
            assert mass[first + RAIL_Z, first + RAIL_Z] == params.rail_mass_kg
            assert mass[first + SLAB_Z, first + SLAB_Z] == params.slab_mass_kg
    # a rail displaced by 0.1 mm moves its wheel's contact as the same irregularity would:
    # the kernel's rail input is the sum
    first = track.data.ws_rail_start[0]
    q[first + RAIL_Z] = -1e-4
    evaluate_system(track.data, 0.0, q, v, 0, f_track, mass)
    assert track.data.ws_rails[0][0, 1] == -1e-4
    assert track.data.ws_rails[0][1, 1] == 0.0


def test_the_mass_matrix_is_zero_outside_the_problems_mass_blocks():
    """The integrators skip the mass matrix outside Problem.mass_blocks (generalized-alpha's
    residual): at a state off the design position (every coordinate moved, bodies rolled,
    pitched and yawed) every entry outside the blocks is exactly zero, and the blocks cover
    each coordinate once."""
    system = _prepared("static", "case.duration_s=0.01", CO_RUNNING).system
    n = system.q0.size
    rng = np.random.default_rng(3)
    q = system.q0 + 1e-3 * rng.standard_normal(n)
    v = system.v0 + 1e-2 * rng.standard_normal(n)
    mass = np.zeros((n, n))
    evaluate_system(system.data, 0.0, q, v, PART_ALL, np.zeros(n), mass)
    inside = np.zeros((n, n), dtype=bool)
    covered = np.zeros(n, dtype=int)
    for first, size in system.problem.mass_blocks:
        inside[first:first + size, first:first + size] = True
        covered[first:first + size] += 1
    assert np.all(covered == 1)
    assert np.count_nonzero(mass[~inside]) == 0
    assert np.count_nonzero(mass[inside]) > 0


@pytest.mark.parametrize("layers", [2, 1])
def test_the_settled_car_deflects_each_rail_by_load_times_series_compliance(layers):
    # 0.5 % (the task): pad and foundation carry the wheel load in series, laterally and
    # vertically (one layer: the pad alone); the Newton tolerance of the settling (1e-9 of
    # the load) is far below it. The car must start in equilibrium.
    prepared = _prepared("static", "case.duration_s=0.01", CO_RUNNING,
                         f"track.co_running.layers={layers}")
    system = prepared.system
    params = system.co_running
    vertical = 1 / params.pad_vertical_stiffness_n_m
    lateral = 1 / params.pad_lateral_stiffness_n_m
    if layers == 2:
        vertical += 1 / params.foundation_vertical_stiffness_n_m
        lateral += 1 / params.foundation_lateral_stiffness_n_m
    for w in range(4):
        fy, fz = _wheel_forces(system.data.contact_out[w])
        for side in range(2):
            first = system.data.ws_rail_start[w] + 2 * layers * side
            assert fz[side] > 60e3
            assert system.q0[first + RAIL_Z] == pytest.approx(-fz[side] * vertical, rel=0.005)
            assert system.q0[first + RAIL_Y] == pytest.approx(-fy[side] * lateral, rel=0.005)
            if layers == 2:
                assert system.q0[first + SLAB_Z] == pytest.approx(
                    -fz[side] / params.foundation_vertical_stiffness_n_m, rel=0.005)
    # the bodies were lowered with the rails, so the suspension is in the static state it
    # has on rigid rails: the vertical accelerations at t = 0 are the rigid rails' ones (those
    # of the bogies, 0.15 m/s^2, are the suspension preloads' own) within 1 %, and the rails'
    # and slabs' are nil (1e-3 m/s^2 is 1e-7 of their support forces over their masses)
    rigid = _prepared("static", "case.duration_s=0.01")
    names = system.coordinate_names
    for i, name in enumerate(rigid.system.coordinate_names):
        if name.endswith("z") and not name.startswith("wheelset"):
            assert prepared.integrator.a[names.index(name)] == pytest.approx(
                rigid.integrator.a[i], rel=0.01, abs=1e-3), name
    track = [i for i, name in enumerate(names) if "_rail_" in name or "_slab_" in name]
    assert np.abs(prepared.integrator.a[track]).max() < 1e-3


def _chain_frequencies(masses, springs):
    """Undamped eigenfrequencies (Hz) of masses in a chain, springs[i] between mass i and
    i + 1 (the last one to the ground)."""
    n = len(masses)
    stiffness = np.zeros((n, n))
    for i, k in enumerate(springs):
        stiffness[i, i] += k
        if i + 1 < n:
            stiffness[i + 1, i + 1] += k
            stiffness[i, i + 1] -= k
            stiffness[i + 1, i] -= k
    eigenvalues = scipy.linalg.eigh(stiffness, np.diag(masses), eigvals_only=True)
    return np.sqrt(eigenvalues) / (2 * np.pi)


def _peak_frequency(signal, dt):
    """Frequency (Hz) of the highest peak of the Hann-windowed, 16 x zero-padded spectrum."""
    x = (signal - signal.mean()) * np.hanning(signal.size)
    n = 16 * signal.size
    spectrum = np.abs(np.fft.rfft(x, n))
    return np.fft.rfftfreq(n, dt)[np.argmax(spectrum)]


def test_the_rig_bounces_at_the_eigenfrequency_of_the_wheel_rail_slab_chain():
    # 2 % (the task: the spectral resolution of the run). The reference: per wheel half the
    # wheelset's mass on the linearised Hertz spring 3/2 Q / delta at its static load (along
    # the contact normal, so cos^2 of the contact angle vertically), the rail mass, the pad,
    # the slab mass and the foundation; undamped (pad and foundation damping set to zero), so
    # that the free vibration rings through the record. The run's wheelset is released 20 um
    # above its static height: small against the 0.1 mm Hertz approach (linear), and it
    # excites the bounce of the wheelset on the track, the lowest mode of the chain.
    undamped = [f"track.co_running.{key}=0" for key in (
        "pad_vertical_damping_n_s_m", "pad_lateral_damping_n_s_m",
        "foundation_vertical_damping_n_s_m", "foundation_lateral_damping_n_s_m")]
    dt, duration = 2e-4, 0.8
    prepared = _prepared("klingel", "contact.wheel_profile=S1002", "case.speed_kmh=20",
                         "case.initial_lateral_shift_m=0", f"case.duration_s={duration}",
                         f"integrator.dt_s={dt}", CO_RUNNING, *undamped)
    system = prepared.system
    out = system.data.contact_out[0]
    hertz = []
    for side in range(2):
        main = np.argmax(out[side, :, F_NORMAL])
        row = out[side, main]
        hertz.append(1.5 * row[F_NORMAL] / row[F_PEN] * np.cos(row[F_ANGLE]) ** 2)
    params = system.co_running
    masses = [system.vehicle.bodies[0].mass / 2, params.rail_mass_kg, params.slab_mass_kg]
    springs = [np.mean(hertz), params.pad_vertical_stiffness_n_m,
               params.foundation_vertical_stiffness_n_m]
    expected = _chain_frequencies(masses, springs)
    q0 = system.q0.copy()
    z = system.coordinate_names.index("wheelset1.z")
    q0[z] += 2e-5
    integrator = GeneralizedAlpha(system.problem, 0.0, q0, system.v0, dt, rho_inf=1.0,
                                  newton_tol=1e-7)
    heights = [q0[z]]
    for _ in range(int(round(duration / dt))):
        status, _ = integrator.advance(1)
        assert status == 0
        heights.append(integrator.q[z])
    measured = _peak_frequency(np.array(heights), dt)
    assert measured == pytest.approx(expected[0], rel=0.02), (measured, expected)


def test_the_harmonic_short_wave_on_the_co_running_track(tmp_path):
    # one Welch bin (as the rigid rails' test): the vertical force peaks at v / (3.6 l);
    # the numbers against rigid rails are printed for the README (pytest -s). Two 0.5 s car
    # runs, about 7 s once the kernels are compiled.
    speed = 250.0
    passing = speed / (3.6 * 0.4)
    report = {}
    for rails in ("rigid", "co-running"):
        loaded = load_case(CASES / "harmonic.toml", RunCase,
                           [f"case.speed_kmh={speed}", "case.duration_s=0.5",
                            f'track.rails="{rails}"'])
        out = tmp_path / f"{rails}.h5"
        assert run_case(loaded, out).ok
        results = read_results(out)
        rate = 1.0 / np.median(np.diff(results.time))
        bin_hz = rate / min(MAX_SEGMENT, results.time.size)
        summary = summarize(results)
        late = results.time > 0.1
        q = np.array([results.totals[w]["vertical_force_n"][late] for w in results.wheel_names])
        lift_offs = sum(1 for e in results.events if e[1] == EVENT_NAMES[EVENT_LIFT_OFF])
        report[rails] = (float(np.ptp(q, axis=1).max()), lift_offs)
        for wheel in summary["wheels"]:
            assert abs(wheel["vertical_force_n"]["dominant_hz"][0] - passing) <= bin_hz, (
                rails, wheel["name"])
        if rails == "co-running":
            for wheel in summary["wheels"]:
                assert wheel["static_rail_deflection_m"] < -5e-4
    print("\nQ peak-to-peak (N, largest wheel) and lift-offs, 0.4 m / 0.04 mm at 250 km/h:",
          report)
    # the track's flexibility and damping lower the dynamic wheel load
    assert report["co-running"][0] < report["rigid"][0]
    assert report["co-running"][1] == 0


@pytest.mark.parametrize("setting, message", [
    ('track.co_running.pad_vertical_stiffness_n_m=-1',
     "track.co_running.pad_vertical_stiffness_n_m: -1"),
    ('track.co_running.foundation_lateral_damping_n_s_m=-5',
     "track.co_running.foundation_lateral_damping_n_s_m: -5"),
    ('track.co_running.layers=3', "track.co_running.layers"),
    ('track.co_running.rail_mass=100', "track.co_running.rail_mass"),
    ('track.rails="elastic"', "track.rails"),
])
def test_bad_co_running_track_input_names_the_field(setting, message):
    with pytest.raises(InputError, match=message.replace(".", r"\.")):
        load_case(CASES / "static.toml", RunCase, [setting])


def test_the_defaults_are_the_slab_tracks_point_values():
    # the derivation of the module docstring, by hand: beta = (u / 4 EI)^(1/4) with
    # u = 60 MN/m / 0.65 m and EI = 206 GPa x 3.217e-5 m^4, carrying length 2 / beta
    beta = (60e6 / 0.65 / (4 * 206e9 * 3.217e-5)) ** 0.25
    length = 2 / beta
    assert length == pytest.approx(1.464, abs=1e-3)
    track = CoRunningTrack()
    assert track.rail_mass_kg == pytest.approx(60.64 * length, rel=1e-3)
    assert track.pad_vertical_stiffness_n_m == pytest.approx(60e6 * length / 0.65, rel=1e-3)
    assert track.coordinates_per_wheel == 4
    assert CoRunningTrack(layers=1).vertical_compliance() == 1 / track.pad_vertical_stiffness_n_m
