"""Force elements of the suspension: the force laws, compiled, on relative motions.

Each element joins a point of body a to a point of body b (or to the trajectory frame). The
system (solver.dynamics.system) gives it the relative displacement d and velocity w of the
point on b with respect to the point on a, in the frame of a (m, m/s), and their relative
rotation and its rate (rad, rad/s); the element returns the force and moment it applies ON
BODY b (N, N m, frame of a); body a receives the opposite. Parameters are rows of a float64
array whose layout each kind documents (the P_* indices below).

Kinds:
- SPRING_DAMPER: linear stiffness and viscous damping per direction, with a preload.
- DAMPER: a damper along one axis with a piecewise-linear force-velocity law (blow-off:
  slope c1 up to the knee velocity, then c2), optionally in series with a stiffness (the
  rubber end mounts of a yaw damper); the series element has one internal state, the damper
  elongation, advanced by backward Euler from the last accepted step (so that the element is
  stable at any step).
- ANTI_ROLL_BAR: a torsion spring on the relative roll of the two bodies.
- BUMP_STOP: a spring along one axis that acts only beyond a gap, in both directions.
- TRACTION_ROD: a rod between two points, stiffness and damping along its current direction.
"""

import numpy as np
from numba import njit

SPRING_DAMPER, DAMPER, ANTI_ROLL_BAR, BUMP_STOP, TRACTION_ROD = range(5)
KIND_NAMES = ("spring-damper", "damper", "anti-roll-bar", "bump-stop", "traction-rod")

# Parameter layout per kind (indices into the row), N_ELEMENT_PARAMS wide.
# SPRING_DAMPER: stiffness kx, ky, kz (N/m), damping cx, cy, cz (N s/m), preload on b (N)
P_K, P_C, P_PRELOAD = 0, 3, 6
# DAMPER / BUMP_STOP: axis (0 x, 1 y, 2 z of the frame of a)
P_AXIS = 0
# DAMPER: slope below the knee (N s/m), knee velocity (m/s), slope above (N s/m),
# series stiffness (N/m, 0 for none)
P_C1, P_KNEE, P_C2, P_SERIES = 1, 2, 3, 4
# BUMP_STOP: gap (m), stiffness beyond the gap (N/m)
P_GAP, P_STOP_K = 1, 2
# ANTI_ROLL_BAR: torsional stiffness (N m/rad)
P_TORSION = 0
# TRACTION_ROD: stiffness (N/m), damping (N s/m), unstressed length (m)
P_ROD_K, P_ROD_C, P_ROD_LENGTH = 0, 1, 2
N_ELEMENT_PARAMS = 9


@njit(cache=True, inline="always")
def blow_off_force(rate, c1, knee, c2):
    """Force (N, resisting) of a piecewise-linear damper at elongation rate ``rate`` (m/s).

    c1: slope below the knee velocity ``knee`` (N s/m, m/s), c2: slope above (N s/m);
    odd in the rate (docs/references.md [CRH380A] gives the yaw and lateral dampers in this form).
    """
    speed = abs(rate)
    if speed <= knee:
        return c1 * rate
    return np.sign(rate) * (c1 * knee + c2 * (speed - knee))


@njit(cache=True, inline="always")
def series_damper_rate(stretch, elongation, tau, c1, knee, c2, k_series):
    """Damper elongation rate of a damper in series with a spring (Maxwell element).

    The spring carries k_series (stretch - e) and the damper blow_off_force(e_dot); with
    backward Euler from the elongation ``elongation`` accepted tau seconds ago,
    e = elongation + tau e_dot, and the two forces equal:
        k_series (stretch - elongation - tau e_dot) = blow_off_force(e_dot),
    one piecewise-linear equation with exactly one root (left side falls, right side rises).

    stretch: total extension of the element along its axis (m); tau >= 0 (s).
    Returns e_dot (m/s).
    """
    drive = k_series * (stretch - elongation)
    rate = drive / (c1 + k_series * tau)
    if abs(rate) <= knee:
        return rate
    sign = np.sign(rate)
    return (drive - sign * knee * (c1 - c2)) / (c2 + k_series * tau)


@njit(cache=True, inline="always")
def element_force(kind, p, d, w, rotation, rotation_rate, elongation, tau, force, moment):
    """Force and moment ON BODY b of one element, frame of body a.

    kind: element kind code; p: its parameter row (P_* layout); d, w: displacement and
    velocity of the point on b relative to the point on a minus the nominal offset (m, m/s;
    for TRACTION_ROD d is the full rod vector from a to b); rotation, rotation_rate: relative
    rotation of b to a (rad, rad/s); elongation: internal state of a series damper (m);
    tau: time since the last accepted step (s). force, moment: float64[3] written.
    """
    for i in range(3):
        force[i] = 0.0
        moment[i] = 0.0
    if kind == SPRING_DAMPER:
        for i in range(3):
            force[i] = p[P_PRELOAD + i] - p[P_K + i] * d[i] - p[P_C + i] * w[i]
    elif kind == DAMPER:
        axis = int(p[P_AXIS])
        if p[P_SERIES] > 0.0:
            rate = series_damper_rate(d[axis], elongation, tau, p[P_C1], p[P_KNEE], p[P_C2],
                                      p[P_SERIES])
            force[axis] = -blow_off_force(rate, p[P_C1], p[P_KNEE], p[P_C2])
        else:
            force[axis] = -blow_off_force(w[axis], p[P_C1], p[P_KNEE], p[P_C2])
    elif kind == BUMP_STOP:
        axis = int(p[P_AXIS])
        excess = abs(d[axis]) - p[P_GAP]
        if excess > 0.0:
            force[axis] = -np.sign(d[axis]) * p[P_STOP_K] * excess
    elif kind == ANTI_ROLL_BAR:
        moment[0] = -p[P_TORSION] * rotation[0]
    elif kind == TRACTION_ROD:
        length = np.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        rate = (d[0] * w[0] + d[1] * w[1] + d[2] * w[2]) / length
        tension = p[P_ROD_K] * (length - p[P_ROD_LENGTH]) + p[P_ROD_C] * rate
        for i in range(3):
            force[i] = -tension * d[i] / length


@njit(cache=True)
def advance_element_state(kind, p, d, elongation, tau):
    """The internal state of an element after an accepted step of tau seconds (m).

    Only a DAMPER with series stiffness has one (its elongation); others return 0.
    """
    if kind == DAMPER and p[P_SERIES] > 0.0:
        return elongation + tau * series_damper_rate(d[int(p[P_AXIS])], elongation, tau,
                                                     p[P_C1], p[P_KNEE], p[P_C2], p[P_SERIES])
    return 0.0
