"""A run from a case: vehicle, profiles, contact, track and integrator set up once, then the
time loop writing results as it goes (the engine of `solve run`)."""

from __future__ import annotations

import time as wallclock
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from flexwheelset.body import read_body
from solver.case import resolved_case_dict
from solver.contact.geometry import TrackLayout as ContactLayout
from solver.contact.wheelset import F_PY, F_RADIUS, build_wheelset_contact
from solver.dynamics.assembly import VehicleSystem, assemble
from solver.dynamics.case import RunCase
from solver.dynamics.flexible import load_flexible_wheelset
from solver.dynamics.integrators import (METHODS, STEP_NEWTON_FAILED, STEP_SINGULAR,
                                         STEP_STOPPED, GeneralizedAlpha)
from solver.dynamics.progress import progress_reporter
from solver.dynamics.statics import settle_modes, settle_wheelsets
from solver.dynamics.system import (EVENT_NAMES, EVENT_UNCONVERGED, S_NEXT_SAMPLE,
                                    S_SAMPLE_INTERVAL, evaluate_system, record_contact,
                                    vehicle_motion)
from flexwheelset.errors import InputError
from flexwheelset.profiles import load_profile
from solver.results.writer import ResultWriter
from solver.track import sample_irregularities, sample_track
from solver.track.co_running import RAIL_Y, RAIL_Z, wheel_track_start
from solver.track.irregularities import describe_irregularities
from solver.vehicle.presets import PRESETS, RigParameters, rig, two_bogie_car

#: Margin of track sampled beyond the vehicle's ends (m).
_TRACK_MARGIN = 30.0
#: Simulated time (s) the compiled integrator runs between returns to Python (which then
#: writes the samples it recorded, updates the progress bar and checks the events).
STRETCH_S = 0.02


@dataclass
class PreparedRun:
    """Everything a run needs, built from the case: the assembled system, the integrator,
    the output stride (steps per output sample) and the facts stored with the results."""

    case: RunCase
    system: VehicleSystem
    integrator: object
    steps: int
    stride: int
    setup: dict
    irregularity_table: np.ndarray
    irregularity_description: list


@dataclass
class RunOutcome:
    """How a run ended: status ("completed", "stopped: ...", "failed: ..."), the simulated
    time reached (s), wall time (s), the events (time, kind, wheel), and the wall and
    simulated time of the first output interval (s), which includes compiling the kernels."""

    status: str
    message: str
    t_end: float
    wall_s: float
    events: list
    startup_wall_s: float = 0.0
    startup_t: float = 0.0

    @property
    def ok(self) -> bool:
        return self.status == "completed"

    @property
    def real_time_factor(self) -> float:
        """Wall s per simulated s after the first output interval (so without the compile)."""
        if self.t_end > self.startup_t:
            return (self.wall_s - self.startup_wall_s) / (self.t_end - self.startup_t)
        return self.wall_s / self.t_end if self.t_end > 0 else float("nan")


def _profile_spec(spec: str) -> str:
    """A profile name as given, or a file path resolved against the case file naming it."""
    base = getattr(spec, "base_dir", None)
    if spec.startswith("cone:") or base is None or not Path(spec).suffix:
        return str(spec)
    return str(Path(base) / spec)


def cone_slope(spec: str):
    """The slope of a ``cone:SLOPE`` wheel profile, None for another profile."""
    return float(spec.split(":", 1)[1]) if str(spec).startswith("cone:") else None


def wheelset_of_body(path) -> dict:
    """Mass (kg) and principal inertia (Ixx, Iyy, Izz about the centre, kg m^2) of the
    wheelset in the body file ``path``, as `RigParameters` / preset fields: the rigid model of
    that wheelset."""
    try:
        body = read_body(path)
    except InputError as exc:  # the body reader's, prefixed with the case key
        raise InputError(f"wheelset.body: {exc.message}") from None
    return {"wheelset_mass": float(body.mass),
            "wheelset_inertia": tuple(float(v) for v in np.diag(body.inertia))}


def build_vehicle(case: RunCase):
    """The `Vehicle` of the case: a preset or the rig, with ``vehicle.wheel_radius_m`` (m,
    when given) as the nominal rolling radius of every wheel instead of the preset's own, and
    with ``wheelset.body`` (when given, for either model) the mass and inertia of that body's
    wheelset instead of the preset's, so that a rigid and a flexible run of the same body
    differ only in the wheelset's flexibility."""
    settings = case.vehicle
    overrides = {} if settings.wheel_radius_m is None else {"wheel_radius": settings.wheel_radius_m}
    if case.wheelset.body is not None:
        overrides.update(wheelset_of_body(case.wheelset.body))
    if settings.preset == "rig":
        r = settings.rig
        return rig(RigParameters(load_n=r.load_n,
                                 longitudinal_stiffness=r.longitudinal_stiffness_n_m,
                                 lateral_stiffness=r.lateral_stiffness_n_m,
                                 yaw_stiffness=r.yaw_stiffness_nm_rad,
                                 flange_back_m=r.flange_back_m, **overrides))
    return two_bogie_car(replace(PRESETS[settings.preset], **overrides))


def speed_profile(settings) -> np.ndarray:
    """float64[2, k]: times (s) and speeds (m/s) of the case's speed profile."""
    times = [0.0] + [t for t in settings.profile_times_s if t > 0.0]
    speeds = [settings.speed_kmh] + [v for t, v in zip(settings.profile_times_s,
                                                       settings.profile_speeds_kmh) if t > 0.0]
    return np.array([times, np.asarray(speeds) / 3.6])


def _irregularity_spacing(irregularities) -> float:
    """Sampling step (m) resolving the shortest wave with 20 samples (at most 0.25 m)."""
    shortest = [0.25 * 20]
    for spec in irregularities:
        for name in ("wavelength_m", "wavelength_min_m"):
            if hasattr(spec, name):
                shortest.append(getattr(spec, name))
    return min(shortest) / 20.0


def flexible_wheelset(case: RunCase, vehicle, contact):
    """The checked `FlexibleWheelset` of ``wheelset.body`` for every wheelset of a flexible
    run (solver.dynamics.flexible), None for a rigid one."""
    if case.wheelset.model == "rigid":
        return None
    ws = case.wheelset
    return load_flexible_wheelset(ws.body, ws.modes, ws.modal_damping,
                                  case.contact.wheel_profile, vehicle.wheel_radius, contact,
                                  rotating=ws.model == "flexible")


def _samples_per_stretch(stride: int, dt: float) -> int:
    """Output samples per stretch of steps that the run hands to the compiled integrator at
    once (``STRETCH_S`` of simulated time, at least one sample)."""
    return max(1, int(round(STRETCH_S / (stride * dt))))


def prepare_run(case: RunCase) -> PreparedRun:
    """Set up the run of ``case`` (a validated `RunCase`)."""
    settings = case.case
    vehicle = build_vehicle(case)
    wheel = load_profile(_profile_spec(case.contact.wheel_profile), "wheel")
    rail = load_profile(_profile_spec(case.contact.rail_profile), "rail")
    layout = ContactLayout(gauge=case.track.gauge_m, gauge_height=case.track.gauge_height_m,
                           rail_inclination=case.track.rail_inclination,
                           flange_back=vehicle.flange_back_m)
    contact = build_wheelset_contact(
        wheel, rail, layout=layout, radius_left=vehicle.wheel_radius,
        shear_modulus=case.contact.shear_modulus_pa, poisson=case.contact.poisson,
        friction=case.contact.friction, tangential=case.contact.tangential,
        normal=case.contact.normal)
    flexible = flexible_wheelset(case, vehicle, contact)
    bodies = None if flexible is None else [flexible.body] * len(vehicle.wheelsets)
    profile = speed_profile(settings)
    dt = case.integrator.dt_s
    steps = int(round(settings.duration_s / dt))
    if steps < 1:
        raise InputError(f"case.duration_s = {settings.duration_s} is shorter than one step "
                         f"(integrator.dt_s = {dt})")
    distance = float(vehicle_motion(profile, settings.duration_s)[0])
    extent = max(abs(b.x) for b in vehicle.bodies) + _TRACK_MARGIN
    s_min = settings.start_m - extent
    s_max = settings.start_m + distance + extent
    track = sample_track(case.track.layout(), s_max, 0.5, s_min)
    irregularities = sample_irregularities(case.track.irregularities, s_min, s_max,
                                           _irregularity_spacing(case.track.irregularities))
    stride = max(1, int(round(1.0 / (case.output.rate_hz * dt))))
    system = assemble(vehicle, contact, track.table, irregularities.table, profile,
                      s_start=settings.start_m,
                      sample_capacity=_samples_per_stretch(stride, dt),
                      wheelset_bodies=bodies,
                      wheel_grids=None if flexible is None else flexible.grids,
                      journals=None if flexible is None else flexible.journals,
                      derailment_wheel_y=case.contact.derailment_wheel_y_m,
                      co_running=(case.track.co_running if case.track.rails == "co-running"
                                  else None))
    settle_wheelsets(system, settings.initial_lateral_shift_m)
    settle_modes(system)
    method = METHODS[case.integrator.method]
    options = {}
    if method is GeneralizedAlpha:
        options = dict(rho_inf=case.integrator.rho_inf, newton_tol=case.integrator.newton_tol,
                       max_iterations=case.integrator.max_iterations,
                       accept_unconverged=case.integrator.max_unconverged_steps > 0)
    integrator = method(system.problem, 0.0, system.q0, system.v0, dt, **options)
    setup = run_setup(case, system, contact)
    return PreparedRun(case, system, integrator, steps, stride, setup,
                       irregularities.table, describe_irregularities(case.track.irregularities))


def run_setup(case: RunCase, system: VehicleSystem, contact) -> dict:
    """Facts of the run stored with the results: names, radii, the contact geometry at rest
    (rolling radius r0 and half the distance e0 between the contact points of the centred
    wheelset) and, for the rig on conical wheels, Klingel's kinematic wavelength
    lambda = 2 pi sqrt(r0 e0 / gamma) (docs/references.md [Klingel 1883], [EN 15302])."""
    centred = np.zeros_like(system.q0)
    st = system.data.body_start[system.data.ws_body[0]]
    centred[st + 2] = system.q0[st + 2]
    rails = system.data.ws_rail_start[0]
    if rails >= 0:  # on the co-running track: on its rails deflected as at the start
        centred[rails:st + system.problem.block_size[0]] = system.q0[
            rails:st + system.problem.block_size[0]]
    force, mass = np.zeros_like(centred), np.zeros((centred.size, centred.size))
    # the flexible wheels' contact point is that of the last evaluation: keep the settled one
    # the run starts from, not the centred wheelset's
    patch = system.data.flexible.patch.copy()
    evaluate_system(system.data, 0.0, centred, system.v0, 0, force, mass)
    system.data.flexible.patch[:] = patch
    out = system.data.contact_out[0]
    r0 = float(np.mean(out[:, 0, F_RADIUS]))
    e0 = float(abs(out[0, 0, F_PY] - out[1, 0, F_PY]) / 2.0)
    setup = {
        "vehicle": system.vehicle.name, "speed_kmh": case.case.speed_kmh,
        "duration_s": case.case.duration_s, "dt_s": case.integrator.dt_s,
        "method": case.integrator.method, "wheel_radius_m": system.vehicle.wheel_radius,
        "wheels": system.wheel_names, "wheelsets": system.wheelset_names,
        "bodies": system.body_names, "mass_kg": system.vehicle.mass,
        "contact_at_rest": {"rolling_radius_m": r0, "half_contact_distance_m": e0},
        "profiles": list(contact.names),
    }
    slope = cone_slope(case.contact.wheel_profile)
    if slope is not None and case.vehicle.preset == "rig":
        setup["klingel"] = {"r0_m": r0, "e0_m": e0, "conicity": slope,
                            "wavelength_m": float(2 * np.pi * np.sqrt(r0 * e0 / slope))}
    return setup


def rail_coordinates(system: VehicleSystem):
    """Per wheel (1L, 1R, ...) the indices of its rail's lateral and vertical displacement
    among the coordinates on the co-running track, None on rigid rails."""
    data = system.data
    if data.ws_rail_start[0] < 0:
        return None
    firsts = [int(wheel_track_start(data.ws_rail_start[w], data.rail_params, side))
              for w in range(data.ws_body.shape[0]) for side in range(2)]
    return [[first + RAIL_Y, first + RAIL_Z] for first in firsts]


def execute(prepared: PreparedRun, out_path, progress=False, given_case=None) -> RunOutcome:
    """Integrate the prepared run, writing the results to ``out_path`` as it goes.

    progress: True or False (the bar on stderr or none), or a progress object (RunProgress,
    ProgressFile; `progress_reporter`). An interruption (KeyboardInterrupt: Ctrl-C, or
    SIGTERM under `solve run`) ends the run with the status "failed: interrupted" and the
    results so far, like any other failure.
    """
    case, system, integ = prepared.case, prepared.system, prepared.integrator
    data = system.data
    writer = ResultWriter(out_path, system.wheel_names, system.coordinate_names,
                          data.contact_out.shape[2], given_case or {}, prepared.setup,
                          prepared.irregularity_table, prepared.irregularity_description,
                          flexible=case.wheelset.model != "rigid",
                          rail_coordinates=rail_coordinates(system))
    bar = progress_reporter(progress, case.case.duration_s)
    start = flushed = wallclock.perf_counter()
    status, message = "completed", ""
    samples = data.samples
    per_stretch = samples.time.shape[0] * prepared.stride
    startup = None  # (wall s, simulated s) after the first interval
    try:
        # the state at t = 0, with its contact forces
        record_contact(data, integ.t, integ.q, integ.v)
        system.problem.commit(data, integ.t, integ.q, integ.v)
        writer.append(integ.t, data.contact_out, integ.q, integ.v, data.flexible.state)
        # the later samples are recorded by the compiled steps (system.commit_system)
        data.scalars[S_SAMPLE_INTERVAL] = prepared.stride * integ.dt
        data.scalars[S_NEXT_SAMPLE] = integ.t + data.scalars[S_SAMPLE_INTERVAL]
        done, last_sample_t = 0, integ.t
        while done < prepared.steps:
            # the first stretch is one sample long: it includes the compile
            n = min(prepared.stride if startup is None else per_stretch, prepared.steps - done)
            samples.count[0] = 0
            code, taken = integ.advance(n)
            done += taken
            if startup is None:
                startup = (wallclock.perf_counter() - start, integ.t)
                bar.started(integ.t)
            k = samples.count[0]
            if k > samples.time.shape[0]:
                raise RuntimeError(f"{k} output samples in a stretch of {n} steps, room for "
                                   f"{samples.time.shape[0]}: the stretch is not whole output "
                                   "intervals")
            writer.append_samples(samples.time[:k], samples.contact[:k],
                                  samples.coordinates[:k], samples.velocities[:k],
                                  samples.elastic[:k])
            last_sample_t = samples.time[k - 1] if k else last_sample_t
            if code == STEP_STOPPED:
                # the state the run stopped in (the stopping step records no sample)
                record_contact(data, integ.t, integ.q, integ.v)
                writer.append(integ.t, data.contact_out, integ.q, integ.v, data.flexible.state)
                wheel = system.wheel_names[int(data.events[data.event_count[0] - 1, 2])]
                status = "stopped: derailment"
                message = (f"wheel {wheel} climbed the flange beyond the derailment limit "
                           f"(contact at wheel y < {case.contact.derailment_wheel_y_m} m) at "
                           f"t = {integ.t:.4f} s")
                break
            unconverged = getattr(integ, "unconverged_times", [])
            if code == STEP_NEWTON_FAILED or len(unconverged) > case.integrator.max_unconverged_steps:
                status = "failed: Newton did not converge"
                message = (f"Newton iterations did not converge at t = {integ.t:.5f} s "
                           f"(after {integ.newton[1]:.0f} iterations with a fresh Jacobian, "
                           f"down to dt / {2 ** GeneralizedAlpha.MAX_HALVINGS}; "
                           f"{len(unconverged)} steps accepted unconverged before); try a "
                           "smaller integrator.dt_s")
                break
            if code == STEP_SINGULAR:
                status = "failed: singular matrix"
                message = f"singular iteration or mass matrix at t = {integ.t:.5f} s"
                break
            if wallclock.perf_counter() - flushed >= case.output.flush_s:
                writer.flush()
                flushed = wallclock.perf_counter()
            bar.update(integ.t, done / prepared.steps)
        if status == "completed" and last_sample_t != integ.t:
            # a duration that is not a whole number of output intervals ends between samples
            record_contact(data, integ.t, integ.q, integ.v)
            writer.append(integ.t, data.contact_out, integ.q, integ.v, data.flexible.state)
        bar.update(integ.t, done / prepared.steps, force=True)
    except KeyboardInterrupt:
        status, message = "failed: interrupted", f"interrupted at t = {integ.t:.4f} s"
    except Exception as exc:  # the file must not say "completed" for a run that crashed
        status, message = "failed: error", f"{type(exc).__name__} at t = {integ.t:.4f} s: {exc}"
        raise
    finally:
        bar.stop_watching()  # if interrupted during the start-up
        bar.done()
        recorded = [tuple(row) for row in data.events[:data.event_count[0]]]
        recorded += [(t, EVENT_UNCONVERGED, -1) for t in getattr(integ, "unconverged_times", [])]
        recorded.sort()
        events = [(float(t), EVENT_NAMES[int(k)], system.wheel_names[int(w)] if w >= 0 else "")
                  for t, k, w in recorded]
        writer.set_events(np.array(recorded, dtype=float).reshape(-1, 3), EVENT_NAMES)
        writer.close(status, message)
    startup_wall_s, startup_t = startup or (0.0, 0.0)
    return RunOutcome(status, message, integ.t, wallclock.perf_counter() - start, events,
                      startup_wall_s, startup_t)


def run_case(loaded, out_path, progress=False) -> RunOutcome:
    """Prepare and run a loaded case (solver.case.load_case of `RunCase`).

    progress: True for the bar on stderr, False for none, or an object with RunProgress's
    methods (e.g. solver.dynamics.progress.ProgressFile)."""
    given = resolved_case_dict(loaded)
    bar = progress_reporter(progress, loaded.value.case.duration_s)
    bar.starting()
    try:
        prepared = prepare_run(loaded.value)
    except BaseException:
        bar.stop_watching()
        raise
    return execute(prepared, out_path, progress=bar, given_case=given)
