"""Track layout: straights, clothoid transitions and circular curves with cant (design 4.6).

API
---
Case-file sections (``track.sections`` entries, ``type`` chooses the class):
``StraightSection(length_m)``, ``TransitionSection(length_m)``,
``CurveSection(length_m, radius_m, direction="left"|"right", cant_mm=0)``.

``TrackLayout.from_sections(sections, contact_spacing_m=1.5) -> TrackLayout``; methods over
arc length s (m, arrays or scalars): ``curvature(s)`` (1/m, + for a left-hand curve),
``curvature_ds(s)`` (1/m^2), ``heading(s)`` (rad), ``cant_height(s)`` (m, signed like the
curvature), ``cant_angle(s)``, ``cant_angle_ds(s)``, ``cant_angle_dss(s)`` (rad, rad/m,
rad/m^2), ``position(s) -> (n, 3)``, ``frame(s) -> (R_t (3,), A_t (3, 3))`` (paper eq. 1),
``extended(s_start, s_end)``, attribute ``length_m``.

``sample_track(layout, s_max, ds, s_min=0.0) -> TrackArrays`` (``.table`` float64
[N_TRACK_FIELDS, n], rows named by ``T_S, T_X, T_Y, T_Z, T_HEADING, T_CURVATURE,
T_CURVATURE_DS, T_CANT, T_CANT_DS, T_CANT_DSS``) and the njit kernels
``track_at(table, s, out)`` (``out`` float64[N_TRACK_FIELDS], no allocation),
``track_rotation(heading, cant_angle, A)`` (fills A_t = Rz(heading) Rx(cant_angle)),
``track_angular_velocity(curvature, cant_angle, cant_angle_ds, speed, omega)`` (the track
frame's angular velocity in its own axes).
``unbalanced_lateral_acceleration(speed_m_s, radius_m, cant_m, contact_spacing_m=1.5)``,
``cant_deficiency_m(speed_m_s, radius_m, cant_m, contact_spacing_m=1.5)``.

Geometry (design section 3): the track frame has x along the track, y to the left, z up; its
origin R_t(s) runs on the track centre line at rail level, in the horizontal plane (no
gradient yet: z = 0). Curvature and cant height are piecewise linear in s: constant on
straights (0) and curves (1/R, h), linear over a transition from the end of the section
before to the start of the section after (a clothoid with a linear cant ramp; a transition
first or last connects to straight track). The cant h raises the outer rail over the inner by
h, measured over the contact spacing b (1.5 m nominal for standard gauge); the track frame
is rolled about its x axis by the cant angle phi_t = -asin(h/b) for a left-hand curve (the
frame's z axis leans towards the curve centre at +y), +asin(h/b) for a right-hand curve, and
A_t = Rz(heading) Rx(phi_t). Beyond its ends the track continues in its end state (see
``extended``): the same curvature, cant and heading rate.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numba import njit

from solver.case.schema import param

__all__ = [
    "CurveSection", "StraightSection", "TransitionSection", "TrackArrays", "TrackLayout",
    "GRAVITY", "N_TRACK_FIELDS", "T_S", "T_X", "T_Y", "T_Z", "T_HEADING", "T_CURVATURE",
    "T_CURVATURE_DS", "T_CANT", "T_CANT_DS", "T_CANT_DSS", "TRACK_FIELDS",
    "cant_deficiency_m", "grid_cell", "hermite", "sample_track", "track_angular_velocity", "track_at",
    "track_rotation", "unbalanced_lateral_acceleration",
]

GRAVITY = 9.80665  # m/s^2, standard gravity (ISO 80000-3)

_LENGTH = dict(unit="m", gt=0, expect="a length")


@dataclass(frozen=True)
class StraightSection:
    """Straight track: zero curvature, zero cant."""

    TYPE: ClassVar[str] = "straight"
    length_m: float = param(**_LENGTH, doc="length of the straight")


@dataclass(frozen=True)
class TransitionSection:
    """Clothoid transition: curvature and cant linear from the section before to the one after."""

    TYPE: ClassVar[str] = "transition"
    length_m: float = param(**_LENGTH, doc="length of the transition")


@dataclass(frozen=True)
class CurveSection:
    """Circular curve of constant radius and cant."""

    TYPE: ClassVar[str] = "curve"
    length_m: float = param(**_LENGTH, doc="length of the circular arc")
    radius_m: float = param(unit="m", gt=0, expect="a curve radius", doc="radius of the arc")
    direction: str = param("left", choices=("left", "right"),
                           doc="which way the track turns in the running direction")
    cant_mm: float = param(0.0, unit="mm", ge=0, le=300, expect="a cant",
                           doc="height of the outer rail over the inner rail")

    @property
    def signed_curvature(self) -> float:
        """1/m, positive for a left-hand curve (centre at +y)."""
        return (1.0 if self.direction == "left" else -1.0) / self.radius_m

    @property
    def signed_cant_m(self) -> float:
        """Cant in m with the sign of the curvature."""
        return float(np.sign(self.signed_curvature)) * self.cant_mm * 1e-3


# Gauss-Legendre rule on [0, 1]: 8 nodes integrate cos(heading) exactly to ~1e-15 relative
# while the heading changes by at most _MAX_TURN over the interval.
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
_GL_X, _GL_W = (_GL_X + 1.0) / 2.0, _GL_W / 2.0
_MAX_TURN = 0.25  # rad


@dataclass(frozen=True)
class TrackLayout:
    """Piecewise-linear curvature and cant over arc length; see the module docstring.

    Pieces k cover [s0[k], s0[k] + length[k]); curvature goes linearly from kappa0[k] to
    kappa1[k] (1/m) and signed cant from cant0[k] to cant1[k] (m); heading0[k] is the heading
    at the piece start (rad). ``anchor_s/x/y`` are points where the position is integrated
    once, close enough that the heading turns by at most 0.25 rad between them.
    """

    s0: np.ndarray
    length: np.ndarray
    kappa0: np.ndarray
    kappa1: np.ndarray
    cant0: np.ndarray
    cant1: np.ndarray
    heading0: np.ndarray
    contact_spacing_m: float
    anchor_s: np.ndarray
    anchor_x: np.ndarray
    anchor_y: np.ndarray

    @classmethod
    def from_sections(cls, sections, contact_spacing_m: float = 1.5) -> "TrackLayout":
        """Layout from case-file sections, starting at s = 0, heading 0, at the origin.

        Parameters
        ----------
        sections : sequence of StraightSection, TransitionSection, CurveSection
            In running order. Two transitions in a row are ambiguous and rejected.
        contact_spacing_m : float
            Lateral distance b (m) over which the cant is measured (1.5 m nominal).
        """
        ends = []  # (curvature, cant) at start and end of each section; None for transitions
        for i, sec in enumerate(sections):
            if isinstance(sec, TransitionSection):
                if i > 0 and isinstance(sections[i - 1], TransitionSection):
                    raise ValueError(f"track.sections[{i}]: two transitions in a row; put a "
                                     "straight or curve between them")
                ends.append(None)
            elif isinstance(sec, CurveSection):
                state = (sec.signed_curvature, sec.signed_cant_m)
                ends.append((state, state))
            else:
                ends.append(((0.0, 0.0), (0.0, 0.0)))
        rows = []
        for i, sec in enumerate(sections):
            if ends[i] is None:
                before = ends[i - 1][1] if i > 0 else (0.0, 0.0)
                after = ends[i + 1][0] if i + 1 < len(sections) else (0.0, 0.0)
                ends[i] = (before, after)
            (k0, h0), (k1, h1) = ends[i]
            rows.append((sec.length_m, k0, k1, h0, h1))
        return cls._build(0.0, rows, contact_spacing_m)

    @classmethod
    def _build(cls, s_start, rows, contact_spacing_m):
        """Assemble pieces (length, kappa0, kappa1, cant0, cant1) from ``s_start`` on, with
        heading 0 and position (0, 0) at s = 0."""
        if not rows:
            empty = np.zeros(0)
            return cls(*(empty,) * 7, float(contact_spacing_m), empty, empty, empty)
        length, k0, k1, h0, h1 = (np.array(c, dtype=float) for c in zip(*rows))
        if np.any(np.abs(np.concatenate((h0, h1))) >= contact_spacing_m):
            raise ValueError("cant must be smaller than the contact spacing")
        s0 = s_start + np.concatenate(([0.0], np.cumsum(length)[:-1]))
        turn = (k0 + k1) / 2.0 * length  # heading change over each piece
        heading0 = np.concatenate(([0.0], np.cumsum(turn)[:-1]))
        k = min(max(int(np.searchsorted(s0, 0.0, side="right")) - 1, 0), len(s0) - 1)
        heading0 -= _heading(0.0, s0[k], length[k], k0[k], k1[k], heading0[k])
        anchor_s = []
        for a, L, ka, kb in zip(s0, length, k0, k1):
            n = max(1, int(np.ceil(L * max(abs(ka), abs(kb)) / _MAX_TURN)))
            anchor_s.extend(a + L * np.arange(n) / n)
        anchor_s = np.array(anchor_s + [s0[-1] + length[-1]])
        layout = cls(s0, length, k0, k1, h0, h1, heading0, float(contact_spacing_m),
                     anchor_s, np.zeros(len(anchor_s)), np.zeros(len(anchor_s)))
        dx, dy = layout._integrate(anchor_s[:-1], anchor_s[1:])
        origin = np.searchsorted(anchor_s, 0.0)  # s = 0 starts a piece, hence an anchor
        for target, steps in ((layout.anchor_x, dx), (layout.anchor_y, dy)):
            cumulative = np.concatenate(([0.0], np.cumsum(steps)))
            target[:] = cumulative - cumulative[origin]
        return layout

    @property
    def length_m(self) -> float:
        """End of the last piece (m); the layout starts at s = 0 unless extended backwards."""
        return float(self.s0[-1] + self.length[-1]) if len(self.s0) else 0.0

    @property
    def start_m(self) -> float:
        return float(self.s0[0]) if len(self.s0) else 0.0

    def extended(self, s_start: float, s_end: float) -> "TrackLayout":
        """The same layout prolonged in its end states to cover [s_start, s_end] (m)."""
        rows = list(zip(self.length, self.kappa0, self.kappa1, self.cant0, self.cant1))
        k_first, h_first = (self.kappa0[0], self.cant0[0]) if rows else (0.0, 0.0)
        k_last, h_last = (self.kappa1[-1], self.cant1[-1]) if rows else (0.0, 0.0)
        start = min(s_start, self.start_m)
        if s_start < self.start_m:
            rows.insert(0, (self.start_m - s_start, k_first, k_first, h_first, h_first))
        if s_end > self.length_m:
            rows.append((s_end - self.length_m, k_last, k_last, h_last, h_last))
        return TrackLayout._build(start, rows, self.contact_spacing_m)

    def _piece(self, s):
        s = np.asarray(s, dtype=float)
        if len(self.s0) == 0 or np.any(s < self.start_m - 1e-9) or np.any(
                s > self.length_m + 1e-9):
            raise ValueError(f"arc length outside the layout [{self.start_m}, {self.length_m}] m;"
                             " use extended()")
        k = np.clip(np.searchsorted(self.s0, s, side="right") - 1, 0, len(self.s0) - 1)
        return s, k, s - self.s0[k]

    def curvature(self, s):
        """Curvature (1/m), positive turning left."""
        s, k, u = self._piece(s)
        return self.kappa0[k] + (self.kappa1[k] - self.kappa0[k]) * u / self.length[k]

    def curvature_ds(self, s):
        """d curvature / ds (1/m^2); constant on each piece."""
        s, k, u = self._piece(s)
        return (self.kappa1[k] - self.kappa0[k]) / self.length[k] + 0.0 * u

    def heading(self, s):
        """Heading angle of the track tangent from the x axis at s = 0 (rad), the integral of
        the curvature."""
        s, k, u = self._piece(s)
        return _heading(s, self.s0[k], self.length[k], self.kappa0[k], self.kappa1[k],
                        self.heading0[k])

    def cant_height(self, s):
        """Signed cant (m): outer over inner rail, with the sign of the curvature."""
        s, k, u = self._piece(s)
        return self.cant0[k] + (self.cant1[k] - self.cant0[k]) * u / self.length[k]

    def _cant_slope(self, s):
        s, k, u = self._piece(s)
        return (self.cant1[k] - self.cant0[k]) / self.length[k] + 0.0 * u

    def cant_angle(self, s):
        """Roll angle of the track frame (rad): phi_t = -asin(h / b)."""
        return -np.arcsin(self.cant_height(s) / self.contact_spacing_m)

    def cant_angle_ds(self, s):
        """d phi_t / ds = -h' / sqrt(b^2 - h^2) (rad/m)."""
        h, b = self.cant_height(s), self.contact_spacing_m
        return -self._cant_slope(s) / np.sqrt(b * b - h * h)

    def cant_angle_dss(self, s):
        """d^2 phi_t / ds^2 = -h'^2 h / (b^2 - h^2)^1.5 (rad/m^2), h'' = 0 within a piece."""
        h, b = self.cant_height(s), self.contact_spacing_m
        return -self._cant_slope(s) ** 2 * h / (b * b - h * h) ** 1.5

    def _integrate(self, a, b):
        """Integral of (cos, sin)(heading) from a to b (arrays, same piece or piece ends)."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        nodes = a[..., None] + (b - a)[..., None] * _GL_X
        psi = self.heading(np.clip(nodes, self.start_m, self.length_m))
        w = (b - a)[..., None] * _GL_W
        return (w * np.cos(psi)).sum(-1), (w * np.sin(psi)).sum(-1)

    def position(self, s):
        """Track-frame origin R_t(s) in the global frame (m), shape s.shape + (3,)."""
        s = np.asarray(s, dtype=float)
        self._piece(s)
        j = np.clip(np.searchsorted(self.anchor_s, s, side="right") - 1, 0,
                    len(self.anchor_s) - 1)
        dx, dy = self._integrate(self.anchor_s[j], s)
        return np.stack((self.anchor_x[j] + dx, self.anchor_y[j] + dy, 0.0 * s), axis=-1)

    def frame(self, s: float):
        """(R_t, A_t) at arc length s: position (3,) and rotation (3, 3), paper eq. 1."""
        rotation = np.empty((3, 3))
        track_rotation(float(self.heading(s)), float(self.cant_angle(s)), rotation)
        return self.position(float(s)), rotation


def _heading(s, s0, length, k0, k1, heading0):
    """Heading of a piece with linear curvature: heading0 + k0 u + (k1 - k0) u^2 / (2 L)."""
    u = s - s0
    return heading0 + k0 * u + (k1 - k0) * u * u / (2.0 * length)


# ---- sampled arrays for the compiled step -------------------------------------------------

TRACK_FIELDS = ("s", "x", "y", "z", "heading", "curvature", "curvature_ds", "cant_angle",
                "cant_angle_ds", "cant_angle_dss")
(T_S, T_X, T_Y, T_Z, T_HEADING, T_CURVATURE, T_CURVATURE_DS, T_CANT, T_CANT_DS,
 T_CANT_DSS) = range(len(TRACK_FIELDS))
N_TRACK_FIELDS = len(TRACK_FIELDS)


@dataclass(frozen=True)
class TrackArrays:
    """The layout sampled on a uniform s grid: ``table[field, i]``, fields ``TRACK_FIELDS``."""

    table: np.ndarray
    contact_spacing_m: float

    @property
    def ds(self) -> float:
        return float(self.table[T_S, 1] - self.table[T_S, 0])


def sample_track(layout: TrackLayout, s_max: float, ds: float, s_min: float = 0.0) -> TrackArrays:
    """Sample ``layout`` on s = s_min, s_min + ds, ... up to at least s_max (m).

    The layout is prolonged in its end states where [s_min, s_max] reaches beyond it.
    ``ds`` (m) of 0.5 m keeps the interpolated heading within 1e-8 rad on a 300 m curve.
    """
    if not ds > 0 or not s_max > s_min:
        raise ValueError("sample_track needs ds > 0 and s_max > s_min")
    n = int(np.ceil((s_max - s_min) / ds)) + 1
    s = s_min + ds * np.arange(n)
    layout = layout.extended(s[0], s[-1])
    table = np.empty((N_TRACK_FIELDS, n))
    table[T_S] = s
    table[T_X:T_Z + 1] = layout.position(s).T
    table[T_HEADING] = layout.heading(s)
    table[T_CURVATURE] = layout.curvature(s)
    table[T_CURVATURE_DS] = layout.curvature_ds(s)
    table[T_CANT] = layout.cant_angle(s)
    table[T_CANT_DS] = layout.cant_angle_ds(s)
    table[T_CANT_DSS] = layout.cant_angle_dss(s)
    return TrackArrays(table, layout.contact_spacing_m)


@njit(cache=True)
def hermite(y0, y1, m0, m1, t, h):
    """Cubic Hermite interpolation on a cell of width h at t in [0, 1] (slopes m per unit
    of the abscissa); returns (value, derivative by the abscissa)."""
    t2 = t * t
    t3 = t2 * t
    value = ((2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * h * m0
             + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * h * m1)
    slope = ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * h * m0
             + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * h * m1) / h
    return value, slope


@njit(cache=True, inline="always")
def grid_cell(s_first, ds, n, s):
    """Index i and fraction t of s in the uniform grid s_first + i ds (extrapolating at ends)."""
    i = int(np.floor((s - s_first) / ds))
    i = min(max(i, 0), n - 2)
    return i, (s - s_first) / ds - i


@njit(cache=True, inline="always")
def track_at(table, s, out):
    """Fill ``out[N_TRACK_FIELDS]`` with the track state at arc length s (m).

    Position, heading and cant angle by cubic Hermite interpolation (their s-derivatives are
    tabulated), the rates linearly; beyond the sampled range the end cell is extrapolated.
    """
    n = table.shape[1]
    ds = table[T_S, 1] - table[T_S, 0]
    i, t = grid_cell(table[T_S, 0], ds, n, s)
    for f in range(N_TRACK_FIELDS):
        out[f] = (1.0 - t) * table[f, i] + t * table[f, i + 1]
    h0 = table[T_HEADING, i]
    h1 = table[T_HEADING, i + 1]
    out[T_HEADING] = hermite(h0, h1, table[T_CURVATURE, i], table[T_CURVATURE, i + 1], t, ds)[0]
    out[T_X] = hermite(table[T_X, i], table[T_X, i + 1], np.cos(h0), np.cos(h1), t, ds)[0]
    out[T_Y] = hermite(table[T_Y, i], table[T_Y, i + 1], np.sin(h0), np.sin(h1), t, ds)[0]
    out[T_CANT] = hermite(table[T_CANT, i], table[T_CANT, i + 1], table[T_CANT_DS, i],
                          table[T_CANT_DS, i + 1], t, ds)[0]
    out[T_S] = s


@njit(cache=True, inline="always")
def track_rotation(heading, cant_angle, A):
    """Fill A (3, 3) with A_t = Rz(heading) Rx(cant_angle): track frame to global (paper eq. 1)."""
    cz, sz = np.cos(heading), np.sin(heading)
    cx, sx = np.cos(cant_angle), np.sin(cant_angle)
    A[0, 0], A[0, 1], A[0, 2] = cz, -sz * cx, sz * sx
    A[1, 0], A[1, 1], A[1, 2] = sz, cz * cx, -cz * sx
    A[2, 0], A[2, 1], A[2, 2] = 0.0, sx, cx


@njit(cache=True, inline="always")
def track_angular_velocity(curvature, cant_angle, cant_angle_ds, speed, omega):
    """Angular velocity (rad/s) of the track frame moving at ``speed`` (m/s) along s, in the
    track frame's own axes: A_t^T (heading_dot e_z + phi_dot Rz e_x) =
    (phi_dot, heading_dot sin phi, heading_dot cos phi), heading_dot = V kappa,
    phi_dot = V dphi/ds."""
    heading_rate = speed * curvature
    omega[0] = speed * cant_angle_ds
    omega[1] = heading_rate * np.sin(cant_angle)
    omega[2] = heading_rate * np.cos(cant_angle)


def unbalanced_lateral_acceleration(speed_m_s, radius_m, cant_m, contact_spacing_m=1.5):
    """Lateral acceleration in the plane of the canted track (m/s^2), outwards positive.

    a = v^2 / R cos(phi) - g sin(phi), sin(phi) = h / b: the centripetal acceleration
    and gravity resolved along the track-plane lateral axis. For small cant it is the
    textbook a = v^2 / R - g h / b.

    Parameters
    ----------
    speed_m_s : float
        Running speed v (m/s).
    radius_m : float
        Curve radius R (m).
    cant_m : float
        Cant h (m), outer over inner rail.
    contact_spacing_m : float
        Lateral distance b of the rail contact points (m), 1.5 m for standard gauge.
    """
    sin_phi = cant_m / contact_spacing_m
    return speed_m_s**2 / radius_m * np.sqrt(1.0 - sin_phi**2) - GRAVITY * sin_phi


def cant_deficiency_m(speed_m_s, radius_m, cant_m, contact_spacing_m=1.5):
    """Cant deficiency (m): the cant balancing v^2/R (b v^2 / (g R)) minus the cant h."""
    return contact_spacing_m * speed_m_s**2 / (GRAVITY * radius_m) - cant_m


