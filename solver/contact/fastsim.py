"""FASTSIM: Kalker's simplified theory of rolling contact on an elliptic patch (docs/theory.md).

Kalker, J.J. (1982) A fast algorithm for the simplified theory of rolling contact, Vehicle
System Dynamics 11, 1-13. The surface displacement is the traction times a flexibility,
u = L p, with one flexibility per creepage so that the linear limit reproduces Kalker's
exact linear theory (docs/references.md [Kalker 1990]):

    L1 = 8 a / (3 C11 G),  L2 = 8 a / (3 C22 G),  L3 = pi a sqrt(a/b) / (4 C23 G).

The patch |x| <= a_j = a sqrt(1 - y^2/b^2) is cut into N_STRIPS strips across y, each into
N_ELEMENTS elements along x. Material enters a strip at the leading edge x = a_j free of
traction; stepping rearwards by dx the adhesion traction grows by

    dpx = -dx (xi_x / L1 - spin y / L3),   dpy = -dx (xi_y / L2 + spin x / L3),

(rigid slip of Kalker's theory, x at the middle of the step, which integrates exactly) and is
clipped to the traction bound mu p(x, y), p the parabolic pressure of the simplified theory
p = p_max (1 - x^2/a^2 - y^2/b^2). p_max is normalised over the same grid, so that full
sliding gives exactly mu N. Forces are on the wheel with creepage = (wheel - rail velocity) /
rolling speed: Fx = -G a b C11 xi_x in the linear range.

The spin moment of the simplified theory is not Kalker's exact C33 (nor the C23 coupling of
Mz to xi_y): for pure spin it is Mz = -(8/15) a^2 b^3 spin / L3 (the strip integral of
-y px), about 16 % below Kalker's linear value at a = b, nu = 0.25. This is a property of the
theory, not of the discretisation.
"""

import numpy as np
from numba import njit

from solver.contact._scratch import scratch
from solver.contact.kalker import kalker_coefficients

N_STRIPS = 20
N_ELEMENTS = 20


@njit(cache=True)
def fastsim_flexibilities(a, b, G, nu):
    """Flexibilities (L1, L2, L3) of the simplified theory (m/Pa), docs/references.md [Kalker 1990].

    a, b: semi-axes, rolling and lateral (m); G: shear modulus (Pa); nu: Poisson's ratio.
    """
    c11, c22, c23, _ = kalker_coefficients(a, b, nu)
    return (8.0 * a / (3.0 * c11 * G), 8.0 * a / (3.0 * c22 * G),
            np.pi * a * np.sqrt(a / b) / (4.0 * c23 * G))


# fastmath: the element loop fuses multiply-adds and runs over the strips in SIMD lanes
@njit(cache=True, fastmath=True)
def fastsim(xi_x, xi_y, spin, a, b, normal_force, mu, G, nu):
    """Creep forces on the wheel by FASTSIM (Kalker 1982), see the module docstring.

    xi_x, xi_y: longitudinal and lateral creepage (-); spin: spin creepage (1/m);
    a, b: semi-axes, rolling and lateral (m); normal_force: N (N); mu: friction coefficient
    (-); G: shear modulus (Pa); nu: Poisson's ratio. No contact (a, b or N not positive)
    gives zeros. Returns (Fx, Fy, Mz) in N, N, N m; Mz about the contact normal.
    """
    if not (a > 0.0 and b > 0.0 and normal_force > 0.0):
        return 0.0, 0.0, 0.0
    L1, L2, L3 = fastsim_flexibilities(a, b, G, nu)
    inv_l1 = 1.0 / L1
    inv_l2 = 1.0 / L2
    inv_l3 = 1.0 / L3
    dy = 2.0 * b / N_STRIPS
    n = N_ELEMENTS
    # Per strip j at y_j: c_j = 1 - y_j^2/b^2, half length a_j = a sqrt(c_j), element length,
    # the rigid slip along x per unit step (constant along the strip), and the marching state.
    y = scratch(N_STRIPS)
    c = scratch(N_STRIPS)
    half_length = scratch(N_STRIPS)
    dx = scratch(N_STRIPS)
    slip_x = scratch(N_STRIPS)
    x_previous = scratch(N_STRIPS)
    px = scratch(N_STRIPS)
    py = scratch(N_STRIPS)
    fx = scratch(N_STRIPS)
    fy = scratch(N_STRIPS)
    mz = scratch(N_STRIPS)
    # Midpoint sum of the parabolic pressure on this grid: per strip
    # (4/3) a_j c_j (1 + 1/(2 n^2)) with c_j = 1 - y_j^2/b^2, so that sum(p dA) = N exactly.
    pressure_sum = 0.0
    for j in range(N_STRIPS):
        y[j] = -b + (j + 0.5) * dy
        c[j] = 1.0 - (y[j] / b) ** 2
        half_length[j] = a * np.sqrt(c[j])
        dx[j] = 2.0 * half_length[j] / n
        slip_x[j] = xi_x * inv_l1 - spin * y[j] * inv_l3
        x_previous[j] = half_length[j]  # the leading edge, free of traction
        px[j] = py[j] = fx[j] = fy[j] = mz[j] = 0.0
        pressure_sum += 4.0 / 3.0 * half_length[j] * c[j] * (1.0 + 0.5 / (n * n)) * dy
    bound_scale = mu * normal_force / pressure_sum  # mu p_max
    slip_y = xi_y * inv_l2
    half_spin = 0.5 * spin * inv_l3
    inv_a2 = 1.0 / (a * a)
    # March every strip from its leading edge rearwards, all strips at once: each strip is a
    # serial recurrence (the traction of an element is that of the one before plus the slip),
    # the strips are independent, so the inner loop over them runs in SIMD lanes.
    for k in range(n):
        for j in range(N_STRIPS):
            # Tractions live at the element centres (midpoint rule, exact for the linear
            # adhesion traction); the step from the previous centre integrates the rigid slip.
            x = half_length[j] - (k + 0.5) * dx[j]
            step = x_previous[j] - x
            p_x = px[j] - step * slip_x[j]
            p_y = py[j] - (step * slip_y + half_spin * (x_previous[j] * x_previous[j] - x * x))
            x_previous[j] = x
            bound = bound_scale * (c[j] - x * x * inv_a2)
            # slip: the traction is clipped to the bound (a select, not a branch, so that
            # the lanes stay in step)
            magnitude = np.sqrt(max(p_x * p_x + p_y * p_y, 1e-300))
            scale = min(1.0, bound / magnitude)
            p_x *= scale
            p_y *= scale
            px[j] = p_x
            py[j] = p_y
            fx[j] += p_x
            fy[j] += p_y
            mz[j] += x * p_y - y[j] * p_x
    force_x = force_y = moment_z = 0.0
    for j in range(N_STRIPS):
        element_area = dx[j] * dy
        force_x += fx[j] * element_area
        force_y += fy[j] * element_area
        moment_z += mz[j] * element_area
    return force_x, force_y, moment_z
