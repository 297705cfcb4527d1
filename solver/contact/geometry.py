"""Wheel-rail contact geometry of a rigid (or elastically displaced) wheelset on a track.

The contact geometry of the paper's section 2.2 (docs/theory.md). Two halves:

Placement (Python, once per case): the profiles become flat tables in the frames of the
search. A rail is inclined (1:40 by default), placed laterally by the gauge measured
``gauge_height`` (14 mm) below its top, and resampled on a uniform grid of the track's lateral
coordinate so that the search looks rail heights up in O(1). A wheel is placed on the axle by
the flange-back distance and its flange back's distance from the tape circle, and resampled as
radius r(Y) over the axle coordinate Y. The right wheel and rail are the mirror images of the
left ones (the Profile convention, contracts.md).

Search (numba, every evaluation): for each wheel sample the contact-candidate point on its
rolling circle by the projection-contour method (paper eq. 6, Zeng et al. 2012), its gap to the
rail along the contact normal, and every local minimum with overlap as a contact patch.

Frames (docs/user-guide.md, Conventions): track frame x forward, y left, z up; wheelset orientation
A = Rz(yaw) Rx(roll); left wheel and rail at +y.
"""

from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.interpolate import CubicHermiteSpline

from flexwheelset.errors import InputError
from flexwheelset.profiles._rail_frame import crossing, inclined_gauge_point
from solver.contact._scratch import scratch

# Depth below the rail top kept for contact: the S1002 flange is 28 mm high and touches the
# gauge corner at most about 20 mm below the top of the rail.
RAIL_CONTACT_DEPTH = 0.035  # m

# Columns of a wheel table row; W_NORMAL_SCALE is normal_scale(slope) of the row.
W_RADIUS, W_SLOPE, W_YW, W_NORMAL_SCALE = 0, 1, 2, 3
N_WHEEL_COLUMNS = 4
# Columns of a rail table row.
R_Z, R_SLOPE, R_CURVATURE, R_YR = 0, 1, 2, 3


@dataclass(frozen=True)
class TrackLayout:
    """Design position of the rails and wheels (all SI).

    gauge : distance between the gauge faces measured ``gauge_height`` below the rail top, m.
    gauge_height : depth below the rail top where the gauge is measured, m (EN 13848: 14 mm).
    rail_inclination : tangent of the rail cant towards the track centre (1/40; 0 for a rail
        profile that already contains the cant).
    flange_back : distance between the flange backs of the two wheels, m (UIC 1360).
    """

    gauge: float = 1.435
    gauge_height: float = 0.014
    rail_inclination: float = 1.0 / 40.0
    flange_back: float = 1.360


@dataclass(frozen=True)
class PlacedWheel:
    """A wheel as radius over the axle coordinate Y (wheelset frame, left wheel at +Y).

    y0, dy : first axle coordinate and spacing of the uniform grid, m.
    table : float64[n, N_WHEEL_COLUMNS] with columns W_RADIUS (m), W_SLOPE (dr/dY), W_YW
        (lateral coordinate on the wheel profile, m), W_NORMAL_SCALE (``normal_scale`` of the
        slope).
    centre_y : axle coordinate of the tape circle, m (the wheel's reference point).
    nominal_radius : tape-circle radius, m.
    """

    y0: float
    dy: float
    table: np.ndarray
    centre_y: float
    nominal_radius: float


@dataclass(frozen=True)
class PlacedRail:
    """A rail head as height over the track's lateral coordinate, on a uniform grid.

    y0, dy : first lateral coordinate and spacing, m.
    table : float64[n, 4] with columns R_Z (height, m, before the vertical offset), R_SLOPE
        (dz/dy), R_CURVATURE (d2z/dy2, 1/m), R_YR (lateral coordinate on the rail profile, m).
    top_z : height of the rail top in the same frame, m.
    """

    y0: float
    dy: float
    table: np.ndarray
    top_z: float


def rotate_profile(y, z, dz, ddz, angle):
    """Turn a profile curve about the x axis by ``angle`` (rad, positive tilts z towards -y).

    The curve is rotated as a rigid line; its slope follows from the rotated tangent and its
    second derivative from the curvature, which a rotation leaves unchanged.

    Parameters
    ----------
    y, z : ndarray
        Points of the curve, m.
    dz, ddz : ndarray
        dz/dy (1) and d2z/dy2 (1/m) at the points.
    angle : float
        Rotation angle, rad.

    Returns
    -------
    (ndarray, ndarray, ndarray, ndarray)
        Rotated y, z, dz/dy, d2z/dy2.
    """
    c, s = np.cos(angle), np.sin(angle)
    y_rot = c * y - s * z
    z_rot = s * y + c * z
    tangent_y = c - s * dz
    tangent_z = s + c * dz
    slope = tangent_z / tangent_y
    curvature = ddz / (1.0 + dz**2) ** 1.5
    return y_rot, z_rot, slope, curvature * (1.0 + slope**2) ** 1.5


def gauge_point(profile, angle, gauge_height):
    """Lateral position of the gauge face ``gauge_height`` below the top of an inclined rail.

    Measured on the inclined head: the top of the inclined rail profile, then the gauge face
    ``gauge_height`` below it. A rail Profile stops where it gets steeper than its grid can
    carry (about 79 degrees), which on a 60E1 head is 12 mm below the crown, above the gauge
    height; its reader keeps the gauge-side points of the file, ``metadata["gauge_face_m"]``,
    which are inclined with the rail (flexwheelset/profiles/_rail_frame.py). Turning the upright
    gauge point with the rail instead misses by 0.22 mm at 1:20 and 0.08 mm at 1:40 on 60E1
    (tests/test_profile_geometry.py): at 1:20 the gauge point on the inclined head lies about
    1 mm higher on the gauge corner.
    A Profile made in code without that record either carries only the upright gauge point
    (``metadata["gauge_point_y_m"]``, turned with the rail) or must itself reach the depth.

    Parameters
    ----------
    profile : Profile
        Upright rail profile (rail frame: crown at the origin, gauge side at -y).
    angle : float
        Inclination angle towards the track centre, rad.
    gauge_height : float
        Depth below the rail top, m.

    Returns
    -------
    float
        y of the gauge point after the inclination, m (crown of the upright rail at y = 0).
    """
    y, z, _, _ = rotate_profile(profile.y, profile.z, profile.dz, profile.ddz, angle)
    top = int(np.argmax(z))
    face = profile.metadata.get("gauge_face_m")
    recorded = profile.metadata.get("gauge_point_y_m")
    if face is not None:
        found = inclined_gauge_point(face[0], face[1], z[top], angle, gauge_height)
    elif recorded is not None and abs(gauge_height - 0.014) < 1e-9:  # recorded at 14 mm
        crown_z = float(np.max(profile.z))
        found = float(np.cos(angle) * recorded - np.sin(angle) * (crown_z - gauge_height))
    else:
        found = crossing(y, z, top, -1, z[top] - gauge_height)
    if found is None:
        raise InputError(f"rail profile {profile.name}: does not reach {gauge_height * 1e3:g} mm "
                         f"below the top on the gauge side at an inclination of {angle:.4f} rad, "
                         "so the gauge point is not defined")
    return found


def place_rail(profile, layout, side, spacing=1.0e-4):
    """Put a rail profile in the track frame (before its vertical offset) and resample it.

    The left rail (``side = 0``) is turned by the inclination towards the track centre and
    shifted so that its gauge point is at y = +gauge/2; the right rail (``side = 1``) is its
    mirror image. Only the part within ``RAIL_CONTACT_DEPTH`` of the top is kept.

    Parameters
    ----------
    profile : Profile
        Rail profile (left rail, gauge side at -y, z up), SI.
    layout : TrackLayout
        Gauge, gauge height and inclination.
    side : int
        0 left, 1 right.
    spacing : float
        Grid spacing of the table, m.

    Returns
    -------
    PlacedRail
    """
    angle = np.arctan(layout.rail_inclination)
    y, z, dz, ddz = rotate_profile(profile.y, profile.z, profile.dz, profile.ddz, angle)
    if np.any(np.diff(y) <= 0.0):
        raise InputError(f"rail profile {profile.name}: overhangs after an inclination of "
                         f"{layout.rail_inclination:g}; is the cant already in the profile?")
    y_gauge = gauge_point(profile, angle, layout.gauge_height)
    keep = z >= z.max() - RAIL_CONTACT_DEPTH
    first, last = np.nonzero(keep)[0][[0, -1]]
    y, z, dz, ddz = (a[first:last + 1] for a in (y, z, dz, ddz))
    y_rail = profile.y[first:last + 1]
    y = y + 0.5 * layout.gauge - y_gauge
    if side == 1:  # mirror image: y -> -y, slopes change sign, ascending order again
        y, z, dz, ddz, y_rail = -y[::-1], z[::-1], -dz[::-1], ddz[::-1], y_rail[::-1]
    n = int(np.floor((y[-1] - y[0]) / spacing)) + 1
    grid = y[0] + spacing * np.arange(n)
    # Cubic Hermite through heights and slopes (error of order h^4): linear interpolation
    # would err by h^2 / (8 R), 1.6e-8 m on the R80 arc, and the mirrored right rail, sampled at
    # other points, would differ from the left one by that much.
    table = np.empty((n, 4))
    hermite = CubicHermiteSpline(y, z, dz)
    table[:, R_Z] = hermite(grid)
    table[:, R_SLOPE] = hermite(grid, 1)
    table[:, R_CURVATURE] = np.interp(grid, y, ddz)
    table[:, R_YR] = np.interp(grid, y, y_rail)
    return PlacedRail(y0=float(grid[0]), dy=spacing, table=table, top_z=float(z.max()))


def place_wheel(profile, layout, side, nominal_radius, flange_back_offset, spacing=1.0e-4):
    """Put a wheel profile on the axle and resample it as radius over the axle coordinate.

    The tape circle sits at Y = +-(flange_back / 2 + flange_back_offset); the flange points to
    the track centre, so the left wheel (``side = 0``) has Y = Y_tape + y_w and the right wheel
    (``side = 1``) its mirror image Y = -(Y_tape + y_w).

    Parameters
    ----------
    profile : Profile
        Wheel profile (left wheel, flange at negative y, z = radius increase), SI.
    layout : TrackLayout
        Flange-back distance.
    side : int
        0 left, 1 right.
    nominal_radius : float
        Tape-circle radius, m.
    flange_back_offset : float
        Distance from the flange back to the tape circle, m (70 mm for S1002).
    spacing : float
        Grid spacing of the table, m.

    Returns
    -------
    PlacedWheel
    """
    if nominal_radius <= 0.0:
        raise InputError(f"nominal radius {nominal_radius} m: must be positive")
    centre = 0.5 * layout.flange_back + flange_back_offset
    n = int(np.floor((profile.y[-1] - profile.y[0]) / spacing)) + 1
    y_wheel = profile.y[0] + spacing * np.arange(n)
    if side == 1:
        y_wheel = y_wheel[::-1]
    table = np.empty((n, N_WHEEL_COLUMNS))
    table[:, W_RADIUS] = nominal_radius + np.interp(y_wheel, profile.y, profile.z)
    slope = np.interp(y_wheel, profile.y, profile.dz)
    table[:, W_SLOPE] = slope if side == 0 else -slope
    table[:, W_YW] = y_wheel
    table[:, W_NORMAL_SCALE] = [normal_scale(g) for g in table[:, W_SLOPE]]
    axle_y = centre + y_wheel if side == 0 else -(centre + y_wheel)
    return PlacedWheel(y0=float(axle_y[0]), dy=spacing, table=table,
                       centre_y=centre if side == 0 else -centre, nominal_radius=nominal_radius)


# --- search (numba) --------------------------------------------------------------------------

# Layout of a wheel's frame row (``frame[i]``), filled once per evaluation by ``set_frame``.
FR_C = 0  # 3: position of the wheel's tape-circle centre in the track frame
FR_A = 3  # 9: orientation Rz(yaw) Rx(roll) of the wheel, row-major
FR_COS_BETA, FR_SIN_BETA, FR_K = 12, 13, 14  # eq. 6 terms, see candidate_point
FR_RAIL_DY, FR_RAIL_DZ = 15, 16  # rail displacement (irregularity), m
N_FRAME = 17


@njit(cache=True, _nrt=False)
def set_frame(frame, centre, roll, yaw, rail_dy, rail_dz):
    """Fill a wheel's frame row: where its tape circle is and how it is turned.

    Parameters
    ----------
    frame : float64[N_FRAME]
        Row to fill (FR_* layout).
    centre : float64[3]
        Track-frame position of the wheel's tape-circle centre on the axle, m.
    roll, yaw : float
        Roll and yaw of the wheel (rigid plus elastic), rad.
    rail_dy, rail_dz : float
        Lateral and vertical displacement of the rail under this wheel, m.
    """
    cr, sr = np.cos(roll), np.sin(roll)
    cy, sy = np.cos(yaw), np.sin(yaw)
    frame[FR_C + 0] = centre[0]
    frame[FR_C + 1] = centre[1]
    frame[FR_C + 2] = centre[2]
    # A = Rz(yaw) Rx(roll) (paper eq. 4)
    frame[FR_A + 0], frame[FR_A + 1], frame[FR_A + 2] = cy, -sy * cr, sy * sr
    frame[FR_A + 3], frame[FR_A + 4], frame[FR_A + 5] = sy, cy * cr, -cy * sr
    frame[FR_A + 6], frame[FR_A + 7], frame[FR_A + 8] = 0.0, sr, cr
    # Eq. 6 in our frame: theta = asin(-f' cos(roll) sin(yaw) / R) + atan(sin(roll) sin(yaw)
    # / cos(yaw)), R = sqrt(cos^2 yaw + sin^2 roll sin^2 yaw); the sign of the second term is
    # the paper's with z up instead of down.
    big_r = np.sqrt(cy * cy + sr * sr * sy * sy)
    frame[FR_COS_BETA] = cy / big_r
    frame[FR_SIN_BETA] = sr * sy / big_r
    frame[FR_K] = cr * sy / big_r
    frame[FR_RAIL_DY] = rail_dy
    frame[FR_RAIL_DZ] = rail_dz


@njit(cache=True, inline="always")
def rail_interval(n_rows, y0, dy, y):
    """Interval of a rail table (``n_rows`` rows from ``y0``, spacing ``dy``) at lateral
    coordinate ``y``: (row k, fraction u of the interval, whether ``y`` lies on the table;
    off it, the nearest interval, extended)."""
    t = (y - y0) / dy
    k = int(np.floor(t))
    on_rail = 0 <= k < n_rows - 1
    # clamped rather than branched: the caller selects by on_rail (``gap_to_rail``)
    k = min(max(k, 0), n_rows - 2)
    return k, t - k, on_rail


@njit(cache=True, inline="always")
def hermite_height(z0, z1, m0, m1, u):
    """Cubic Hermite interpolation at fraction ``u`` between heights z0, z1 with the slopes
    m0, m1 scaled to the interval."""
    u2, u3 = u * u, u * u * u
    return ((2 * u3 - 3 * u2 + 1) * z0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * z1
            + (u3 - u2) * m1)


@njit(cache=True, inline="always")
def rail_height(rail, y0, dy, y):
    """Rail height and slope at track lateral coordinate ``y`` (cubic Hermite in the table).

    Parameters
    ----------
    rail : float64[n, 4]
        Rail table (R_* columns).
    y0, dy : float
        First coordinate and spacing of the table, m.
    y : float
        Lateral coordinate, m.

    Returns
    -------
    (float, float, bool)
        Height (m), slope dz/dy, and whether ``y`` lies on the table (off it, the height and
        slope are those of the nearest table interval, extended).
    """
    k, u, on_rail = rail_interval(rail.shape[0], y0, dy, y)
    z = hermite_height(rail[k, R_Z], rail[k + 1, R_Z], rail[k, R_SLOPE] * dy,
                       rail[k + 1, R_SLOPE] * dy, u)
    slope = (1.0 - u) * rail[k, R_SLOPE] + u * rail[k + 1, R_SLOPE]
    return z, slope, on_rail


@njit(cache=True, inline="always")
def normal_scale(slope):
    """1 / |(.., -slope, ..)|: the length scale of the wheel's surface normal at a sample
    of slope dr/dY (``candidate_point``); tabulated per sample, as the coarse scan evaluates
    it at every sample it visits."""
    return 1.0 / np.sqrt(1.0 + slope * slope)


@njit(cache=True, inline="always")
def candidate_point(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, kf):
    """Contact-candidate point of one wheel sample and its gap to the rail.

    The point of the rolling circle at wheel sample ``kf`` where the wheel surface normal is
    perpendicular to the track's x axis (a straight rail can only touch there): paper eq. 6
    (projection-contour method, Zeng et al. 2012). Under yaw this point leads or lags the axle
    by about r tan(delta) tan(yaw), 10-20 mm on the flange. The gap is the vertical distance to
    the rail times the cosine of the contact angle, the separation along the normal to first
    order in the gap (exact where the surfaces are parallel, i.e. at a gap minimum).

    Parameters
    ----------
    wheel : float64[n, 3]
        Wheel table (W_* columns).
    wheel_y0, wheel_dy : float
        Axle coordinate of the first sample and the spacing, m.
    centre_y : float
        Axle coordinate of the wheel's tape circle, m.
    frame : float64[N_FRAME]
        The wheel's frame row (``set_frame``).
    rail : float64[m, 4]
        Table of the rail under this wheel.
    rail_y0, rail_dy : float
        First coordinate and spacing of the rail table, m.
    kf : float
        Sample index, fractional values interpolate linearly.

    Returns
    -------
    tuple of float
        gap (m; +1.0 when the point is off the rail), px, py, pz (track frame, m), ny, nz
        (the rail's normal into the wheel, track frame; its x part is zero), radius (m), y_w (m),
        cos_radial (cosine between the normal and the wheel radius, for the rolling-direction
        curvature cos_radial / radius by Meusnier's theorem).
    """
    r, g, y_w, inv = wheel_row(wheel, kf)
    axle_y = wheel_y0 + kf * wheel_dy - centre_y
    px, py, pz, ny, nz = wheel_point(r, g, inv, axle_y, frame)
    gap = gap_to_rail(py, pz, nz, frame, rail, rail_y0, rail_dy)
    return gap, px, py, pz, ny, nz, r, y_w, inv


@njit(cache=True, inline="always")
def wheel_row(wheel, kf):
    """Radius (m), slope, profile coordinate y_w (m) and normal scale of the wheel table at
    the fractional sample ``kf`` (0 <= kf <= n - 1), linear between the samples."""
    k = int(kf)
    if k >= wheel.shape[0] - 1:
        k = wheel.shape[0] - 2
    u = kf - k
    if u == 0.0:
        # on a sample (the coarse scan, the walks): its own row, the normal's scale included
        return wheel[k, W_RADIUS], wheel[k, W_SLOPE], wheel[k, W_YW], wheel[k, W_NORMAL_SCALE]
    g = (1.0 - u) * wheel[k, W_SLOPE] + u * wheel[k + 1, W_SLOPE]
    return ((1.0 - u) * wheel[k, W_RADIUS] + u * wheel[k + 1, W_RADIUS], g,
            (1.0 - u) * wheel[k, W_YW] + u * wheel[k + 1, W_YW], normal_scale(g))


@njit(cache=True, inline="always")
def wheel_point(r, g, inv, axle_y, frame):
    """Track-frame point (px, py, pz) and rail normal (ny, nz) of the contact candidate on the
    rolling circle of radius ``r``, slope ``g`` and normal scale ``inv`` (paper eq. 6).
    Free of branches and table look-ups, so that a loop over samples runs in SIMD lanes."""
    s = min(max(-g * frame[FR_K], -1.0), 1.0)
    c = np.sqrt(1.0 - s * s)
    sin_t = s * frame[FR_COS_BETA] + c * frame[FR_SIN_BETA]
    cos_t = c * frame[FR_COS_BETA] - s * frame[FR_SIN_BETA]
    # point and outward normal (sin t, -g, -cos t) / |.| in the wheel frame
    bx, by, bz = r * sin_t, axle_y, -r * cos_t
    a3, a4, a5 = frame[FR_A + 3], frame[FR_A + 4], frame[FR_A + 5]
    a6, a7, a8 = frame[FR_A + 6], frame[FR_A + 7], frame[FR_A + 8]
    px = frame[FR_C + 0] + frame[FR_A + 0] * bx + frame[FR_A + 1] * by + frame[FR_A + 2] * bz
    py = frame[FR_C + 1] + a3 * bx + a4 * by + a5 * bz
    pz = frame[FR_C + 2] + a6 * bx + a7 * by + a8 * bz
    ny = -(a3 * sin_t - a4 * g - a5 * cos_t) * inv
    nz = -(a6 * sin_t - a7 * g - a8 * cos_t) * inv
    return px, py, pz, ny, nz


@njit(cache=True, inline="always")
def gap_to_rail(py, pz, nz, frame, rail, rail_y0, rail_dy):
    """Gap (m) along the normal of a wheel point at (py, pz) with normal height nz above the
    displaced rail; +1.0 off the rail table or where the normal does not point up."""
    zr, _, on_rail = rail_height(rail, rail_y0, rail_dy, py - frame[FR_RAIL_DY])
    return normal_gap(pz, nz, zr, frame, on_rail)


@njit(cache=True, inline="always")
def normal_gap(pz, nz, zr, frame, on_rail):
    """Gap (m) along the normal of a wheel point at height ``pz`` with normal height ``nz``
    above the rail height ``zr`` (before the rail's vertical displacement); +1.0 off the rail
    table or where the normal does not point up (``gap_to_rail``)."""
    gap = (pz - zr - frame[FR_RAIL_DZ]) * nz
    return gap if on_rail and nz > 0.0 else 1.0


# Samples ``rail_gaps`` takes at most at once.
RAIL_GAPS_BLOCK = 32


@njit(cache=True, inline="always")
def rail_gaps(py, pz, nz, m, frame, rail, rail_y0, rail_dy, gaps, offset):
    """``gap_to_rail`` of the first ``m`` (<= RAIL_GAPS_BLOCK) wheel points (py, pz, nz) into
    gaps[offset:offset + m], in parts that run in SIMD lanes: the rail intervals, then the
    rail's rows read one by one, then the heights and gaps. The same operations as
    ``gap_to_rail`` for each point."""
    row, u, on = scratch(RAIL_GAPS_BLOCK), scratch(RAIL_GAPS_BLOCK), scratch(RAIL_GAPS_BLOCK)
    z0, z1, m0, m1 = (scratch(RAIL_GAPS_BLOCK), scratch(RAIL_GAPS_BLOCK),
                      scratch(RAIL_GAPS_BLOCK), scratch(RAIL_GAPS_BLOCK))
    n_rail = rail.shape[0]
    for j in range(m):
        k, u[j], on_rail = rail_interval(n_rail, rail_y0, rail_dy, py[j] - frame[FR_RAIL_DY])
        row[j], on[j] = k, 1.0 if on_rail else 0.0
    for j in range(m):
        k = int(row[j])
        z0[j], z1[j] = rail[k, R_Z], rail[k + 1, R_Z]
        m0[j], m1[j] = rail[k, R_SLOPE] * rail_dy, rail[k + 1, R_SLOPE] * rail_dy
    for j in range(m):
        zr = hermite_height(z0[j], z1[j], m0[j], m1[j], u[j])
        gaps[offset + j] = normal_gap(pz[j], nz[j], zr, frame, on[j] != 0.0)


# Samples the coarse scan takes per block (``coarse_gaps``).
COARSE_BLOCK = RAIL_GAPS_BLOCK


@njit(cache=True, fastmath=True, _nrt=False)
def coarse_gaps(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, k_lo, stride,
                coarse, n_coarse):
    """Gaps of the wheel samples k_lo, k_lo + stride, ... (``n_coarse`` of them) into ``coarse``:
    the coarse scan of ``search_wheel``, the gaps of ``candidate_point`` at whole samples.

    In blocks: the samples' rows are copied out of the table, their points computed in SIMD
    lanes (``wheel_point``), then their gaps to the rail (``rail_gaps``).
    """
    r, g, inv = scratch(COARSE_BLOCK), scratch(COARSE_BLOCK), scratch(COARSE_BLOCK)
    axle_y, py, pz, nz = (scratch(COARSE_BLOCK), scratch(COARSE_BLOCK), scratch(COARSE_BLOCK),
                          scratch(COARSE_BLOCK))
    for first in range(0, n_coarse, COARSE_BLOCK):
        m = min(COARSE_BLOCK, n_coarse - first)
        for j in range(m):
            k = k_lo + (first + j) * stride
            r[j], g[j], inv[j] = wheel[k, W_RADIUS], wheel[k, W_SLOPE], wheel[k, W_NORMAL_SCALE]
            axle_y[j] = wheel_y0 + float(k) * wheel_dy - centre_y
        for j in range(m):
            _, py[j], pz[j], _, nz[j] = wheel_point(r[j], g[j], inv[j], axle_y[j], frame)
        rail_gaps(py, pz, nz, m, frame, rail, rail_y0, rail_dy, coarse, first)


# Columns of a patch row found by ``search_wheel``: P_KF sample index of the gap minimum,
# P_GAP its gap (m), P_PENETRATION the approach its normal contact takes (m; the overlap
# -P_GAP unless it shares a merged overlap, ``share_merged_overlaps``), P_CURVATURE_Y the
# fitted lateral relative curvature (1/m), P_HERTZIAN 1.0 or 0.0, P_LEFT / P_RIGHT the
# patch's extent to each side in samples (the fit width, the walls of Kik-Piotrowski);
# P_REACH_* the overlap's reach to the edge or the saddle, P_SADDLE_* the gap at the saddle
# to a merged neighbour (m, 1.0 without one).
(P_KF, P_GAP, P_CURVATURE_Y, P_HERTZIAN, P_LEFT, P_RIGHT, P_PENETRATION, P_REACH_LEFT,
 P_REACH_RIGHT, P_SADDLE_LEFT, P_SADDLE_RIGHT) = range(11)
N_PATCH = 11
# Lateral relative curvature below which a patch counts as conformal (docs/theory.md: a gap
# within about 10 um over 10 mm, i.e. B < 10e-6 / (5e-3)^2 = 0.4 1/m) and is not Hertzian.
CONFORMAL_CURVATURE = 0.4  # 1/m
# Gap below which a coarse minimum is refined: the coarse grid can miss at most
# B (stride / 2)^2 of a minimum, 25 um for a 1 mm stride on the sharpest gauge corner
# (B about 100 1/m).
REFINE_GAP = 1.0e-4  # m
N_FIT = 13  # samples of the gap fitted over a patch's width
# Separation below the deepest point of an overlap, as a fraction of the patch's approach,
# where its contact patch ends: a Hertzian patch (paraboloidal gap A x^2 + B y^2) ends at
# A a^2 = f delta along one axis and B b^2 = (1 - f) delta along the other, f = 1/2 for a
# circle and 0.45-0.55 for axis ratios 1/1.5-1.5 (Johnson 1985, section 4.2; docs/
# references.md [Johnson 1985]). The virtual penetration of Kik-Piotrowski is the same idea.
PATCH_DEPTH = 0.5
# A patch is not Hertzian when its gap is no paraboloid: when, on either side, the curvature
# of the gap over the patch width (PATCH_DEPTH) and over the whole overlap differ by more
# than this factor, or the curvatures of the two sides do (a patch across an arc joint).
# A curvature off by 25 % moves the Hertz peak pressure by about 8 %.
NON_PARABOLIC = 1.25


@njit(cache=True, inline="always")
def _gap(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, kf):
    """Gap (m) of wheel sample ``kf``; see ``candidate_point``."""
    return candidate_point(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy,
                           kf)[0]


# Width of the bracket (samples) at which ``gap_crossings`` stops: the crossing then moves
# continuously with the pose.
CROSSING_TOLERANCE = 1e-3
# A bracket that needs no crossing (``gap_crossings``): its width is below the tolerance at once.
NO_BRACKET = (0.0, -1.0, 0.0, 1.0)


@njit(cache=True, inline="always")
def gap_crossings(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy,
                  bracket_a, bracket_b, level):
    """Sample indices where the gap crosses ``level`` in two brackets, solved side by side.

    Each bracket is (k_in, g_in, k_out, g_out): a sample index with a gap below ``level`` and
    its gap (m), and one with a gap at or above it. Regula falsi with the Illinois
    modification on the continuous gap function, to CROSSING_TOLERANCE; the arguments before
    ``bracket_a`` are those of ``candidate_point``. With ``level`` 0 this is the edge of an
    overlap. The two brackets are independent chains of gap evaluations, taken in one loop so
    that the processor overlaps them; each does the operations it would do alone
    (``NO_BRACKET`` for a side that needs none).

    Returns
    -------
    (float, float)
        Fractional sample index of each crossing.
    """
    k_in, g_in, k_out, g_out = scratch(2), scratch(2), scratch(2), scratch(2)
    k, g, side = scratch(2), scratch(2), scratch(2)
    k_in[0], g_in[0], k_out[0], g_out[0] = bracket_a
    k_in[1], g_in[1], k_out[1], g_out[1] = bracket_b
    for i in range(2):
        g_in[i] -= level
        g_out[i] -= level
        side[i] = 0.0
    for _ in range(20):
        active = False
        for i in range(2):
            k[i] = k_in[i] - g_in[i] * (k_out[i] - k_in[i]) / (g_out[i] - g_in[i])
            active = active or abs(k_out[i] - k_in[i]) >= CROSSING_TOLERANCE
        if not active:
            break
        for i in range(2):
            g[i] = _gap(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy,
                        k[i]) - level
        for i in range(2):
            if abs(k_out[i] - k_in[i]) < CROSSING_TOLERANCE:  # this lane is done
                continue
            if g[i] < 0.0:
                k_in[i], g_in[i] = k[i], g[i]
                if side[i] == -1.0:
                    g_out[i] *= 0.5
                side[i] = -1.0
            else:
                k_out[i], g_out[i] = k[i], g[i]
                if side[i] == 1.0:
                    g_in[i] *= 0.5
                side[i] = 1.0
    return k[0], k[1]


@njit(cache=True, inline="always")
def _lateral_distance(dy, dz, dk):
    """Signed distance (m) across the patch of a candidate point from the gap minimum.

    The chord (dy, dz) in the track's cross-section, signed by the side of the minimum the
    sample lies on (``dk``, samples). Unlike a projection on the tangent at the minimum it
    keeps growing where the locus of candidate points bends sharply (a flange under large
    yaw), so the samples stay in order.
    """
    d = np.sqrt(dy * dy + dz * dz)
    return d if dk >= 0.0 else -d


@njit(cache=True, inline="always")
def lateral_curvature_fit(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy,
                          kf, left, right):
    """Lateral relative curvature B of a patch from a parabola fitted to the gap over its width.

    Hertz needs B = (1/R_wheel,y + 1/R_rail,y) / 2 (docs/references.md [Johnson 1985]); near a gap minimum
    the gap is g0 + B s^2 in the lateral distance s across the patch (``_lateral_distance``).
    Fitting over the patch width (``_patch_widths``) averages the profile curvature the patch
    actually sees and is not spoiled by the noise of pointwise second derivatives, as
    non-Hertzian codes take the gap over the patch. Where the patch spans an arc joint of a
    profile (R80 to R13 of a rail head, the tread to the flange root of a wheel) the overlap
    reaches far onto the flatter arc, whose curvature a fit over the whole overlap would take
    although it carries little (Manchester benchmark A-2.2, tests/test_manchester.py).

    Parameters
    ----------
    wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy :
        As for ``candidate_point``.
    kf : float
        Sample index of the gap minimum.
    left, right : float
        Extent of the fit to each side of ``kf``, in samples.

    Returns
    -------
    float
        B, 1/m (the quadratic coefficient of the fit; not positive for a concave fit).
    """
    out = candidate_point(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, kf)
    py0, pz0 = out[2], out[3]
    n_max = wheel.shape[0] - 1.0
    # the samples' candidate points (``candidate_point``) and their gaps computed side by side,
    # independent of each other, then summed in order
    ks, r, slope, inv, axle_y = (scratch(N_FIT), scratch(N_FIT), scratch(N_FIT), scratch(N_FIT),
                                 scratch(N_FIT))
    py, pz, nz, gaps = scratch(N_FIT), scratch(N_FIT), scratch(N_FIT), scratch(N_FIT)
    for j in range(N_FIT):
        k = kf - left + (left + right) * j / (N_FIT - 1)
        ks[j] = k
        # clamped for the look-up only: samples off the wheel are left out of the sums
        r[j], slope[j], _, inv[j] = wheel_row(wheel, min(max(k, 0.0), n_max))
        axle_y[j] = wheel_y0 + k * wheel_dy - centre_y
    for j in range(N_FIT):
        _, py[j], pz[j], _, nz[j] = wheel_point(r[j], slope[j], inv[j], axle_y[j], frame)
    rail_gaps(py, pz, nz, N_FIT, frame, rail, rail_y0, rail_dy, gaps, 0)
    # normal equations of g = c0 + c1 s + c2 s^2
    s0 = s1 = s2 = s3 = s4 = g0 = g1 = g2 = 0.0
    for j in range(N_FIT):
        k = ks[j]
        if k < 0.0 or k > n_max:
            continue
        s = _lateral_distance(py[j] - py0, pz[j] - pz0, k - kf)
        gap = gaps[j]
        s0 += 1.0
        s1 += s
        s2 += s * s
        s3 += s * s * s
        s4 += s * s * s * s
        g0 += gap
        g1 += gap * s
        g2 += gap * s * s
    # Cramer's rule for the 3 x 3 symmetric system
    det = s0 * (s2 * s4 - s3 * s3) - s1 * (s1 * s4 - s3 * s2) + s2 * (s1 * s3 - s2 * s2)
    if det == 0.0:
        return 0.0
    det2 = s0 * (s2 * g2 - g1 * s3) - s1 * (s1 * g2 - g1 * s2) + g0 * (s1 * s3 - s2 * s2)
    return det2 / det


@njit(cache=True, inline="always")
def _refine_extremum(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy,
                     coarse, j, n_coarse, k_lo, stride, sign):
    """Gap minimum (``sign`` = 1) or maximum (``sign`` = -1) near coarse sample ``j``, on the
    full grid and between its samples.

    Starts at the vertex of the parabola through the coarse neighbours, walks sample by
    sample to the local extremum of sign * gap, then takes the vertex of the parabola through
    three samples. Returns (fractional sample index, gap there in m).
    """
    n = wheel.shape[0]
    k = k_lo + j * stride
    if 0 < j < n_coarse - 1:
        curv = sign * (coarse[j - 1] - 2.0 * coarse[j] + coarse[j + 1])
        if curv > 0.0 and coarse[j - 1] < 1.0 and coarse[j + 1] < 1.0:
            k += int(round(0.5 * stride * sign * (coarse[j - 1] - coarse[j + 1]) / curv))
            k = min(max(k, 1), n - 2)
    g_k = _gap(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, float(k))
    if k <= 0 or k >= n - 1:
        return float(k), g_k
    g_minus = _gap(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, k - 1.0)
    g_plus = _gap(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, k + 1.0)
    # Walk to the extremum however far it is: a walk cut short ends on a slope, not at an
    # extremum, and a dimple of the coarse gaps then became a patch with the full overlap of
    # the slope (S1002 / 60E1 near 0.3 mm of shift); a walk into a neighbouring
    # minimum ends as its duplicate. A step keeps the two gaps it already has.
    while True:
        if sign * g_minus < sign * g_k and sign * g_minus <= sign * g_plus:
            k, g_plus, g_k = k - 1, g_k, g_minus
            if k <= 0:
                return float(k), g_k
            g_minus = _gap(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy,
                           k - 1.0)
        elif sign * g_plus < sign * g_k:
            k, g_minus, g_k = k + 1, g_k, g_plus
            if k >= n - 1:
                return float(k), g_k
            g_plus = _gap(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy,
                          k + 1.0)
        else:
            break
    per_sample2 = 0.5 * sign * (g_minus - 2.0 * g_k + g_plus)
    if per_sample2 > 0.0 and g_minus < 1.0 and g_plus < 1.0:
        shift = 0.25 * sign * (g_minus - g_plus) / per_sample2
        return k + shift, g_k - sign * per_sample2 * shift * shift
    return float(k), g_k


@njit(cache=True, inline="always")
def _overlap_bracket(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, coarse,
                     j, n_coarse, k_lo, stride, kf, g_min, step):
    """Where the overlap of the minimum at ``kf`` ends to one side (``step`` -1 or +1).

    Walks the coarse gaps outwards while they overlap; a rise and fall inside the overlap
    means a merged neighbouring minimum, and the reach stops at the gap maximum between them
    (the saddle, refined on the full grid so that it moves continuously with the pose).
    Otherwise the edge is where the continuous gap crosses zero (``gap_crossings``), so that
    the fit width, and with it the curvature and the force, change continuously with the pose.
    Returns (reach in samples, or -1.0 when the edge is still to be found in the bracket; the
    bracket (``gap_crossings``); gap at the saddle, m, or 1.0 without a merged neighbour).
    """
    jj = j
    merged = False
    while 0 <= jj + step < n_coarse and coarse[jj + step] < 0.0:
        if coarse[jj + step] < coarse[jj]:
            merged = True
            break
        jj += step
    if merged:
        k_saddle, g_saddle = _refine_extremum(wheel, wheel_y0, wheel_dy, centre_y, frame, rail,
                                              rail_y0, rail_dy, coarse, jj, n_coarse, k_lo,
                                              stride, -1.0)
        if g_saddle < 0.0:
            return abs(k_saddle - kf), NO_BRACKET, g_saddle
        # the gap rises above zero between the coarse samples: two separate overlaps
        return -1.0, (kf, g_min, k_saddle, g_saddle), 1.0
    k_in, g_in = kf, g_min
    if jj != j:
        k_in, g_in = float(k_lo + jj * stride), coarse[jj]
    if 0 <= jj + step < n_coarse and coarse[jj + step] < 1.0:
        return -1.0, (k_in, g_in, float(k_lo + (jj + step) * stride), coarse[jj + step]), 1.0
    return abs(k_in - kf) + 0.5 * stride, NO_BRACKET, 1.0


@njit(cache=True, inline="always")
def _overlap_reaches(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, coarse,
                     j, n_coarse, k_lo, stride, kf, g_min):
    """How far the overlap of the minimum at ``kf`` reaches to the left and to the right
    (``_overlap_bracket``, both edges found together). Returns (reach left, saddle left,
    reach right, saddle right): reaches in samples, saddle gaps in m (1.0 without one)."""
    reach_left, bracket_left, saddle_left = _overlap_bracket(
        wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, coarse, j,
        n_coarse, k_lo, stride, kf, g_min, -1)
    reach_right, bracket_right, saddle_right = _overlap_bracket(
        wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, coarse, j,
        n_coarse, k_lo, stride, kf, g_min, 1)
    edge_left, edge_right = gap_crossings(wheel, wheel_y0, wheel_dy, centre_y, frame, rail,
                                          rail_y0, rail_dy, bracket_left, bracket_right, 0.0)
    if reach_left < 0.0:
        reach_left = abs(edge_left - kf)
    if reach_right < 0.0:
        reach_right = abs(edge_right - kf)
    return reach_left, saddle_left, reach_right, saddle_right


@njit(cache=True, inline="always")
def _patch_widths(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, kf, gap,
                  depth, extent_left, extent_right):
    """Width of a contact patch to each side of its gap minimum, and whether the gap is
    parabolic there.

    The patch ends where the gap has risen by PATCH_DEPTH times the approach ``depth`` above
    the minimum ``gap`` at ``kf`` (found on the continuous gap, so it moves continuously
    with the pose), or at the end of the overlap ``extent_left`` / ``extent_right`` (samples)
    where the gap does not rise that far (a saddle to a merged neighbour). A parabola has
    its patch edge at sqrt(PATCH_DEPTH) of the overlap's half width; the gap counts as
    parabolic unless the curvatures PATCH_DEPTH depth / patch_width^2 and depth /
    overlap_width^2 differ by more than NON_PARABOLIC. Both edges are found together
    (``gap_crossings``).
    Returns (width left, parabolic left, width right, parabolic right), widths in samples.
    """
    level = gap + PATCH_DEPTH * depth
    k_left, k_right = kf - extent_left, kf + extent_right
    g_left = _gap(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, k_left)
    g_right = _gap(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, k_right)
    rises_left = depth > 0.0 and g_left > level and g_left < 1.0
    rises_right = depth > 0.0 and g_right > level and g_right < 1.0
    edge_left, edge_right = gap_crossings(
        wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy,
        (kf, gap, k_left, g_left) if rises_left else NO_BRACKET,
        (kf, gap, k_right, g_right) if rises_right else NO_BRACKET, level)
    width_left, parabolic_left = _width_and_shape(extent_left, edge_left, kf, rises_left)
    width_right, parabolic_right = _width_and_shape(extent_right, edge_right, kf, rises_right)
    return width_left, parabolic_left, width_right, parabolic_right


@njit(cache=True, inline="always")
def _width_and_shape(extent, edge, kf, rises):
    """Width of a patch to one side (samples) and whether its gap is parabolic there
    (``_patch_widths``): the overlap's extent when the gap does not rise to the patch edge."""
    if not rises:
        return extent, True
    width = max(abs(edge - kf), 1.0)
    ratio = PATCH_DEPTH * (extent / width) ** 2
    return width, 1.0 / NON_PARABOLIC <= ratio <= NON_PARABOLIC


@njit(cache=True, inline="always")
def _keep_patch(patches, n_found, kf, gap, left, right, saddle_left, saddle_right):
    """Store a patch row (minimum, gap, reaches and saddles to each side), replacing the
    shallowest one when all rows are taken. Returns the number of rows in use."""
    row = n_found
    if n_found == patches.shape[0]:
        row = 0
        for m in range(1, patches.shape[0]):
            if patches[m, P_GAP] > patches[row, P_GAP]:
                row = m
        if patches[row, P_GAP] <= gap:
            return n_found
    else:
        n_found += 1
    patches[row, P_KF] = kf
    patches[row, P_GAP] = gap
    patches[row, P_REACH_LEFT] = left
    patches[row, P_REACH_RIGHT] = right
    patches[row, P_SADDLE_LEFT] = saddle_left
    patches[row, P_SADDLE_RIGHT] = saddle_right
    return n_found


@njit(cache=True, inline="always")
def share_merged_overlaps(patches, n_found):
    """Penetration and extent of every patch, shared continuously where overlaps merge.

    Two neighbouring gap minima g_1, g_2 < 0 whose overlaps merge over a saddle of gap
    g_s < 0 are one overlap with two wells. Each patch takes its own depth below the saddle,
    d_i = g_s - g_i, plus the share d_i / (d_1 + d_2) of the common approach -g_s: at
    g_s = 0 this is each patch's own overlap -g_i (separate patches), a minimum born inside
    an overlap (d = 0) carries nothing, and the deeper patch takes the whole approach as the
    shallower one vanishes into it. Counting the common approach in full for both, as
    separate patches, gave the newborn patch its full overlap at once (a jump of 20 kN per
    micrometre of lateral shift on S1002 / 60E1). The extent on the merged side
    moves the same way, from the saddle (a distinct neighbour, f = 1) to the neighbour's far
    edge (a vanishing one, f = 0) with f = d_neighbour / -g_neighbour, so that the fitted
    curvature is continuous too. Fills P_PENETRATION, P_LEFT and P_RIGHT from the search's
    P_GAP, P_REACH_* and P_SADDLE_*.
    """
    for m in range(n_found):
        patches[m, P_PENETRATION] = -patches[m, P_GAP]
        patches[m, P_LEFT] = patches[m, P_REACH_LEFT]
        patches[m, P_RIGHT] = patches[m, P_REACH_RIGHT]
    for m in range(n_found):
        g_s = patches[m, P_SADDLE_RIGHT]
        if g_s >= 0.0:
            continue
        k_s = patches[m, P_KF] + patches[m, P_REACH_RIGHT]
        for p in range(n_found):
            if (p == m or patches[p, P_SADDLE_LEFT] >= 0.0
                    or abs(patches[p, P_KF] - patches[p, P_REACH_LEFT] - k_s) > 1.0):
                continue
            g_m, g_p = patches[m, P_GAP], patches[p, P_GAP]
            d_m, d_p = max(g_s - g_m, 0.0), max(g_s - g_p, 0.0)
            if d_m + d_p > 0.0:
                patches[m, P_PENETRATION] += g_s * d_p / (d_m + d_p)
                patches[p, P_PENETRATION] += g_s * d_m / (d_m + d_p)
            f_p, f_m = d_p / -g_p, d_m / -g_m
            far_p = patches[p, P_KF] + patches[p, P_REACH_RIGHT] - patches[m, P_KF]
            far_m = patches[p, P_KF] - patches[m, P_KF] + patches[m, P_REACH_LEFT]
            patches[m, P_RIGHT] = f_p * patches[m, P_REACH_RIGHT] + (1.0 - f_p) * far_p
            patches[p, P_LEFT] = f_m * patches[p, P_REACH_LEFT] + (1.0 - f_m) * far_m
    for m in range(n_found):
        patches[m, P_PENETRATION] = max(patches[m, P_PENETRATION], 0.0)
        # the fit takes at least 2 samples to each side and at most 400 (40 mm)
        patches[m, P_LEFT] = min(max(patches[m, P_LEFT], 2.0), 400.0)
        patches[m, P_RIGHT] = min(max(patches[m, P_RIGHT], 2.0), 400.0)


@njit(cache=True, _nrt=False)
def search_wheel(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, stride,
                 coarse, patches):
    """Every contact patch of one wheel on its rail: the local minima of the gap with overlap.

    The gap function over the wheel samples (``candidate_point``) is evaluated every ``stride``
    samples over the part of the wheel above the rail table (bounding), each coarse minimum is
    refined on the full grid and by a parabola through three samples. A minimum with overlap is
    a patch (tread and flange at once is normal). When the overlap of two neighbouring minima
    merges (the gap between them stays negative) they are reported as separate patches that
    share the common approach (``share_merged_overlaps``) and flagged non-Hertzian, as is a
    conformal patch (``CONFORMAL_CURVATURE``) and one whose gap is no parabola over its
    overlap (``_patch_widths``). The lateral curvature of each patch is the parabola fitted to
    its gap over the patch width (``lateral_curvature_fit``), not the overlap's.

    Parameters
    ----------
    wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy :
        As for ``candidate_point``.
    stride : int
        Coarse search step in samples.
    coarse : float64[>= n / stride + 2]
        Work array for the coarse gaps.
    patches : float64[max_patches, N_PATCH]
        Output rows (P_* columns), the deepest first when there are more minima than rows.

    Returns
    -------
    (int, float, float)
        Number of patches found, the smallest gap over the wheel (m, refined; +1.0 when no
        sample is above the rail) and the sample index where it is.
    """
    n = wheel.shape[0]
    # Bounding: only samples whose candidate point can be above the rail table.
    a4, a5 = frame[FR_A + 4], frame[FR_A + 5]
    r_mid = wheel[n // 2, W_RADIUS]
    y_lo = rail_y0 + frame[FR_RAIL_DY]
    y_hi = y_lo + (rail.shape[0] - 1) * rail_dy
    margin = 3.0e-3 / wheel_dy
    k_a = ((y_lo - frame[FR_C + 1] + a5 * r_mid) / a4 + centre_y - wheel_y0) / wheel_dy
    k_b = ((y_hi - frame[FR_C + 1] + a5 * r_mid) / a4 + centre_y - wheel_y0) / wheel_dy
    k_lo = max(0, int(min(k_a, k_b) - margin))
    k_hi = min(n - 1, int(max(k_a, k_b) + margin))
    n_coarse = 0
    if k_hi > k_lo:
        n_coarse = (k_hi - k_lo) // stride + 1
    coarse_gaps(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, k_lo, stride,
                coarse, n_coarse)
    n_found = 0
    best_gap, best_kf = 1.0, -1.0
    j_best = -1
    for j in range(n_coarse):
        if j_best < 0 or coarse[j] < coarse[j_best]:
            j_best = j
    for j in range(n_coarse):
        interior = 0 < j < n_coarse - 1
        is_min = interior and coarse[j] < coarse[j - 1] and coarse[j] <= coarse[j + 1]
        if not (j == j_best or (is_min and coarse[j] < REFINE_GAP)):
            continue
        kf, g_min = _refine_extremum(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0,
                                     rail_dy, coarse, j, n_coarse, k_lo, stride, 1.0)
        if g_min < best_gap:
            best_gap, best_kf = g_min, kf
        # a walk that left the coarse minimum's basin found a neighbour's minimum, which its
        # own coarse minimum reports
        if g_min >= 0.0 or not interior or abs(kf - (k_lo + j * stride)) > stride:
            continue
        duplicate = False
        for m in range(n_found):
            if abs(patches[m, P_KF] - kf) < 1.5:
                duplicate = True
        if duplicate:
            continue
        reach_left, saddle_left, reach_right, saddle_right = _overlap_reaches(
            wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, coarse, j,
            n_coarse, k_lo, stride, kf, g_min)
        n_found = _keep_patch(patches, n_found, kf, g_min, reach_left, reach_right,
                              saddle_left, saddle_right)
    share_merged_overlaps(patches, n_found)
    for m in range(n_found):
        kf, gap, depth = patches[m, P_KF], patches[m, P_GAP], patches[m, P_PENETRATION]
        width_left, parabolic_left, width_right, parabolic_right = _patch_widths(
            wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, kf, gap, depth,
            patches[m, P_LEFT], patches[m, P_RIGHT])
        # one paraboloid: each side parabolic, and the same curvature on both sides
        sides = (width_right / width_left) ** 2
        hertzian = 1.0
        if (patches[m, P_SADDLE_LEFT] < 0.0 or patches[m, P_SADDLE_RIGHT] < 0.0
                or not (parabolic_left and parabolic_right)
                or not 1.0 / NON_PARABOLIC <= sides <= NON_PARABOLIC):
            hertzian = 0.0
        curvature = lateral_curvature_fit(wheel, wheel_y0, wheel_dy, centre_y, frame, rail,
                                          rail_y0, rail_dy, kf, width_left, width_right)
        if curvature < CONFORMAL_CURVATURE:
            hertzian = 0.0
            curvature = max(curvature, CONFORMAL_CURVATURE)
        patches[m, P_CURVATURE_Y] = curvature
        patches[m, P_HERTZIAN] = hertzian
    return n_found, best_gap, best_kf


@njit(cache=True, _nrt=False)
def separation_across(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy,
                      kf, left, right, lateral, separation):
    """Undeformed separation of wheel and rail across a patch, for non-Hertzian contact.

    Samples the gap at ``lateral.size`` points evenly over ``left`` .. ``right`` samples
    around the minimum ``kf`` (the overlap found by ``search_wheel``) and returns them as the
    lateral distance from the minimum (m, increasing) and the separation relative to the
    smallest sampled gap (m, >= 0), the input of Kik-Piotrowski (kik_piotrowski.py), closed by
    a wall at both ends.

    Parameters
    ----------
    wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy :
        As for ``candidate_point``.
    kf, left, right : float
        Sample index of the minimum and the extent to each side, in samples.
    lateral, separation : float64[n]
        Output arrays.
    """
    out = candidate_point(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, kf)
    py0, pz0 = out[2], out[3]
    n = lateral.size
    smallest = 1.0
    for j in range(n):
        k = min(max(kf - left + (left + right) * j / (n - 1), 0.0), wheel.shape[0] - 1.0)
        p = candidate_point(wheel, wheel_y0, wheel_dy, centre_y, frame, rail, rail_y0, rail_dy, k)
        lateral[j] = _lateral_distance(p[2] - py0, p[3] - pz0, k - kf)
        separation[j] = p[0]
        smallest = min(smallest, p[0])
    for j in range(n):
        separation[j] -= smallest
        # Where the locus of candidate points folds back (an overlap of a millimetre on a
        # flange under large yaw), keep the distances in order, as Kik-Piotrowski needs.
        if j > 0 and lateral[j] <= lateral[j - 1]:
            lateral[j] = lateral[j - 1] + 1.0e-9
    # Walls at both ends: the patch ends at the overlap edge (where the separation is the full
    # approach, beyond the virtual one) or at the gap maximum between merged minima, so that
    # two patches under a common approach share the overlap instead of counting it twice.
    separation[0] = max(separation[0], 1.0)
    separation[n - 1] = max(separation[n - 1], 1.0)
