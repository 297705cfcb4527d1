"""Build the flat arrays of a vehicle on a track once (`assemble`), and its initial state."""

from dataclasses import dataclass

import numpy as np

from solver.contact.wheelset import MAX_PATCHES, N_ELASTIC, N_FIELDS, PA_WHEEL_CENTRE
from solver.dynamics.bodies import RIGID_COORDINATES, rigid_ffrf_body
from solver.dynamics.flexible import N_STATE, flexible_wheels
from solver.dynamics.integrators import Problem
from solver.dynamics.system import (MAX_EVENTS, N_FRAME_FIELDS, N_SCALARS, S_DERAILMENT_Y,
                                    S_GRAVITY, S_START, ForceElements, Samples, SystemData,
                                    commit_system, evaluate_system)
from flexwheelset.errors import InputError
from solver.flexible.markers import bind_journals
from solver.track.co_running import N_RAIL_PARAMS, RAIL_COORDINATE_NAMES
from solver.track.layout import GRAVITY, N_TRACK_FIELDS
from solver.vehicle.model import Vehicle, with_static_preloads

# Typical coordinate sizes (Newton tolerance) and finite-difference steps (eqs. 26-27).
# A modal coordinate gets the size and step that move the tread by the translation's (see
# `modal_scales`): mass-normalised q has no length unit of its own.
_SCALE = {"translation": 1e-3, "rotation": 1e-3, "spin": 1.0}
_FD_STEP = {"translation": 1e-7, "rotation": 1e-7, "spin": 1e-7}
# The modal perturbation moves the tread by 1 nm only: through alpha = gamma / (beta h) it
# also moves the contact velocity, and at walking pace a tread velocity step of 1e-3 m/s (that
# of a 1e-7 m perturbation) is a creepage step of 5e-4 over which FASTSIM is far from linear.
_MODAL_FD_STEP_AT_TREAD = 1e-9


def modal_scales(wheel_grids, n_modes):
    """Newton size and finite-difference step of each modal coordinate: a translation's size
    and `_MODAL_FD_STEP_AT_TREAD` divided by the mode's largest tread displacement per unit q
    (max |Phi| over both wheels' grids), so that the Newton tolerance and the perturbation of
    eqs. 26-27 are wheel-rail displacements for every coordinate. A tighter modal size (a fixed
    1e-5 of q, i.e. under 1e-12 m at the tread) asks Newton for a precision the contact
    forces do not have: it stalls and rebuilds the Jacobian every few steps."""
    largest = np.zeros(n_modes)
    for grid in wheel_grids:
        phi = np.abs(grid.phi[..., :n_modes]).reshape(-1, n_modes)
        largest = np.maximum(largest, phi.max(axis=0))
    if np.any(largest <= 0.0):
        raise InputError("a mode of the wheelset body does not move the tread (Phi = 0 on the "
                         "contact grid): it cannot take part in the wheel-rail contact")
    return _SCALE["translation"] / largest, _MODAL_FD_STEP_AT_TREAD / largest


@dataclass
class VehicleSystem:
    """The assembled vehicle: compiled-problem data, names, and the initial state.

    problem: the `Problem` the integrators advance; data: its `SystemData`;
    coordinate_names: "body.coordinate" per coordinate; wheel_names: "1L", "1R", ...;
    wheelset_names: "1", "2", ...; q0, v0: initial coordinates and velocities;
    vehicle: the vehicle with its static preloads; co_running: the co-running track
    (solver.track.co_running.CoRunningTrack), None on rigid rails.
    """

    problem: Problem
    data: SystemData
    coordinate_names: list
    wheel_names: list
    wheelset_names: list
    body_names: list
    q0: np.ndarray
    v0: np.ndarray
    vehicle: Vehicle
    co_running: object = None


def _coordinate_kind(index, is_wheelset):
    if index >= 6:
        return "modal"
    if index < 3:
        return "translation"
    return "spin" if (index == 4 and is_wheelset) else "rotation"


def _mass_blocks(start, ndof, track_ndof):
    """(first coordinate, size) of each body's block of the mass matrix and of each
    co-running track's (diagonal, solver.track.co_running.add_rail_masses)."""
    blocks = [(first, n) for first, n in zip(start, ndof)]
    blocks += [(first + n, k) for first, n, k in zip(start, ndof, track_ndof) if k > 0]
    return np.array(blocks, dtype=np.int64).reshape(-1, 2)


def assemble(vehicle: Vehicle, contact, track_table, irregularity_table, speed_profile,
             s_start=0.0, wheelset_bodies=None, derailment_wheel_y=-0.050,
             gravity=GRAVITY, wheel_grids=None, journals=None,
             co_running=None, sample_capacity=1) -> VehicleSystem:
    """Flat arrays and the problem of ``vehicle`` running on the track.

    vehicle: a `Vehicle` (its vertical preloads are computed here); contact: the
    `WheelsetContact` shared by all wheelsets (same profiles); track_table,
    irregularity_table: solver.track sampled tables; speed_profile: float64[2, k] times (s)
    and speeds (m/s); s_start: arc length of the vehicle reference at t = 0 (m);
    wheelset_bodies: FfrfBody per wheelset (flexible), None for rigid wheelsets (their
    ``rotating``, the same for all, says where the deformation is held: the contact grids
    and the journals follow it);
    wheel_grids: the (left, right) GridArrays of the flexible wheelsets' body
    (solver.flexible.grid), None for rigid wheelsets; journals: the body's journal markers
    (solver.flexible.markers.Journals), None for rigid wheelsets or a body without them;
    derailment_wheel_y: the run stops when a contact lies beyond this lateral coordinate on
    the wheel profile (m from the tape circle, flange negative); gravity: m/s^2;
    co_running: the `CoRunningTrack` (solver.track.co_running) under every wheel, None for
    rigid rails. Its coordinates follow each wheelset's own ("wheelset1.left_rail_y", ...,
    left wheel then right), so that the wheelset's Jacobian block covers both;
    sample_capacity: output samples the compiled steps can record between two takings
    (SystemData.samples).
    """
    vehicle = with_static_preloads(vehicle, gravity)
    names = [b.name for b in vehicle.bodies]
    index = {n: i for i, n in enumerate(names)}
    nb = len(names)
    wheelset_index = {name: w for w, name in enumerate(vehicle.wheelsets)}
    ffrf = []
    for b in vehicle.bodies:
        w = wheelset_index.get(b.name)
        ffrf.append(wheelset_bodies[w] if (w is not None and wheelset_bodies is not None)
                    else rigid_ffrf_body(b.mass, b.inertia))
    ndof = np.array([6 + f.modal_stiffness.shape[0] for f in ffrf], dtype=np.int64)
    per_wheel = 0 if co_running is None else co_running.coordinates_per_wheel
    track_ndof = np.array([2 * per_wheel if b.name in wheelset_index else 0
                           for b in vehicle.bodies], dtype=np.int64)
    start = np.concatenate(([0], np.cumsum(ndof + track_ndof)[:-1])).astype(np.int64)
    n_total = int(ndof.sum() + track_ndof.sum())
    n_modes = int(ndof[index[vehicle.wheelsets[0]]]) - 6  # of every wheelset (0: rigid)
    if n_modes:  # the wheelsets share one body and its grids
        mode_scale, mode_step = modal_scales(wheel_grids, n_modes)
    coordinate_names, scale, fd_step = [], [], []
    for b, n, n_track in zip(vehicle.bodies, ndof, track_ndof):
        is_ws = b.name in wheelset_index
        for k in range(n):
            label = RIGID_COORDINATES[k] if k < 6 else f"q{k - 5}"
            if is_ws and k == 4:
                label = "spin"
            coordinate_names.append(f"{b.name}.{label}")
            kind = _coordinate_kind(k, is_ws)
            scale.append(mode_scale[k - 6] if kind == "modal" else _SCALE[kind])
            fd_step.append(mode_step[k - 6] if kind == "modal" else _FD_STEP[kind])
        for k in range(n_track):  # the co-running track under this wheelset: displacements
            side = ("left", "right")[k // per_wheel]
            coordinate_names.append(f"{b.name}.{side}_{RAIL_COORDINATE_NAMES[k % per_wheel]}")
            scale.append(_SCALE["translation"])
            fd_step.append(_FD_STEP["translation"])
    elements = vehicle.elements
    ne = len(elements)
    el_a = np.array([index[e.body_a] if e.body_a is not None else nb for e in elements],
                    dtype=np.int64)
    el_b = np.array([index[e.body_b] for e in elements], dtype=np.int64)

    def lever(body, point):
        if body == nb:
            return np.asarray(point, dtype=float)
        b = vehicle.bodies[body]
        return np.subtract(point, (b.x, 0.0, b.height))

    nw = len(vehicle.wheelsets)
    el_ca = np.array([lever(a, e.point_a) for a, e in zip(el_a, elements)]).reshape(ne, 3)
    el_cb = np.array([lever(b, e.point_b) for b, e in zip(el_b, elements)]).reshape(ne, 3)
    flexible_body = np.append(ndof > 6, False)  # bodies with modes; index nb: the reference frame
    rotating = wheelset_bodies is None or bool(wheelset_bodies[0].rotating)
    data = SystemData(
        bodies=tuple(ffrf), body_start=start, body_ndof=ndof,
        body_x=np.array([b.x for b in vehicle.bodies]),
        body_height=np.array([b.height for b in vehicle.bodies]),
        body_load=np.array([b.load for b in vehicle.bodies], dtype=float).reshape(nb, 6),
        body_wheelset=np.array([wheelset_index.get(n, -1) for n in names], dtype=np.int64),
        frames=np.zeros((nb + 1, N_FRAME_FIELDS)),
        elements=ForceElements(
            kind=np.array([e.kind for e in elements], dtype=np.int64),
            body_a=el_a, body_b=el_b, point_a=el_ca, point_b=el_cb,
            offset=np.array([np.subtract(e.point_b, e.point_a) for e in elements]).reshape(ne, 3),
            params=np.array([e.params for e in elements]).reshape(ne, -1),
            state=np.zeros(ne)),
        journals=bind_journals(journals, np.stack([el_ca, el_cb], axis=1),
                               np.stack([flexible_body[el_a], flexible_body[el_b]], axis=1),
                               n_modes, rotating),
        ws_body=np.array([index[n] for n in vehicle.wheelsets], dtype=np.int64),
        ws_rail_start=np.array([start[index[n]] + ndof[index[n]] if per_wheel else -1
                                for n in vehicle.wheelsets], dtype=np.int64),
        rail_params=(np.zeros(N_RAIL_PARAMS) if co_running is None else co_running.params()),
        contact_tables=contact.tables, contact_params=contact.params,
        contact_out=np.zeros((nw, 2, MAX_PATCHES, N_FIELDS)),
        ws_pose=np.zeros((nw, 4)), ws_velocity=np.zeros((nw, 6)), ws_rails=np.zeros((nw, 2, 4)),
        elastic=np.zeros((2, N_ELASTIC)),
        flexible=flexible_wheels(wheel_grids, nw, n_modes,
                                 vehicle.wheel_radius,
                                 contact.params[PA_WHEEL_CENTRE:PA_WHEEL_CENTRE + 2],
                                 rotating),
        track_table=np.ascontiguousarray(track_table),
        irregularity_table=np.ascontiguousarray(irregularity_table),
        speed_profile=np.ascontiguousarray(speed_profile, dtype=float),
        scalars=np.zeros(N_SCALARS), events=np.zeros((MAX_EVENTS, 3)),
        event_count=np.zeros(1, dtype=np.int64), lifted=np.zeros((nw, 2), dtype=np.int64),
        samples=Samples(np.zeros(sample_capacity),
                        np.zeros((sample_capacity, nw, 2, MAX_PATCHES, N_FIELDS)),
                        np.zeros((sample_capacity, n_total)), np.zeros((sample_capacity, n_total)),
                        np.zeros((sample_capacity, nw, 2, N_STATE)),
                        np.zeros(1, dtype=np.int64)),
        work_track=np.zeros(N_TRACK_FIELDS),
        work_vector=np.zeros((4, max(n_total, int(ndof.max())))),
        work_rotation=np.zeros((4, 3, 3)), work_element=np.zeros((17, 3)))
    data.scalars[S_START] = s_start
    data.scalars[S_GRAVITY] = gravity
    data.scalars[S_DERAILMENT_Y] = derailment_wheel_y
    problem = Problem(evaluate_system, commit_system, data, fd_step=np.array(fd_step),
                      scale=np.array(scale), block_start=start[data.ws_body].copy(),
                      block_size=(ndof + track_ndof)[data.ws_body].copy(),
                      mass_blocks=_mass_blocks(start, ndof, track_ndof))
    q0 = np.zeros(n_total)
    v0 = np.zeros(n_total)
    speed0 = float(speed_profile[1][0])
    for w in range(nw):
        v0[start[data.ws_body[w]] + 4] = speed0 / vehicle.wheel_radius
    wheel_names = [f"{w + 1}{side}" for w in range(nw) for side in "LR"]
    return VehicleSystem(problem, data, coordinate_names, wheel_names,
                         [str(w + 1) for w in range(nw)], names, q0, v0, vehicle, co_running)
