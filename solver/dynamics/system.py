"""The assembled vehicle on the track: flat arrays (`SystemData`) and its compiled equations.

The equations of motion M(x) x'' = f(t, x, x') of all bodies in trajectory coordinates
(solver.dynamics.bodies), with f the sum of
- the quadratic velocity vector of each body (gyroscopic, Coriolis; FFRF, paper eq. 18) and
  the modal elastic forces of a flexible wheelset (with the deformation standing in the
  yaw-roll frame, model "flexible-nonrotating": solver.flexible.ffrf.standing_inertia);
- gravity and the inertial force of the moving trajectory frame, m (g - a_frame) resolved in
  the canted track frame: a_frame = (dV/dt, V^2 kappa cos phi_t, -V^2 kappa sin phi_t) for
  curvature kappa and cant angle phi_t (solver.track.layout conventions); the Coriolis forces
  of the relative motion in the slowly turning frame (|2 V kappa y_dot| < 0.01 m/s^2) are
  left out;
- the suspension forces from the 3D positions and velocities of the attachment points
  (small rotations of the bodies, exact relative placement of the trajectory frames of the
  two bodies from the track geometry) with the generalized forces of virtual work
  (paper eqs. 6-7, 11, 13 for a rigid body);
- the wheel-rail forces of every wheelset from the contact kernel (solver.contact.wheelset),
  applied at the contact points with the exact rotation of the wheelset (eq. 7 with
  omega = G theta_dot), so that the longitudinal creep forces drive the spin;
- on the co-running track, the rail (and slab) masses under each wheel (solver.track.
  co_running): their coordinates follow their wheelset's, the wheel's contact force acts on
  its rail as the reaction and the rail's displacement and rate add to the irregularities.
On a flexible wheelset the ends of the force elements bound to a journal marker move with the
journal's elastic displacement and load its modes (solver.flexible.markers).
Everything per evaluation runs compiled on the arrays of `SystemData`, allocating nothing.
"""

from typing import NamedTuple

import numpy as np
from numba import njit

from solver.contact.wheelset import (F_ACTIVE, F_FX, F_FY, F_FZ, F_NORMAL, F_PX, F_PY, F_PZ,
                                     F_YW, evaluate_wheelset)
from solver.dynamics.flexible import add_contact_modal_forces, elastic_contact_inputs
from solver.dynamics.integrators.base import register_problem
from solver.dynamics.integrators.common import PART_ALL, PART_COUPLING, copy_into
from solver.flexible.ffrf import ffrf_inertia, modal_elastic_force, standing_inertia
from solver.flexible.markers import add_journal_modal_force, add_journal_motion
from solver.track.co_running import (RAIL_Y, RAIL_Z, add_rail_masses, add_rail_support_forces,
                                     wheel_track_start)
from solver.track.irregularities import rail_irregularity_at
from solver.track.layout import (T_CANT, T_CANT_DS, T_CURVATURE, T_HEADING, T_X, T_Y, T_Z,
                                 track_angular_velocity, track_at, track_rotation)
from solver.vehicle.elements import DAMPER, TRACTION_ROD, advance_element_state, element_force

# scalars[...]: S_SAMPLE_INTERVAL (s) > 0 makes commit_system record an output sample into
# SystemData.samples whenever the time reaches S_NEXT_SAMPLE
S_START, S_GRAVITY, S_T_COMMIT, S_DERAILMENT_Y, S_SAMPLE_INTERVAL, S_NEXT_SAMPLE = range(6)
N_SCALARS = 6
# frames[i, ...]: the trajectory frame of body i (row n_bodies: the vehicle's reference frame)
FR_S, FR_CURVATURE, FR_CANT, FR_CANT_DS = 0, 1, 2, 3
FR_POSITION, FR_ROTATION, FR_OMEGA = 4, 7, 16  # (3,), (3, 3) row-major, (3,) own axes
N_FRAME_FIELDS = 19
# events[k] = (time s, kind, wheel index 2 w + side)
# (wheel -1: not a wheel's event)
EVENT_LIFT_OFF, EVENT_CONTACT_REGAINED, EVENT_DERAILMENT, EVENT_UNCONVERGED = 1, 2, 3, 4
EVENT_NAMES = {EVENT_LIFT_OFF: "lift-off", EVENT_CONTACT_REGAINED: "contact regained",
               EVENT_DERAILMENT: "derailment",
               EVENT_UNCONVERGED: "step accepted without Newton convergence"}
MAX_EVENTS = 10000


class ForceElements(NamedTuple):
    """The force elements of the vehicle, ne of them (solver.vehicle.elements).

    kind, body_a, body_b (int64[ne]): element kind and the bodies it joins (nb: the vehicle's
        reference frame)
    point_a, point_b (float64[ne, 3]): attachment points from the body reference points (m)
    offset (float64[ne, 3]): nominal vector from the point on a to the point on b (m)
    params (float64[ne, N_ELEMENT_PARAMS]), state (float64[ne]): parameters, internal states
    """

    kind: np.ndarray
    body_a: np.ndarray
    body_b: np.ndarray
    point_a: np.ndarray
    point_b: np.ndarray
    offset: np.ndarray
    params: np.ndarray
    state: np.ndarray


class Samples(NamedTuple):
    """Output samples recorded by the compiled steps (commit_system), k of them so far.

    time (K,) s; contact (K, nw, 2, MAX_PATCHES, N_FIELDS) the kernel rows at the sample;
    coordinates, velocities (K, n); elastic (K, nw, 2, N_STATE) the flexible wheels' elastic
    state (solver.dynamics.flexible); count int64[1] = k. The run takes them out and resets
    count after each stretch of steps: recording them in compiled code spares the two calls
    from Python per sample (about 70 us for the car) that cost more than the sample itself.
    """

    time: np.ndarray
    contact: np.ndarray
    coordinates: np.ndarray
    velocities: np.ndarray
    elastic: np.ndarray
    count: np.ndarray


class SystemData(NamedTuple):
    """Flat arrays of the vehicle on the track (built once by solver.dynamics.assembly).

    bodies: tuple of FfrfBody (one per body; n = 0 for rigid ones)
    body_start, body_ndof (int64[nb]): first coordinate and number of coordinates per body
    body_x, body_height (float64[nb]): nominal position along the track from the vehicle
        reference and height of the reference point above the rail top (m)
    body_load (float64[nb, 6]): constant force and moment on each body (N, N m)
    body_wheelset (int64[nb]): wheelset index of the body, -1 if it is not a wheelset
    frames (float64[nb + 1, N_FRAME_FIELDS]): trajectory frames, filled at each evaluation
    elements: ForceElements, the suspension's force elements
    journals: solver.flexible.markers.JournalBinding, the element ends on the journals of
        flexible wheelsets (none bound in a rigid run)
    ws_body (int64[nw]): body index of each wheelset
    ws_rail_start (int64[nw]): first coordinate of the co-running track under wheelset w (its
        left wheel's rail, then the right's, solver.track.co_running.RAIL_*), -1 on rigid rails
    rail_params (float64[N_RAIL_PARAMS]): the co-running track's (zeros on rigid rails)
    contact_tables, contact_params: the contact kernel's tables and parameters
    contact_out (float64[nw, 2, MAX_PATCHES, N_FIELDS]): contact results of the last evaluation
    ws_pose, ws_velocity, ws_rails, elastic: kernel inputs (work)
    flexible: solver.dynamics.flexible.FlexibleWheels, the contact grids of flexible
        wheelsets (a grid without modes in a rigid run)
    track_table, irregularity_table: solver.track sampled tables
    speed_profile (float64[2, k]): times (s) and speeds (m/s), linear between, held after
    scalars (float64[N_SCALARS]): S_* entries
    events (float64[MAX_EVENTS, 3]), event_count (int64[1]), lifted (int64[nw, 2])
    samples: Samples, the output samples recorded since the run last took them
    work_*: scratch
    """

    bodies: tuple
    body_start: np.ndarray
    body_ndof: np.ndarray
    body_x: np.ndarray
    body_height: np.ndarray
    body_load: np.ndarray
    body_wheelset: np.ndarray
    frames: np.ndarray
    elements: tuple
    journals: tuple
    ws_body: np.ndarray
    ws_rail_start: np.ndarray
    rail_params: np.ndarray
    contact_tables: tuple
    contact_params: np.ndarray
    contact_out: np.ndarray
    ws_pose: np.ndarray
    ws_velocity: np.ndarray
    ws_rails: np.ndarray
    elastic: np.ndarray
    flexible: tuple
    track_table: np.ndarray
    irregularity_table: np.ndarray
    speed_profile: np.ndarray
    scalars: np.ndarray
    events: np.ndarray
    event_count: np.ndarray
    lifted: np.ndarray
    samples: tuple
    work_track: np.ndarray
    work_vector: np.ndarray
    work_rotation: np.ndarray
    work_element: np.ndarray


@njit(cache=True)
def vehicle_motion(profile, t):
    """Distance run (m), speed (m/s) and acceleration (m/s^2) of the trajectory at time t (s).

    profile: float64[2, k], times (ascending) and speeds; the speed is linear between the
    points and held before the first and after the last.
    """
    times, speeds = profile[0], profile[1]
    k = times.shape[0]
    if t <= times[0]:
        return speeds[0] * (t - times[0]) + speeds[0] * times[0], speeds[0], 0.0
    distance = speeds[0] * times[0]
    for j in range(k - 1):
        t0, t1 = times[j], times[j + 1]
        slope = (speeds[j + 1] - speeds[j]) / (t1 - t0)
        if t <= t1:
            tau = t - t0
            return distance + speeds[j] * tau + 0.5 * slope * tau * tau, speeds[j] + slope * tau, slope
        distance += 0.5 * (speeds[j] + speeds[j + 1]) * (t1 - t0)
    return distance + speeds[k - 1] * (t - times[k - 1]), speeds[k - 1], 0.0


@njit(cache=True, inline="always")
def _fill_frame(track_table, s, speed, track, rotation, frame):
    """Trajectory frame at arc length s (m) into ``frame`` (a row of SystemData.frames);
    track (work, T_* fields) and rotation (3, 3) are scratch."""
    track_at(track_table, s, track)
    frame[FR_S] = s
    frame[FR_CURVATURE] = track[T_CURVATURE]
    frame[FR_CANT] = track[T_CANT]
    frame[FR_CANT_DS] = track[T_CANT_DS]
    frame[FR_POSITION] = track[T_X]
    frame[FR_POSITION + 1] = track[T_Y]
    frame[FR_POSITION + 2] = track[T_Z]
    track_rotation(track[T_HEADING], track[T_CANT], rotation)
    for i in range(3):
        for j in range(3):
            frame[FR_ROTATION + 3 * i + j] = rotation[i, j]
    track_angular_velocity(track[T_CURVATURE], track[T_CANT], track[T_CANT_DS], speed,
                           frame[FR_OMEGA:FR_OMEGA + 3])


@njit(cache=True, inline="always")
def _update_frames(data, s_ref, speed, q):
    """Fill the trajectory frames of all bodies and of the reference (last row)."""
    nb = data.body_start.shape[0]
    for i in range(nb):
        s = s_ref + data.body_x[i]
        if data.body_wheelset[i] >= 0:
            s += q[data.body_start[i]]  # the wheelset's own arc length (irregularities)
        _fill_frame(data.track_table, s, speed, data.work_track, data.work_rotation[0],
                    data.frames[i])
    _fill_frame(data.track_table, s_ref, speed, data.work_track, data.work_rotation[0],
                data.frames[nb])


@njit(cache=True)
def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@njit(cache=True, inline="always")
def _body_point(body_start, body_wheelset, body_height, body, c, q, v, position, velocity,
                rotation, rotation_rate):
    """Position and velocity (frame of the body) of the attachment point c (m) of ``body``,
    and the body's small rotation vector and its rate; the reference frame (body = nb) does
    not move. A wheelset's point belongs to its non-spinning axlebox: pitch excluded."""
    if body == body_start.shape[0]:
        for i in range(3):
            position[i] = c[i]
            velocity[i] = 0.0
            rotation[i] = 0.0
            rotation_rate[i] = 0.0
        return
    st = body_start[body]
    spin_free = 0.0 if body_wheelset[body] >= 0 else 1.0
    for i in range(3):
        rotation[i] = q[st + 3 + i]
        rotation_rate[i] = v[st + 3 + i]
    rotation[1] *= spin_free
    rotation_rate[1] *= spin_free
    tx = rotation[1] * c[2] - rotation[2] * c[1]
    ty = rotation[2] * c[0] - rotation[0] * c[2]
    tz = rotation[0] * c[1] - rotation[1] * c[0]
    position[0] = q[st] + c[0] + tx
    position[1] = q[st + 1] + c[1] + ty
    position[2] = body_height[body] + q[st + 2] + c[2] + tz
    velocity[0] = v[st] + rotation_rate[1] * c[2] - rotation_rate[2] * c[1]
    velocity[1] = v[st + 1] + rotation_rate[2] * c[0] - rotation_rate[0] * c[2]
    velocity[2] = v[st + 2] + rotation_rate[0] * c[1] - rotation_rate[1] * c[0]


@njit(cache=True, inline="always")
def _relative_frame(fa, fb, rab, delta):
    """Rotation R_ab = R_a^T R_b of the trajectory frame fb (a row of SystemData.frames) into
    fa, and the origin of fb in fa (m): delta = R_a^T (X_b - X_a)."""
    for i in range(3):
        for j in range(3):
            s = 0.0
            for k in range(3):
                s += fa[FR_ROTATION + 3 * k + i] * fb[FR_ROTATION + 3 * k + j]
            rab[i, j] = s
    for i in range(3):
        s = 0.0
        for k in range(3):
            s += fa[FR_ROTATION + 3 * k + i] * (fb[FR_POSITION + k] - fa[FR_POSITION + k])
        delta[i] = s
    # the heights of the frame origins are in body_height; both frames sit on the track


@njit(cache=True, inline="always")
def element_kinematics(elements, journals, body_start, body_wheelset, body_height, frames, e,
                       q, v, rab, out):
    """Relative motion of element e (of ``elements``, a ForceElements), frame of body a, into
    out rows: 0 displacement d minus the nominal offset (m), 1 velocity w (m/s), 2 relative
    rotation (rad), 3 its rate (rad/s); rows 4..12 are scratch (point positions, velocities
    and rotations of both bodies, the frame offset). rab (3, 3) receives the rotation of b's
    frame into a's. The other arguments are the SystemData fields of the same names."""
    a, b = elements.body_a[e], elements.body_b[e]
    pa, va, ra, wa = out[4], out[5], out[6], out[7]
    _body_point(body_start, body_wheelset, body_height, a, elements.point_a[e], q, v,
                pa, va, ra, wa)
    add_journal_motion(journals, e, 0, body_start, a, q, v, pa, va, ra, wa)
    pb, vb, rb, wb = out[8], out[9], out[10], out[11]
    _body_point(body_start, body_wheelset, body_height, b, elements.point_b[e], q, v,
                pb, vb, rb, wb)
    add_journal_motion(journals, e, 1, body_start, b, q, v, pb, vb, rb, wb)
    delta = out[12]
    _relative_frame(frames[a], frames[b], rab, delta)
    # heights: the point positions include their body's height above the rail top
    for i in range(3):
        pb_a = delta[i]
        vb_a = 0.0
        for k in range(3):
            pb_a += rab[i, k] * pb[k]
            vb_a += rab[i, k] * vb[k]
        out[0, i] = pb_a - pa[i] - elements.offset[e, i]
        out[1, i] = vb_a - va[i]
        out[3, i] = wb[i] - wa[i]
    # frame rotation of b relative to a (small) plus the bodies' own rotations
    out[2, 0] = rb[0] - ra[0] + 0.5 * (rab[2, 1] - rab[1, 2])
    out[2, 1] = rb[1] - ra[1] + 0.5 * (rab[0, 2] - rab[2, 0])
    out[2, 2] = rb[2] - ra[2] + 0.5 * (rab[1, 0] - rab[0, 1])


@njit(cache=True, inline="always")
def _add_body_force(body_start, body_wheelset, body, force_vec, moment, lever, sign,
                    generalized):
    """Add sign (F, c x F + M) to the generalized forces of ``body`` (small rotations, eq. 13);
    a wheelset's bearings take no moment about the axle (its spin coordinate gets none)."""
    if body == body_start.shape[0]:
        return
    st = body_start[body]
    mx = lever[1] * force_vec[2] - lever[2] * force_vec[1] + moment[0]
    my = lever[2] * force_vec[0] - lever[0] * force_vec[2] + moment[1]
    mz = lever[0] * force_vec[1] - lever[1] * force_vec[0] + moment[2]
    for i in range(3):
        generalized[st + i] += sign * force_vec[i]
    generalized[st + 3] += sign * mx
    if body_wheelset[body] < 0:
        generalized[st + 4] += sign * my
    generalized[st + 5] += sign * mz


@njit(cache=True, _nrt=False)
def _suspension_forces(elements, journals, body_start, body_wheelset, body_height, frames,
                       tau, q, v, rab, work, generalized):
    """All force elements' generalized forces, added to ``generalized``; tau (s): time since
    the last accepted step (series dampers); rab (3, 3) and work (17, 3) are scratch."""
    fa, fb, ma, mb = work[13], work[14], work[15], work[16]
    for e in range(elements.kind.shape[0]):
        element_kinematics(elements, journals, body_start, body_wheelset, body_height, frames,
                           e, q, v, rab, work)
        kind = elements.kind[e]
        if kind == TRACTION_ROD:
            for i in range(3):
                work[0, i] += elements.offset[e, i]
        element_force(kind, elements.params[e], work[0], work[1], work[2], work[3],
                      elements.state[e], tau, fa, ma)
        # on b: the force and moment turned into b's frame (R_ab^T)
        for i in range(3):
            fb[i] = rab[0, i] * fa[0] + rab[1, i] * fa[1] + rab[2, i] * fa[2]
            mb[i] = rab[0, i] * ma[0] + rab[1, i] * ma[1] + rab[2, i] * ma[2]
        a, b = elements.body_a[e], elements.body_b[e]
        _add_body_force(body_start, body_wheelset, b, fb, mb, elements.point_b[e], 1.0,
                        generalized)
        _add_body_force(body_start, body_wheelset, a, fa, ma, elements.point_a[e], -1.0,
                        generalized)
        add_journal_modal_force(journals, e, 1, body_start, b, q, fb, mb, 1.0, generalized)
        add_journal_modal_force(journals, e, 0, body_start, a, q, fa, ma, -1.0, generalized)


@njit(cache=True, _nrt=False)
def _inertia_and_frame_forces(ffrf, frame, load, gravity, st, q, v, speed, acceleration, part,
                              generalized, mass, work_vector, work_rotation):
    """Of one body (its FfrfBody ``ffrf``, trajectory frame row, constant load (6,), first
    coordinate st): mass matrix block (PART_ALL), quadratic velocity vector, modal elastic
    forces, gravity (m/s^2), the trajectory frame's inertial force and the constant load."""
    n = 6 + ffrf.modal_stiffness.shape[0]
    x = q[st:st + n]
    rates = work_vector[0, :n]
    qv = work_vector[1, :n]
    a, g = work_rotation[2], work_rotation[3]
    # absolute rates: the frame moves at V and turns (gyroscopic moment of the spinning axle)
    for i in range(n):
        rates[i] = v[st + i]
    rates[0] += speed
    rates[3] += frame[FR_OMEGA]
    rates[5] += frame[FR_OMEGA + 2]
    block = mass[st:st + n, st:st + n]
    if ffrf.rotating:
        ffrf_inertia(ffrf, x, rates, a, g, block, qv, part == PART_ALL)
    else:
        standing_inertia(ffrf, x, rates, a, g, block, qv, part == PART_ALL)
    for i in range(n):
        generalized[st + i] += qv[i]
    if n > 6:
        modal = work_vector[2, :n - 6]
        # the stress stiffening of the spin acts on modes that turn with it only
        modal_elastic_force(ffrf, q[st + 6:st + n], v[st + 6:st + n],
                            v[st + 4] if ffrf.rotating else 0.0, modal)
        for k in range(n - 6):
            generalized[st + 6 + k] += modal[k]
    m = ffrf.mass
    kappa, cant = frame[FR_CURVATURE], frame[FR_CANT]
    centripetal = speed * speed * kappa
    generalized[st] += -m * acceleration
    generalized[st + 1] += m * (-gravity * np.sin(cant) - centripetal * np.cos(cant))
    generalized[st + 2] += m * (-gravity * np.cos(cant) + centripetal * np.sin(cant))
    for i in range(6):
        generalized[st + i] += load[i]


@njit(cache=True, _nrt=False)
def wheelset_contact(contact_tables, contact_params, flexible, irregularity_table, frame,
                     w, st, end, rail_start, rail_params, q, v, speed, pose, vel, rails,
                     elastic, out, generalized):
    """Contact of wheelset w (coordinates st:end, trajectory frame row ``frame``): kernel
    evaluation into ``out`` (its contact_out block) and its generalized forces (paper eqs. 7,
    19-21: the patch forces at the contact points, the moment turned into the angle
    coordinates with omega = psi_dot e_z + phi_dot Rz e_x + theta_dot Rz Rx e_y).
    pose, vel, rails, elastic: the kernel's input rows of this wheelset (SystemData ws_*).
    Rigid wheelset: the elastic inputs stay zero; a flexible one (6 + n coordinates) deforms
    the wheels at the contact before the kernel and takes the patch forces into its modes
    after it (solver.dynamics.flexible, paper eqs. 22-23).
    rail_start: first coordinate of the co-running track under this wheelset (-1: rigid
    rails); each rail's displacement adds to its irregularity, and the forces of both wheels
    load their rails (solver.track.co_running, rail_params)."""
    if end > st + 6:
        elastic_contact_inputs(flexible, w, q[st:end], v[st:end], elastic)
    pose[0], pose[1], pose[2], pose[3] = q[st + 1], q[st + 2], q[st + 3], q[st + 5]
    vel[0] = speed + v[st]
    vel[1], vel[2] = v[st + 1], v[st + 2]
    vel[3] = v[st + 3] + frame[FR_OMEGA]
    vel[4] = v[st + 5] + frame[FR_OMEGA + 2]
    vel[5] = v[st + 4]
    rail_irregularity_at(irregularity_table, frame[FR_S], speed, rails)
    if rail_start >= 0:
        for side in range(2):
            first = wheel_track_start(rail_start, rail_params, side)
            rails[side, 0] += q[first + RAIL_Y]
            rails[side, 1] += q[first + RAIL_Z]
            rails[side, 2] += v[first + RAIL_Y]
            rails[side, 3] += v[first + RAIL_Z]
    evaluate_wheelset(contact_tables, contact_params, pose, vel, rails, elastic, out)
    if end > st + 6:
        add_contact_modal_forces(flexible, w, q[st:end], out, vel[0], generalized[st + 6:end])
    fx = fy = fz = mx = my = mz = 0.0
    for side in range(2):
        wheel_fy = wheel_fz = 0.0
        for j in range(out.shape[1]):
            row = out[side, j]
            if row[F_ACTIVE] == 0.0:
                continue
            fx += row[F_FX]
            fy += row[F_FY]
            fz += row[F_FZ]
            wheel_fy += row[F_FY]
            wheel_fz += row[F_FZ]
            mx += row[F_PY] * row[F_FZ] - row[F_PZ] * row[F_FY]
            my += row[F_PZ] * row[F_FX] - row[F_PX] * row[F_FZ]
            mz += row[F_PX] * row[F_FY] - row[F_PY] * row[F_FX]
        if rail_start >= 0:  # the rail takes the wheel's force, opposite (its longitudinal
            # share goes to the ground: the rail mass has no longitudinal coordinate)
            add_rail_support_forces(rail_params, wheel_track_start(rail_start, rail_params, side),
                                    q, v, -wheel_fy, -wheel_fz, generalized)
    roll, yaw = q[st + 3], q[st + 5]
    cr, sr, cy, sy = np.cos(roll), np.sin(roll), np.cos(yaw), np.sin(yaw)
    generalized[st] += fx
    generalized[st + 1] += fy
    generalized[st + 2] += fz
    generalized[st + 3] += mx * cy + my * sy
    generalized[st + 4] += -mx * sy * cr + my * cy * cr + mz * sr
    generalized[st + 5] += mz


@njit(cache=True, inline="always")
def _contact_forces(data, w, q, v, speed, generalized):
    """`wheelset_contact` of wheelset w with its SystemData arrays (the one place that picks
    them out; passing SystemData itself to every helper would reference-count each of its
    arrays, about 170, at each call)."""
    body = data.ws_body[w]
    st = data.body_start[body]
    wheelset_contact(data.contact_tables, data.contact_params, data.flexible,
                     data.irregularity_table, data.frames[body], w, st,
                     st + data.body_ndof[body], data.ws_rail_start[w], data.rail_params, q, v,
                     speed, data.ws_pose[w],
                     data.ws_velocity[w], data.ws_rails[w], data.elastic, data.contact_out[w],
                     generalized)


@njit(cache=True, _nrt=False)
def evaluate_system(data, t, q, v, part, force, mass):
    """Generalized forces f(t, x, x') and (PART_ALL) the mass matrix M(x) of the vehicle.

    part: PART_ALL, PART_COUPLING (everything but contact) or a wheelset index (its contact
    forces only): the split the finite-difference Jacobian uses (integrators.common).
    The helpers get the arrays they use, not SystemData (see `_contact_forces`).
    """
    n_total = q.shape[0]
    for i in range(n_total):
        force[i] = 0.0
    if part == PART_ALL:
        for i in range(n_total):
            for j in range(n_total):
                mass[i, j] = 0.0
    distance, speed, acceleration = vehicle_motion(data.speed_profile, t)
    _update_frames(data, data.scalars[S_START] + distance, speed, q)
    if part == PART_ALL or part == PART_COUPLING:
        gravity = data.scalars[S_GRAVITY]
        for body in range(data.body_start.shape[0]):
            _inertia_and_frame_forces(data.bodies[body], data.frames[body], data.body_load[body],
                                      gravity, data.body_start[body], q, v, speed, acceleration,
                                      part, force, mass, data.work_vector, data.work_rotation)
        _suspension_forces(data.elements, data.journals, data.body_start, data.body_wheelset,
                           data.body_height, data.frames, t - data.scalars[S_T_COMMIT], q, v,
                           data.work_rotation[1], data.work_element, force)
    for w in range(data.ws_body.shape[0]):
        if part == PART_ALL or part == w:
            _contact_forces(data, w, q, v, speed, force)
        if part == PART_ALL and data.ws_rail_start[w] >= 0:
            for side in range(2):
                add_rail_masses(data.rail_params,
                                wheel_track_start(data.ws_rail_start[w], data.rail_params, side),
                                mass)


@njit(cache=True, _nrt=False)
def _record_event(data, t, kind, wheel):
    k = data.event_count[0]
    if k < data.events.shape[0]:
        data.events[k, 0] = t
        data.events[k, 1] = kind
        data.events[k, 2] = wheel
        data.event_count[0] = k + 1


@njit(cache=True, inline="always")
def record_contact(data, t, q, v):
    """Contact of every wheelset at the state (t, q, v) into contact_out, for the results."""
    n_total = q.shape[0]
    force = data.work_vector[3, :n_total]
    distance, speed, acceleration = vehicle_motion(data.speed_profile, t)
    _update_frames(data, data.scalars[S_START] + distance, speed, q)
    for w in range(data.ws_body.shape[0]):
        _contact_forces(data, w, q, v, speed, force)


@njit(cache=True, inline="always")
def record_sample(data, t, q, v):
    """Contact at (t, q, v) (`record_contact`) and the state into the next row of
    data.samples. A full buffer records nothing but still counts the sample, so that the run
    (which sizes the buffer to its stretch of steps) can tell that one was lost."""
    samples = data.samples
    k = samples.count[0]
    samples.count[0] = k + 1
    if k >= samples.time.shape[0]:
        return
    record_contact(data, t, q, v)
    samples.time[k] = t
    copy_into(data.contact_out, samples.contact[k])
    copy_into(q, samples.coordinates[k])
    copy_into(v, samples.velocities[k])
    copy_into(data.flexible.state, samples.elastic[k])


@njit(cache=True, _nrt=False)
def commit_system(data, t, q, v):
    """After an accepted step: series dampers advanced, lift-off and derailment recorded from
    the contact of the step's last force evaluation (its final Newton iterate; not evaluated
    again, which would cost a third of the step), and at the output instants the sample
    (`record_sample`; a half step short of one is not). Returns True (stop the run) when a
    wheel's contact is beyond the derailment limit on its flange."""
    distance, speed, acceleration = vehicle_motion(data.speed_profile, t)
    _update_frames(data, data.scalars[S_START] + distance, speed, q)
    tau = t - data.scalars[S_T_COMMIT]
    elements, work = data.elements, data.work_element
    for e in range(elements.kind.shape[0]):
        if elements.kind[e] == DAMPER:
            element_kinematics(elements, data.journals, data.body_start, data.body_wheelset,
                               data.body_height, data.frames, e, q, v, data.work_rotation[1],
                               work)
            elements.state[e] = advance_element_state(DAMPER, elements.params[e], work[0],
                                                       elements.state[e], tau)
    data.scalars[S_T_COMMIT] = t
    stop = False
    for w in range(data.ws_body.shape[0]):
        for side in range(2):
            out = data.contact_out[w, side]
            load = 0.0
            for j in range(out.shape[0]):
                if out[j, F_ACTIVE] != 0.0:
                    load += out[j, F_NORMAL]
                    if out[j, F_YW] < data.scalars[S_DERAILMENT_Y]:
                        stop = True
            wheel = 2 * w + side
            if load <= 0.0 and data.lifted[w, side] == 0:
                data.lifted[w, side] = 1
                _record_event(data, t, EVENT_LIFT_OFF, wheel)
            elif load > 0.0 and data.lifted[w, side] == 1:
                data.lifted[w, side] = 0
                _record_event(data, t, EVENT_CONTACT_REGAINED, wheel)
            if stop:
                _record_event(data, t, EVENT_DERAILMENT, wheel)
                return True
    interval = data.scalars[S_SAMPLE_INTERVAL]
    if interval > 0.0 and t >= data.scalars[S_NEXT_SAMPLE] - 1e-6 * interval:
        record_sample(data, t, q, v)
        data.scalars[S_NEXT_SAMPLE] += interval
    return False


register_problem(SystemData, evaluate_system, commit_system)
