"""The wheelset contact kernel: both wheels, all patches, normal and creep forces (contracts.md).

``build_wheelset_contact`` turns the profiles and the track layout into flat tables once;
``evaluate_wheelset`` (numba, no allocation) is called at every evaluation of the dynamics:
contact search (geometry.py), Hertz normal contact (hertz.py), creepages from the relative
velocity of the wheel and rail material points, creep forces (creep.py).

Sign conventions (stated once, docs/theory.md):
- creepage = (velocity of the wheel material point - velocity of the rail material point at
  the contact, in the contact plane) / rolling speed V; spin creepage = (wheel - rail angular
  velocity) . n / V in 1/m, n the contact normal pointing from the rail into the wheel (the
  rails do not turn here: their angular velocity is zero). V is Kalker's rolling speed, the
  mean of the two surfaces' speeds relative to the contact point (``rolling_speed``), by
  default; the forward speed of the wheelset with ``creepage="vehicle-speed"``.
- contact-plane axes: x along the track, lateral = n x x ... written (0, n_z, -n_y), the
  in-plane direction closest to the track's +y (left) for both wheels.
- forces are ON THE WHEEL; the total (normal + creep) force is given in the track frame.
- the contact angle is positive towards the flange on both wheels.
"""

from dataclasses import dataclass

import numpy as np
from numba import njit

from solver.contact import NORMAL_MODELS, TANGENTIAL_MODELS
from solver.contact.creep import creep_forces
from solver.contact.geometry import (
    FR_A, FR_C, N_FRAME, N_PATCH, P_CURVATURE_Y, P_GAP, P_HERTZIAN, P_KF, P_LEFT,
    P_PENETRATION, P_RIGHT, R_YR,
    TrackLayout, candidate_point, place_rail, place_wheel, search_wheel, separation_across,
    set_frame,
)
from solver.contact.hertz import hertz_from_penetration, max_pressure
from solver.contact.kik_piotrowski import kik_piotrowski
from flexwheelset.errors import InputError

MAX_PATCHES = 4
N_SEPARATION = 41  # samples of the separation across a patch for Kik-Piotrowski

# Fields of out[wheel, patch, :] (contracts.md); F_HERTZIAN is 1.0 for a Hertzian patch and
# 0.0 for one of several minima under a common approach or a conformal one; F_CURVATURE_X/Y
# are the relative curvatures A, B (1/m) the normal contact used.
(F_ACTIVE, F_NORMAL, F_FX, F_FY, F_FZ, F_PX, F_PY, F_PZ, F_XI_X, F_XI_Y, F_SPIN, F_PEN,
 F_A, F_B, F_AREA, F_ANGLE, F_RADIUS, F_YW, F_YR, F_P0, F_TX, F_TY, F_MZ, F_HERTZIAN,
 F_CURVATURE_X, F_CURVATURE_Y) = range(26)
N_FIELDS = 26

# Layout of ``params`` (float64 array); per-wheel entries take two slots (left, right).
PA_WHEEL_Y0 = 0  # 2: axle coordinate of the first wheel sample, m
PA_WHEEL_CENTRE = 2  # 2: axle coordinate of the tape circles, m
PA_WHEEL_N = 4  # 2: number of wheel samples
PA_RAIL_Y0 = 6  # 2: track lateral coordinate of the first rail sample, m
PA_RAIL_Z0 = 8  # 2: vertical offset of the rail tables, m
PA_RAIL_N = 10  # 2: number of rail samples
PA_WHEEL_DY, PA_RAIL_DY = 12, 13  # grid spacings, m
PA_E, PA_NU, PA_G, PA_MU = 14, 15, 16, 17  # Young's modulus (Pa), Poisson, shear modulus, friction
PA_TANGENTIAL, PA_NORMAL, PA_STRIDE = 18, 19, 20  # model codes, coarse search step (samples)
PA_CREEPAGE = 21  # code from CREEPAGE_DEFINITIONS
N_PARAMS = 22

# What the creepages are divided by (``rolling_speed``).
CREEPAGE_DEFINITIONS = {"kalker": 0, "vehicle-speed": 1}

# Columns of the ``elastic`` rows (elastic[wheel, :], contracts.md): displacement of the
# tape-circle centre (m), elastic rotation (rad), elastic velocity of the contact point (m/s),
# elastic angular velocity of the wheel at the contact (rad/s); wheelset non-rotating frame.
E_DISPLACEMENT, E_ROTATION, E_VELOCITY, E_ANGULAR_VELOCITY = 0, 3, 6, 9
N_ELASTIC = 12

# Below this forward speed (m/s) creepages are not defined; they and the creep forces are zero.
V_MIN = 1.0e-3


@dataclass(frozen=True)
class WheelsetContact:
    """Everything the kernel needs, built once (``build_wheelset_contact``).

    tables : tuple of arrays (wheels, rails, frame, coarse, patches, separation), the kernel's
        inputs and its work space; params : float64[N_PARAMS] (PA_* layout); layout : the
        track layout;
    wheels, rails : the placed wheels and rails (left, right); flange_back_offsets (m) and
        rail_inclinations (tangent) as used; names : the four profile names (left wheel, right
        wheel, left rail, right rail).
    """

    tables: tuple
    params: np.ndarray
    layout: TrackLayout
    wheels: tuple
    rails: tuple
    flange_back_offsets: tuple
    rail_inclinations: tuple
    names: tuple


def flange_back_offset(profile):
    """Distance from the flange back to the tape circle of a wheel profile, m.

    Measured by the reader on the file's points (flexwheelset/profiles/_wheel_frame.py) and
    recorded as ``metadata["flange_back_offset_m"]``, with ``metadata["flange_back"]`` saying
    whether it was measured or, for a file without the flange back, assumed. A Profile made
    in code without that record starts at its flange back.

    Parameters
    ----------
    profile : Profile
        Wheel profile.

    Returns
    -------
    float
        Offset in m (positive).
    """
    if "flange_back_offset_m" in profile.metadata:
        return float(profile.metadata["flange_back_offset_m"])
    first = profile.metadata.get("points_y_range_m", (profile.y[0], profile.y[-1]))[0]
    return float(-first)


def rail_inclination(profile, requested):
    """Inclination (tangent) to give a rail: ``requested``, or the file's own cant for 0.

    Rail profiles are upright (the reader turns a canted file back and records the angle in
    ``metadata["inclination_in_file_rad"]``). ``requested = 0`` means "the cant is already in
    the profile": the recorded cant is applied again, so a canted file gives the same track
    with 0 or with its own inclination.

    Parameters
    ----------
    profile : Profile
        Rail profile.
    requested : float
        Inclination asked for (tangent, e.g. 1/40), >= 0.

    Returns
    -------
    float
        Tangent of the inclination applied.
    """
    if requested < 0.0:
        raise InputError(f"rail inclination {requested}: must not be negative (1/40, 1/20 or 0)")
    if requested == 0.0:
        return float(np.tan(profile.metadata.get("inclination_in_file_rad", 0.0)))
    return float(requested)


def _pad(arrays):
    """Stack 2-D arrays of equal width into one 3-D array, shorter ones padded with NaN."""
    n = max(a.shape[0] for a in arrays)
    out = np.full((len(arrays), n, arrays[0].shape[1]), np.nan)
    for i, a in enumerate(arrays):
        out[i, : a.shape[0]] = a
    return out


def build_wheelset_contact(wheel_left, rail_left, *, wheel_right=None, rail_right=None,
                           layout=TrackLayout(), radius_left=0.46, radius_right=None,
                           flange_back_offset_left=None, flange_back_offset_right=None,
                           shear_modulus=82e9, poisson=0.28, friction=0.3,
                           tangential="fastsim", normal="hertz", creepage="kalker",
                           search_step=1.0e-3, spacing=1.0e-4):
    """Prepare the wheelset contact kernel for a pair of wheels on a pair of rails.

    Parameters
    ----------
    wheel_left, rail_left : Profile
        Left wheel and rail profiles; also the right ones unless given.
    wheel_right, rail_right : Profile, optional
        Right wheel and rail profiles (defined as left profiles and mirrored).
    layout : TrackLayout
        Gauge, gauge height, rail inclination (0: the cant is in the rail file), flange-back.
    radius_left, radius_right : float
        Nominal (tape-circle) radii, m; the right one defaults to the left.
    flange_back_offset_left, flange_back_offset_right : float, optional
        Distance from flange back to tape circle, m (default: ``flange_back_offset``).
    shear_modulus : float
        G, Pa (both bodies); Young's modulus is 2 G (1 + nu).
    poisson : float
        Poisson's ratio nu.
    friction : float
        Coefficient of friction mu.
    tangential, normal : str
        Model names from TANGENTIAL_MODELS and NORMAL_MODELS.
    creepage : str
        Definition from CREEPAGE_DEFINITIONS: "kalker" (over the rolling speed, the default)
        or "vehicle-speed" (over the forward speed); see ``rolling_speed``.
    search_step : float
        Coarse step of the contact search along the wheel, m.
    spacing : float
        Grid spacing of the wheel and rail tables, m.

    Returns
    -------
    WheelsetContact
    """
    if tangential not in TANGENTIAL_MODELS:
        raise InputError(f"tangential model '{tangential}': expected one of "
                         f"{', '.join(TANGENTIAL_MODELS)}")
    if normal not in NORMAL_MODELS:
        raise InputError(f"normal model '{normal}': expected one of {', '.join(NORMAL_MODELS)}")
    if creepage not in CREEPAGE_DEFINITIONS:
        raise InputError(f"creepage definition '{creepage}': expected one of "
                         f"{', '.join(CREEPAGE_DEFINITIONS)}")
    for name, value in (("shear modulus", shear_modulus), ("friction", friction)):
        if not value > 0.0:
            raise InputError(f"{name} {value}: must be positive")
    if not 0.0 <= poisson < 0.5:
        raise InputError(f"Poisson's ratio {poisson}: expected 0 <= nu < 0.5")
    wheel_profiles = (wheel_left, wheel_right or wheel_left)
    rail_profiles = (rail_left, rail_right or rail_left)
    radii = (radius_left, radius_right if radius_right is not None else radius_left)
    offsets = tuple(o if o is not None else flange_back_offset(p) for o, p in
                    zip((flange_back_offset_left, flange_back_offset_right), wheel_profiles))
    inclinations = tuple(rail_inclination(p, layout.rail_inclination) for p in rail_profiles)
    wheels = tuple(place_wheel(p, layout, side, r, o, spacing)
                   for side, (p, r, o) in enumerate(zip(wheel_profiles, radii, offsets)))
    rails = tuple(place_rail(p, TrackLayout(layout.gauge, layout.gauge_height, inc,
                                            layout.flange_back), side, spacing)
                  for side, (p, inc) in enumerate(zip(rail_profiles, inclinations)))
    stride = max(1, int(round(search_step / spacing)))
    params = np.zeros(N_PARAMS)
    for i in range(2):
        params[PA_WHEEL_Y0 + i] = wheels[i].y0
        params[PA_WHEEL_CENTRE + i] = wheels[i].centre_y
        params[PA_WHEEL_N + i] = wheels[i].table.shape[0]
        params[PA_RAIL_Y0 + i] = rails[i].y0
        params[PA_RAIL_Z0 + i] = -radii[i] - rails[i].top_z  # rail top at the tape circle
        params[PA_RAIL_N + i] = rails[i].table.shape[0]
    params[PA_WHEEL_DY] = spacing
    params[PA_RAIL_DY] = spacing
    params[PA_G], params[PA_NU], params[PA_MU] = shear_modulus, poisson, friction
    params[PA_E] = 2.0 * shear_modulus * (1.0 + poisson)
    params[PA_TANGENTIAL] = TANGENTIAL_MODELS[tangential]
    params[PA_NORMAL] = NORMAL_MODELS[normal]
    params[PA_STRIDE] = stride
    params[PA_CREEPAGE] = CREEPAGE_DEFINITIONS[creepage]
    n_wheel = max(w.table.shape[0] for w in wheels)
    tables = (_pad([w.table for w in wheels]), _pad([r.table for r in rails]),
              np.zeros((2, N_FRAME)), np.zeros((2, n_wheel // stride + 2)),
              np.zeros((2, MAX_PATCHES, N_PATCH)), np.zeros((2, 2, N_SEPARATION)))
    _touch_design_position(tables, params)
    names = tuple(p.name for p in wheel_profiles + rail_profiles)
    return WheelsetContact(tables=tables, params=params, layout=layout, wheels=wheels,
                           rails=rails, flange_back_offsets=offsets,
                           rail_inclinations=inclinations, names=names)


def _touch_design_position(tables, params):
    """Set the rails' vertical offsets so that the centred wheelset touches both at z = 0."""
    pose, rails, elastic = np.zeros(4), np.zeros((2, 4)), np.zeros((2, N_ELASTIC))
    gaps = np.empty(2)
    for _ in range(6):
        wheel_gaps(tables, params, pose, rails, elastic, gaps)
        for i in range(2):
            if gaps[i] >= 0.5:
                raise InputError(f"{('left', 'right')[i]} wheel does not reach its rail in the "
                                 "centred position: check gauge, flange-back distance and "
                                 "flange-back offset")
            # the normal gap closes by a vertical rail shift of gap / n_z
            nz = _touching_point(tables, params, i)[5]
            params[PA_RAIL_Z0 + i] += gaps[i] / nz
        if np.all(np.abs(gaps) < 1e-10):
            return


@njit(cache=True, _nrt=False)
def _place_wheel_frames(tables, params, pose, rails, elastic):
    """Fill both wheels' frame rows from the wheelset pose, rail displacements and elastic state.

    The elastic displacement moves the wheel's profile (wheelset non-rotating frame), the
    elastic rotations add to its roll (x) and yaw (z) about its own tape-circle centre before
    the search (paper eq. 6, hypothesis 1: the profile shape itself does not deform).
    """
    if elastic.shape[1] != N_ELASTIC:
        raise ValueError("contact kernel: the elastic rows need N_ELASTIC = 12 columns")
    frame = tables[2]
    y, z, roll, yaw = pose[0], pose[1], pose[2], pose[3]
    cr, sr, cy, sy = np.cos(roll), np.sin(roll), np.cos(yaw), np.sin(yaw)
    for i in range(2):
        bx = elastic[i, 0]
        by = params[PA_WHEEL_CENTRE + i] + elastic[i, 1]
        bz = elastic[i, 2]
        # A = Rz(yaw) Rx(roll) applied to the wheel centre in the wheelset frame
        frame[i, 0] = cy * bx - sy * cr * by + sy * sr * bz
        frame[i, 1] = y + sy * bx + cy * cr * by - cy * sr * bz
        frame[i, 2] = z + sr * by + cr * bz
        set_frame(frame[i], frame[i, 0:3], roll + elastic[i, 3], yaw + elastic[i, 5], rails[i, 0],
                  rails[i, 1] + params[PA_RAIL_Z0 + i])


@njit(cache=True, _nrt=False)
def wheel_gaps(tables, params, pose, rails, elastic, gaps):
    """Smallest gap of each wheel to its rail (m, negative = overlap), for kinematic solutions.

    Parameters
    ----------
    tables, params : from ``build_wheelset_contact``.
    pose : float64[4]
        y, z, roll, yaw of the wheelset (contracts.md).
    rails : float64[2, 4]
        Rail displacements dy, dz (and rates, unused here).
    elastic : float64[2, N_ELASTIC]
        Elastic state per wheel (contracts.md), zeros for a rigid wheelset.
    gaps : float64[2]
        Output; +1.0 for a wheel with no point above its rail. The deepest patch (or the
        smallest gap) of wheel i is left in ``tables[4][i, 0]`` and its sample index in P_KF.
    """
    _place_wheel_frames(tables, params, pose, rails, elastic)
    wheels, rail_tables, frame, coarse, patches, separation = tables
    stride = int(params[PA_STRIDE])
    for i in range(2):
        wheel = wheels[i, : int(params[PA_WHEEL_N + i])]
        rail = rail_tables[i, : int(params[PA_RAIL_N + i])]
        n_found, best_gap, best_kf = search_wheel(
            wheel, params[PA_WHEEL_Y0 + i], params[PA_WHEEL_DY], params[PA_WHEEL_CENTRE + i],
            frame[i], rail, params[PA_RAIL_Y0 + i], params[PA_RAIL_DY], stride, coarse[i],
            patches[i])
        gaps[i] = best_gap
        patches[i, 0, P_KF] = best_kf
        patches[i, 0, P_GAP] = best_gap


@njit(cache=True, _nrt=False)
def evaluate_wheelset(tables, params, pose, velocity, rails, elastic, out):
    """Contact patches and forces of both wheels of a wheelset (contracts.md).

    Parameters
    ----------
    tables, params : from ``build_wheelset_contact``.
    pose : float64[4]
        y, z, roll, yaw of the wheelset centre relative to the track frame (m, m, rad, rad);
        z = 0 is the centred wheelset touching both rails, penetration grows as z goes down.
    velocity : float64[6]
        Forward speed V, y_dot, z_dot (m/s), roll_dot, yaw_dot, spin rate about the axle
        (rad/s; V / r0 at pure rolling).
    rails : float64[2, 4]
        Per rail (left, right) dy, dz (m), dy_dot, dz_dot (m/s): displacement from the design
        position and its rate (the rail material velocity).
    elastic : float64[2, N_ELASTIC]
        Per wheel (E_* columns): elastic displacement of the tape-circle centre carrying the
        profile (3, m), elastic rotation (3, rad; x adds to roll, z to yaw, about that centre),
        elastic velocity of the contact point (3, m/s), elastic angular velocity of the wheel
        at the contact (3, rad/s), all in the wheelset's non-rotating frame; zeros for a rigid
        wheelset. Each wheel spins about its own elastically displaced and tilted axis, and
        the elastic velocity and angular velocity are added to that motion (for a deflection
        standing still in space they are zero).
    out : float64[2, MAX_PATCHES, N_FIELDS]
        Output rows F_*: forces on the wheel in the track frame, contact point relative to the
        wheelset centre in the track frame, creepages, penetration, semi-axes, contact angle,
        rolling radius, profile coordinates, peak pressure, contact-plane creep forces.
    """
    _place_wheel_frames(tables, params, pose, rails, elastic)
    wheels, rail_tables, frame, coarse, patches, separation = tables
    stride = int(params[PA_STRIDE])
    E, nu, G, mu = params[PA_E], params[PA_NU], params[PA_G], params[PA_MU]
    model = int(params[PA_TANGENTIAL])
    normal_model = int(params[PA_NORMAL])
    definition = int(params[PA_CREEPAGE])
    speed = velocity[0]
    roll, yaw = pose[2], pose[3]
    cr, sr, cy, sy = np.cos(roll), np.sin(roll), np.cos(yaw), np.sin(yaw)
    # Angular velocity in the track frame: yaw rate about z and roll rate about the yawed x
    # axis turn the wheelset about its centre; the spin turns each wheel about its own axis
    # A_i e_y through its centre, both as displaced and tilted elastically (the rim runs
    # through the deformed shape, which is still in the non-rotating frame).
    spin_rate = velocity[5]
    wx, wy, wz = velocity[3] * cy, velocity[3] * sy, velocity[4]
    out[:, :, :] = 0.0
    for i in range(2):
        wheel_frame = frame[i]
        spin_x = spin_rate * wheel_frame[FR_A + 1]
        spin_y = spin_rate * wheel_frame[FR_A + 4]
        spin_z = spin_rate * wheel_frame[FR_A + 7]
        wheel = wheels[i, : int(params[PA_WHEEL_N + i])]
        rail = rail_tables[i, : int(params[PA_RAIL_N + i])]
        wheel_y0, wheel_centre = params[PA_WHEEL_Y0 + i], params[PA_WHEEL_CENTRE + i]
        rail_y0 = params[PA_RAIL_Y0 + i]
        n_found, _, _ = search_wheel(wheel, wheel_y0, params[PA_WHEEL_DY], wheel_centre, frame[i],
                                     rail, rail_y0, params[PA_RAIL_DY], stride, coarse[i],
                                     patches[i])
        side_sign = 1.0 if i == 0 else -1.0
        for j in range(n_found):
            kf = patches[i, j, P_KF]
            overlap = -patches[i, j, P_GAP]
            penetration = patches[i, j, P_PENETRATION]  # the overlap, shared if merged
            (_, px, py, pz, ny, nz, radius, y_w, cos_radial) = candidate_point(
                wheel, wheel_y0, params[PA_WHEEL_DY], wheel_centre, frame[i], rail, rail_y0,
                params[PA_RAIL_DY], kf)
            # wheel curvature along the rolling direction (Meusnier), rail straight
            curvature_x = 0.5 * cos_radial / radius
            if normal_model == 0:
                normal_force, a, b = hertz_from_penetration(
                    curvature_x, patches[i, j, P_CURVATURE_Y], penetration, E, nu)
                area, p_max = np.pi * a * b, max_pressure(normal_force, a, b)
            else:
                separation_across(wheel, wheel_y0, params[PA_WHEEL_DY], wheel_centre, frame[i],
                                  rail, rail_y0, params[PA_RAIL_DY], kf, patches[i, j, P_LEFT],
                                  patches[i, j, P_RIGHT], separation[i, 0], separation[i, 1])
                normal_force, a, b, area, p_max, _ = kik_piotrowski(
                    separation[i, 0], separation[i, 1], curvature_x, penetration, E, nu)
            # contact point: halfway between the wheel point and the rail surface
            px_c = px
            py_c = py + 0.5 * overlap * ny
            pz_c = pz + 0.5 * overlap * nz
            rx, ry, rz = px_c, py_c - pose[0], pz_c - pose[1]
            qx, qy, qz = (px_c - wheel_frame[FR_C], py_c - wheel_frame[FR_C + 1],
                          pz_c - wheel_frame[FR_C + 2])
            # relative velocity of the material points (wheel - rail), track frame
            dvx = (speed + wy * rz - wz * ry + spin_y * qz - spin_z * qy
                   + elastic_in_track_frame(elastic, i, E_VELOCITY, cr, sr, cy, sy, 0))
            dvy = (velocity[1] + wz * rx - wx * rz + spin_z * qx - spin_x * qz
                   + elastic_in_track_frame(elastic, i, E_VELOCITY, cr, sr, cy, sy, 1)
                   - rails[i, 2])
            dvz = (velocity[2] + wx * ry - wy * rx + spin_x * qy - spin_y * qx
                   + elastic_in_track_frame(elastic, i, E_VELOCITY, cr, sr, cy, sy, 2)
                   - rails[i, 3])
            # the wheel's angular velocity along n (n_x = 0): rigid, spin and elastic (the
            # rate of the elastic rotation Psi q at the contact, paper eq. 23)
            omega_y = (wy + spin_y
                       + elastic_in_track_frame(elastic, i, E_ANGULAR_VELOCITY, cr, sr, cy, sy, 1))
            omega_z = (wz + spin_z
                       + elastic_in_track_frame(elastic, i, E_ANGULAR_VELOCITY, cr, sr, cy, sy, 2))
            xi_x = xi_y = spin = 0.0
            rolling = rolling_speed(speed, dvx, definition)
            if abs(speed) > V_MIN and abs(rolling) > V_MIN:
                xi_x = dvx / rolling
                xi_y = (dvy * nz - dvz * ny) / rolling
                spin = (omega_y * ny + omega_z * nz) / rolling
            fx, fy, mz = creep_forces(model, xi_x, xi_y, spin, a, b, normal_force, mu, G, nu,
                                      rolling)
            row = out[i, j]
            row[F_ACTIVE] = 1.0
            row[F_NORMAL] = normal_force
            row[F_FX] = fx
            row[F_FY] = normal_force * ny + fy * nz
            row[F_FZ] = normal_force * nz - fy * ny
            row[F_PX], row[F_PY], row[F_PZ] = rx, ry, rz
            row[F_XI_X], row[F_XI_Y], row[F_SPIN] = xi_x, xi_y, spin
            row[F_PEN] = penetration
            row[F_A], row[F_B] = a, b
            row[F_AREA] = area
            row[F_ANGLE] = np.arctan2(-side_sign * ny, nz)
            row[F_RADIUS] = radius
            row[F_YW] = y_w
            row[F_YR] = rail_coordinate(rail, rail_y0, params[PA_RAIL_DY], py_c - rails[i, 0])
            row[F_P0] = p_max
            row[F_TX], row[F_TY], row[F_MZ] = fx, fy, mz
            row[F_HERTZIAN] = patches[i, j, P_HERTZIAN]
            row[F_CURVATURE_X] = curvature_x
            row[F_CURVATURE_Y] = patches[i, j, P_CURVATURE_Y]


@njit(cache=True, inline="always")
def rolling_speed(speed, slip_x, definition):
    """The speed creepages are divided by (m/s, signed as the forward speed).

    Kalker's definition (``definition`` 0; Kalker 1990, docs/references.md [Kalker 1990]):
    the rolling speed, the mean of the speeds of the wheel and the rail surface relative to
    the contact point. The contact point travels with the wheelset at the forward speed V
    and the rail material stands still, so the rail surface moves past it at -V and the
    wheel surface at slip_x - V, slip_x the longitudinal slip velocity (wheel - rail material
    point, m/s): the rolling speed is V - slip_x / 2, e.g. (V + omega r) / 2 for a wheel
    turning at omega. Only the longitudinal components enter; the lateral ones change the
    magnitude by the square of the lateral creepage. ``definition`` 1: the forward speed V.
    """
    if definition == 0:
        return speed - 0.5 * slip_x
    return speed


@njit(cache=True, inline="always")
def elastic_in_track_frame(elastic, i, first, cr, sr, cy, sy, component):
    """Track-frame component of wheel i's vector ``elastic[i, first:first + 3]`` (the elastic
    velocity E_VELOCITY, m/s, or angular velocity E_ANGULAR_VELOCITY, rad/s).

    The vector is given in the wheelset's non-rotating frame and turned by A = Rz(yaw) Rx(roll)
    (cr, sr, cy, sy: cosines and sines of roll and yaw).
    """
    vx, vy, vz = elastic[i, first], elastic[i, first + 1], elastic[i, first + 2]
    if component == 0:
        return cy * vx - sy * cr * vy + sy * sr * vz
    if component == 1:
        return sy * vx + cy * cr * vy - cy * sr * vz
    return sr * vy + cr * vz


@njit(cache=True, inline="always")
def rail_coordinate(rail, rail_y0, rail_dy, y):
    """Lateral coordinate on the rail profile (m) of track lateral coordinate ``y`` (m)."""
    t = (y - rail_y0) / rail_dy
    k = min(max(int(np.floor(t)), 0), rail.shape[0] - 2)
    u = t - k
    return (1.0 - u) * rail[k, R_YR] + u * rail[k + 1, R_YR]


def touching_point(contact, side):
    """``candidate_point`` of the smallest gap of wheel ``side`` found by the last search.

    After ``wheel_gaps`` the sample index of each wheel's smallest gap is in the first patch
    row; returns (gap, px, py, pz, ny, nz, radius, y_w, cos_radial) as ``candidate_point``.
    """
    return _touching_point(contact.tables, contact.params, side)


def _touching_point(tables, params, side):
    """``touching_point`` on the raw tables and params."""
    wheel = tables[0][side, : int(params[PA_WHEEL_N + side])]
    rail = tables[1][side, : int(params[PA_RAIL_N + side])]
    return candidate_point(wheel, params[PA_WHEEL_Y0 + side], params[PA_WHEEL_DY],
                           params[PA_WHEEL_CENTRE + side], tables[2][side], rail,
                           params[PA_RAIL_Y0 + side], params[PA_RAIL_DY],
                           tables[4][side, 0, P_KF])
