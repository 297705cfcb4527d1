"""Parametric high-speed wheelset with a hollow axle, meshed with gmsh in second-order tetrahedra.

The wheelset is a solid of revolution about the axle (the body frame's y axis, left wheel at
+y; docs/user-guide.md, Conventions). Its half cross-section in the (r, y) plane is drawn from the
dimensions below, with the wheel tread taken from the profile (S1002 by default, z = radius
increase over the nominal radius, flange at negative lateral coordinate, flexwheelset.profiles),
and revolved through 360 degrees: one axle volume and two wheel volumes sharing the wheel-seat
interface (a press fit modelled as bonded, as FE wheelset models do), and the brake-disc
volumes bonded to the axle or the webs.

Default: a 920 mm (new) high-speed wheelset, the wheel size of the CRH3 / CRH380B (Velaro)
family (the CRH380A's Shinkansen-type wheels are smaller: r0 0.43 m, docs/references.md
7), with a wheel-mounted brake disc on each face of each web as on the CRH380A (BrakeDiscs;
`fe2modal mesh --brake-discs none|axle|wheel`). No drawing of the CRH380A wheelset or of the
paper's wheelset (Sun et al. 2024: "S1002, lightweight hollow axle", no dimensions) is
published; the searches (below) found the standards and the arrangement, not the numbers.
Lengths in m; [S] = taken from a standard (docs/references.md), [A] = assumption from general
practice, not a fitted value:
- wheel: [S] nominal rolling diameter 0.920 new (EN 13262 high-speed wheels, 920 new / 830
  worn); [S] tape circles 1.500 apart and the S1002 profile (docs/references.md [EN 13715],
  [EN 13674-1]), so the flange backs are 1.360 apart (S1002 puts the flange back 70 mm inboard of the
  tape circle; the CRH380A's 1353 goes with its own LMA profile, not with S1002 at 1500);
  [S] rim width the profile width (129.6 mm of S1002; 135 mm rims carry wider profiles);
  [A] rim bore radius 0.390 (70 mm rim under the tape circle, ~35-40 mm radial wear
  allowance); [A] web straight and radial at mid-rim, tapered from 28 mm at the rim to 36 mm
  at the hub, joined to hub and rim by fillets of 40 and 25 mm radius (forged wheels blend
  the web into hub and rim with large radii); [A] hub 0.300 diameter, 0.180 long.
- axle (hollow, EN 13103/13104 design practice, Shinkansen/CRH bores for ultrasonic
  inspection): [A] bore 0.065, body 0.185, wheel seats 0.200 (10 mm longer than the hub on
  each side, 80 mm taper to the body), dust-guard seats 0.165, journals 0.130 x 0.180 with
  [A] centres 2.000 apart (bearing spacing of CRH380A/Shinkansen bogies), length 2.180.
- brake discs (BrakeDiscs): [S] arrangement: wheel-mounted discs bolted through the web
  (EN 14535-2; CRH380A / Shinkansen practice) or axle-mounted discs pressed onto the axle
  (EN 14535-1; three on CRH3/CRH380B/ICE 3 trailer axles); [A] all their dimensions. A
  wheel-mounted disc rests on its cooling fins and is held by bolts whose holes let it slide
  radially (thermal expansion, EN 14535-2); it is modelled as a steel friction plate 20 mm
  off the web, tied to the web by a narrow (6 mm) annular band at the bolt circle, a hinge
  rather than a clamp. How stiffly the discs hold the web is the least known input: bonded
  over a 30 mm band the umbrella modes rise 25 % (tests/test_eigen.py KNOWN_DEVIATIONS).
Mass and inertia (shipped mesh, steel 7850 kg/m^3): 1355 kg (the four discs 228 kg of it),
Iyy 119 kg m^2 (spin), Ixx = Izz 727 kg m^2, against the CRH380A dynamics preset's 1850 kg,
Iyy 123, Ixx = Izz 967 (docs/references.md [CRH380A]): the spin inertia agrees; the mass and
the diametral inertia of a vehicle-dynamics "wheelset" also carry the axle boxes, bearings
and (motor axles) gear, which this FE wheelset does not. With --brake-discs axle: 1506 kg,
Iyy 120, Ixx 637; none: 1127 kg. Elastic modes (CalculiX, default mesh size; Hz):
wheel-mounted 75.6 torsion, 94.8, 163.2, 268.6 umbrella, 335.4, 411.3 in-phase umbrella;
axle-mounted 87.8, 94.9, 165.4, 253.8 (3rd bending), 266.7 umbrella, 342.3 in-phase
umbrella; none 82.6, 100.1, 167.2, 265.5, 327.2, 393.0 (bending modes in pairs).

Against the paper's Table 1 (92.0, 184.9, 273.7, 324.5, 474.7 Hz) the 2nd bending pair (-11.7 %)
and the in-phase umbrella (-13.4 %) miss by more than 10 %; they stay strict xfails in
tests/test_eigen.py because no published dimension closes the gap. Two frequency ratios, which do
not depend on the overall stiffness, show how far off the paper's (unpublished) wheelset is:
- 2nd / 1st bending, paper 2.01, here 1.72 (none 1.67). Two rigid wheels (mass m, diametral
  inertia J, spacing L) on a massless axle give sqrt(3 (1 + 4 J / (m L^2))) = 1.83 with this
  wheelset's m = 480 kg (wheel and discs), J = 30 kg m^2, L = 1.49 m: the axle resists the
  wheels' antisymmetric tilt with 6 EI/L, their symmetric tilt with 2 EI/L (slope-deflection),
  and the antisymmetric tilt also swings the wheels. The axle's own mass raises the ratio, the
  webs' flexibility lowers it. Coarse-mesh sensitivity (--size 0.2 --rim-size 0.1, defaults
  1.78 there): bore 100 mm 1.76, body 200 mm 1.69, web 4 mm thicker 1.83, discs bonded over
  30 mm 1.87; the paper's 2.01 lies above the rigid-wheel value, which needs a heavy axle.
- in-phase / antiphase umbrella, paper 1.73, here 1.53 (none 1.48). Rims (modal mass m_r each)
  on webs against an axle-and-hubs mass M_a: ratio^2 = 1 + 2 m_r / M_a, so the paper's axle
  side weighs about as much as one rim's modal mass, ours 1.5 times that; a 100 mm bore gives
  1.64 (coarse, defaults 1.56 there) but lowers the 2nd bending 2 %: a lighter axle helps this
  ratio and hurts the bending one.
A web 4 mm thicker (32 mm at the rim, 40 at the hub; default mesh, embedded solver) would put
every row within 10 % (95.3, 169.7, 285.4, 356.0 = +9.7 %, 442.2 Hz), but no source gives the
web thickness of a 920 mm disc-braked wheel, so that would be fitting and is not the default.
The paper's 110,592 elements for 135,217 nodes (1.22 nodes per element) point to linear
hexahedra (large tet10 meshes have ~1.4 nodes per element, ours 1.9, tet4 ~0.2): this section
meshed in 17 mm quads (1148) and swept in 96 sectors gives 110,208 hex8 and 136,224 nodes.
Swept in 48 sectors (55k hex8, 2-3 layers through the web) and solved by CalculiX: C3D8I
(incompatible modes) 94.5, 161.3, 263.9, 330.6, 404.4 Hz, within 1.7 % of the tet10 mesh (an
independent element check); fully integrated C3D8 95.6, 166.0, 280.9, 343.1, 437.7 (+1 to +8 %:
shear locking in the web), against the paper +3.9, -10.2, +2.6, +5.7, -7.8 %: such an element
closes most of the 2nd umbrella's miss and a quarter of the 2nd bending's, the latter still
outside 10 % (96 sectors, as the paper's count suggests, nest in these 48 and can only lower
it: displacement elements with a consistent mass converge from above).

Each assumed dimension carries physical bounds (with their reason, next to the field below):
the range within which `fe2modal fit` (fe2modal/fit.py, FE model updating) may change it.
A preset made so (PRESETS, `fe2modal mesh --preset NAME`) is CALIBRATED: fitted, not predicted,
and never the default (docs/model-updating.md).

Sources consulted (for the arrangement and design practice, not for numbers): EN 14535-1 and
EN 14535-2 (brake discs pressed onto the axle; brake discs mounted onto the wheel: scope and
thermal isolation, summarised at railwaynews.net "EN 14535-2 wheel-mounted discs"); Techniques
de l'Ingenieur B5574 "Disc brakes for rail applications" (axle-clamped, hub-bolted and web-
mounted discs); A. Bracciali, "Railway wheelsets: history, research and developments", Int.
J. Railway Technology 5(1) 23-52, 2016 (wheelset architecture); P. Liu, H. Liu, Q. Wu,
"Estimation of wheelset natural vibration characteristics based on transfer matrix method",
Shock and Vibration 2021, doi:10.1155/2021/9973421 (the torsion mode depends on the axle's
torsional stiffness and the wheels' inertia: the discs lower it); S. Zhong et al., "Effect of
the first two wheelset bending modes on wheel-rail contact behavior", J. Zhejiang Univ.-Sci. A
15(12) 984-1001, 2014. A second search for free-free wheelset frequencies published together
with the wheelset's dimensions (CRH2/CRH3/CRH380A/B, Shinkansen, ICE 3, EN 13103/13104 example
axles, EN 13262 wheels, umbrella modes) found only abstracts without either, e.g. Shock and
Vibration 2021, doi:10.1155/2021/8873295 and 10.1155/2021/6793351 (wheel polygonisation with
flexible wheelsets).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, fields
from pathlib import Path

import gmsh
import meshio
import numpy as np

from flexwheelset.errors import InputError
from flexwheelset.outputs import write_text
from flexwheelset.profiles import load_profile  # the tread profile is the one thing shared with the solver


class WheelsetGeometryError(InputError):
    """Dimensions that make no wheelset: parts out of order or overlapping, or a fillet that
    does not fit between its edges (what `fe2modal fit` treats as a step to no model)."""


def _dimension(default: float, help_text: str, assumed: tuple[float, float, str] | None = None):
    """A dimension field; `assumed` = (lower, upper, reason): no source gives the value, and
    these are the physical bounds within which `fe2modal fit` may change it (fe2modal/fit.py)."""
    metadata = {"help": help_text}
    if assumed is not None:
        metadata["bounds"] = assumed
    return field(default=default, metadata=metadata)


@dataclass(frozen=True)
class WheelsetDimensions:
    """Dimensions of the parametric wheelset (m). Field names become the CLI options.

    The fields with bounds are the assumed ([A]) ones; the bounds are design-practice limits
    (not sourced numbers either) that keep the part a working wheelset of this size.
    """

    wheel_diameter: float = _dimension(0.920, "nominal rolling (tape circle) diameter")
    tape_circle_distance: float = _dimension(1.500, "distance between the tape circles")
    rim_inner_diameter: float = _dimension(
        0.780, "diameter of the rim bore (where the web starts)",
        (0.770, 0.800, "rim 60-75 mm under the tape circle: the 45 mm radial wear to 830 mm plus a "
                       "15 mm minimum rim; the 720 mm wheel-mounted disc stays inside the rim fillet"))
    web_thickness_rim: float = _dimension(
        0.028, "web thickness where it meets the rim",
        (0.020, 0.040, "forged webs: thinner ones buckle under braking heat, thicker ones exceed the "
                       "mass of a 920 mm high-speed wheel"))
    web_thickness_hub: float = _dimension(
        0.036, "web thickness where it meets the hub",
        (0.025, 0.050, "the web thickens towards the hub, which carries the press-fit and disc loads"))
    web_offset: float = _dimension(-0.005, "web centre from the tape circle, + outboard",
                                   (-0.030, 0.030, "a straight web stays under the rim"))
    hub_fillet_radius: float = _dimension(0.040, "fillet radius between web and hub",
                                          (0.020, 0.060, "large forged blend radii, inside the hub-disc gap"))
    rim_fillet_radius: float = _dimension(0.025, "fillet radius between web and rim",
                                          (0.010, 0.040, "forged blend radii, inside the rim-disc gap"))
    hub_diameter: float = _dimension(0.300, "outer diameter of the hub",
                                     (0.280, 0.320, "a hub wall of 40-60 mm round a 200 mm seat"))
    hub_length: float = _dimension(0.180, "axial length of the hub",
                                   (0.160, 0.200, "press-fit length of about the seat diameter"))
    wheel_seat_diameter: float = _dimension(0.200, "wheel seat (= hub bore) diameter",
                                            (0.190, 0.210, "seat 5-15 % above the axle body (EN 13103 practice)"))
    seat_overhang: float = _dimension(0.010, "wheel seat length beyond each hub face",
                                      (0.005, 0.020, "a few mm so the hub edge sits on the seat"))
    transition_length: float = _dimension(0.080, "taper from wheel seat to axle body",
                                          (0.050, 0.120, "gentle seat-to-body transition against fretting"))
    axle_body_diameter: float = _dimension(
        0.185, "axle body diameter between the wheels",
        (0.170, 0.195, "below the seat; 170 mm is the thinnest body for a ~17 t axle load"))
    axle_bore_diameter: float = _dimension(
        0.065, "central bore of the hollow axle",
        (0.030, 0.100, "ultrasonic-inspection bores of 30-65 mm; lightweight axles up to 100 mm "
                       "with a 30 mm wall left at the journal"))
    dust_guard_diameter: float = _dimension(0.165, "dust-guard seat diameter",
                                            (0.150, 0.180, "between the journal and the wheel seat"))
    journal_diameter: float = _dimension(0.130, "journal diameter",
                                         (0.120, 0.140, "bearing bores of high-speed axle boxes"))
    journal_length: float = _dimension(0.180, "journal length",
                                       (0.150, 0.200, "a double-row cartridge bearing"))
    journal_centre_distance: float = _dimension(
        2.000, "distance between the journal (bearing) centres",
        (1.956, 2.050, "standard-gauge outboard bearings of 1956-2050 mm spacing"))

    def check(self) -> None:
        """InputError when the dimensions cannot make a wheelset (radii out of order, overlaps)."""
        d = self
        order = [("axle_bore_diameter", d.axle_bore_diameter), ("journal_diameter", d.journal_diameter),
                 ("dust_guard_diameter", d.dust_guard_diameter), ("wheel_seat_diameter", d.wheel_seat_diameter),
                 ("hub_diameter", d.hub_diameter), ("rim_inner_diameter", d.rim_inner_diameter),
                 ("wheel_diameter", d.wheel_diameter)]
        for (name_a, a), (name_b, b) in zip(order, order[1:]):
            if not a < b:
                raise WheelsetGeometryError(f"--{name_a.replace('_', '-')} ({a}) must be smaller than "
                                 f"--{name_b.replace('_', '-')} ({b})")
        if not d.axle_bore_diameter < d.axle_body_diameter <= d.wheel_seat_diameter:
            raise WheelsetGeometryError("--axle-body-diameter must lie between the bore and the wheel seat "
                                        "diameters")
        if min(d.web_thickness_rim, d.web_thickness_hub, d.hub_length, d.journal_length) <= 0:
            raise WheelsetGeometryError("web thicknesses, hub and journal lengths must be positive")
        seat_outer = d.tape_circle_distance / 2 + d.web_offset + d.hub_length / 2 + d.seat_overhang
        if seat_outer >= d.journal_centre_distance / 2 - d.journal_length / 2:
            raise WheelsetGeometryError("the wheel seat runs into the journal: increase "
                                        "--journal-centre-distance")
        if d.tape_circle_distance / 2 + d.web_offset - d.hub_length / 2 - d.seat_overhang - d.transition_length <= 0:
            raise WheelsetGeometryError("the wheels overlap at the axle centre: check --tape-circle-distance "
                                        "and --hub-length")


BRAKE_DISC_ARRANGEMENTS = ("none", "axle", "wheel")


@dataclass(frozen=True)
class BrakeDiscs:
    """Brake discs of the wheelset, solid steel volumes bonded to the axle or to the wheel webs (m).

    arrangement  "wheel": one disc on each face of each wheel web (CRH380A / Shinkansen motor
                 and trailer bogies, EN 14535-2 wheel-mounted discs), the default;
                 "axle": discs pressed onto the axle body (CRH3 / CRH380B / ICE 3 trailer axles,
                 EN 14535-1 axle-mounted discs); "none": the bare wheelset.
    Wheel-mounted disc (assumed dimensions, no drawing published): a friction plate
    wheel_disc_inner..outer_diameter, wheel_disc_thickness thick, wheel_disc_gap off the
    thickest part of the web (the space of its cooling fins, left empty), bonded to the web by
    one annular band from the radius wheel_disc_band_diameter / 2, wheel_disc_band_width wide
    (the bolt circle; bolts in radially sliding holes hold the disc like a hinge, so a narrow
    band rather than a full face).
    Axle-mounted disc (assumed, a 640 mm disc as on UIC trailer axles): hub on the axle body
    axle_disc_hub_diameter x axle_disc_hub_length, a web axle_disc_web_thickness thick, and a
    friction ring axle_disc_inner..outer_diameter, axle_disc_thickness thick (the mass of a
    110 mm ventilated ring: two friction plates and the cooling ribs), centred at the lateral
    positions axle_disc_positions.
    """

    arrangement: str = "wheel"
    wheel_disc_outer_diameter: float = 0.720
    wheel_disc_inner_diameter: float = 0.400
    wheel_disc_thickness: float = _dimension(0.025, "friction plate thickness of a wheel-mounted disc",
                                             (0.020, 0.035, "friction plates of 20-35 mm incl. wear margin"))
    wheel_disc_gap: float = _dimension(0.020, "gap between web and wheel-mounted disc (cooling fins)",
                                       (0.015, 0.030, "cooling-fin height"))
    wheel_disc_band_diameter: float = 0.540
    wheel_disc_band_width: float = _dimension(
        0.006, "width of the band tying a wheel-mounted disc to the web",
        (0.004, 0.030, "from the bolt bushes alone (a hinge) to a clamped 30 mm ring"))
    axle_disc_outer_diameter: float = 0.640
    axle_disc_inner_diameter: float = 0.400
    axle_disc_thickness: float = 0.055
    axle_disc_hub_diameter: float = 0.260
    axle_disc_hub_length: float = 0.120
    axle_disc_web_thickness: float = 0.030
    axle_disc_positions: tuple[float, ...] = (-0.38, 0.0, 0.38)

    def check(self, d: WheelsetDimensions) -> None:
        """InputError when the discs do not fit the wheelset d (unknown arrangement, overlaps)."""
        if self.arrangement not in BRAKE_DISC_ARRANGEMENTS:
            raise InputError(f"--brake-discs must be one of {', '.join(BRAKE_DISC_ARRANGEMENTS)}, "
                             f"got {self.arrangement!r}")
        if self.arrangement == "wheel":
            band_outer = self.wheel_disc_band_diameter + 2 * self.wheel_disc_band_width
            if not (d.hub_diameter + 2 * d.hub_fillet_radius < self.wheel_disc_inner_diameter
                    < self.wheel_disc_band_diameter < band_outer < self.wheel_disc_outer_diameter
                    < d.rim_inner_diameter - 2 * d.rim_fillet_radius):
                raise WheelsetGeometryError("wheel-mounted brake discs must lie on the straight part of the web, "
                                 "between the hub and rim fillets")
        if self.arrangement == "axle":
            seat_inner = (d.tape_circle_distance / 2 + d.web_offset - d.hub_length / 2 - d.seat_overhang
                          - d.transition_length)
            reach = max(abs(y) for y in self.axle_disc_positions) + self.axle_disc_hub_length / 2
            if reach >= seat_inner:
                raise WheelsetGeometryError("axle-mounted brake discs must sit on the axle body, inboard of the "
                                 "wheel-seat transitions")
            if not (d.axle_body_diameter < self.axle_disc_hub_diameter < self.axle_disc_inner_diameter
                    < self.axle_disc_outer_diameter < d.rim_inner_diameter):
                raise WheelsetGeometryError("axle-mounted brake disc diameters out of order (axle body < hub < "
                                 "friction ring inner < outer < rim bore)")


@dataclass(frozen=True)
class Preset:
    """A named wheelset: its dimensions, brake discs and the label written into the deck's
    *HEADING (which `fe2modal convert` keeps in the body file's provenance)."""

    dimensions: WheelsetDimensions
    brake_discs: BrakeDiscs
    label: str


# Named wheelsets of `fe2modal mesh --preset`. A calibrated one (e.g. "paper-table1", fitted to
# the paper's Table 1, docs/references.md [Sun 2024]) is the result of `fe2modal fit`
# (fe2modal/fit.py, docs/model-updating.md): only assumed dimensions changed, each within its
# bounds above, and its label says CALIBRATED: its frequencies match the targets because they
# were fitted to them, they are no prediction of them.
PRESETS: dict[str, Preset] = {
    # The best minimax fit to Table 1 within the bounds (docs/model-updating.md): 19 assumed
    # dimensions, rounded to 0.1 mm; each of the 8 modes within 6.9 % of Table 1, not the 5 %
    # asked, which the bounds do not allow.
    "paper-table1": Preset(
        WheelsetDimensions(web_thickness_rim=0.0312, web_thickness_hub=0.0391, rim_inner_diameter=0.7786,
                           axle_body_diameter=0.1886, axle_bore_diameter=0.0464, hub_diameter=0.2925,
                           hub_length=0.1931, web_offset=0.0012, journal_centre_distance=2.022,
                           hub_fillet_radius=0.0374, seat_overhang=0.0125, transition_length=0.103,
                           wheel_seat_diameter=0.2066, dust_guard_diameter=0.163, journal_diameter=0.1332,
                           journal_length=0.1898),
        BrakeDiscs(wheel_disc_band_width=0.0085, wheel_disc_thickness=0.0244, wheel_disc_gap=0.019),
        "fe2modal parametric wheelset (m), assumed dimensions CALIBRATED by fe2modal fit (minimax) to "
        "Sun et al. 2024 Table 1 (not predicted): every mode within 6.9 %"),
}


def brake_disc_sections(d: WheelsetDimensions, discs: BrakeDiscs) -> list[list[tuple[float, float]]]:
    """Closed (y, r) section polygons of the brake-disc volumes (m); empty for "none".

    Wheel-mounted: per wheel face a friction plate and its mounting band, the band's inner
    edge on the (tapered, straight) web face so that the band is bonded to the web.
    Axle-mounted: per disc one polygon, hub bore on the axle body (bonded: a press fit).
    """
    sections = []
    if discs.arrangement == "wheel":
        r_hub, r_rim = d.hub_diameter / 2, d.rim_inner_diameter / 2
        r_in, r_out = discs.wheel_disc_inner_diameter / 2, discs.wheel_disc_outer_diameter / 2
        r_b0 = discs.wheel_disc_band_diameter / 2
        r_b1 = r_b0 + discs.wheel_disc_band_width

        def half_web(r):  # web half-thickness at radius r (linear taper, wheel_outline)
            return (d.web_thickness_hub + (d.web_thickness_rim - d.web_thickness_hub)
                    * (r - r_hub) / (r_rim - r_hub)) / 2

        for side in (+1, -1):
            y_web = side * (d.tape_circle_distance / 2 + d.web_offset)
            for face in (+1, -1):  # outboard and inboard face of the web
                s = side * face
                y_plate = y_web + s * (d.web_thickness_hub / 2 + discs.wheel_disc_gap)
                y_back = y_plate + s * discs.wheel_disc_thickness
                sections.append([(y_plate, r_in), (y_back, r_in), (y_back, r_out), (y_plate, r_out)])
                sections.append([(y_web + s * half_web(r_b0), r_b0), (y_plate, r_b0),
                                 (y_plate, r_b1), (y_web + s * half_web(r_b1), r_b1)])
    elif discs.arrangement == "axle":
        r_body = d.axle_body_diameter / 2
        r_hub, r_ring = discs.axle_disc_hub_diameter / 2, discs.axle_disc_inner_diameter / 2
        r_out = discs.axle_disc_outer_diameter / 2
        for y in discs.axle_disc_positions:
            hub, web, ring = (discs.axle_disc_hub_length / 2, discs.axle_disc_web_thickness / 2,
                              discs.axle_disc_thickness / 2)
            sections.append([(y - hub, r_body), (y + hub, r_body), (y + hub, r_hub), (y + web, r_hub),
                             (y + web, r_ring), (y + ring, r_ring), (y + ring, r_out), (y - ring, r_out),
                             (y - ring, r_ring), (y - web, r_ring), (y - web, r_hub), (y - hub, r_hub)])
    return sections


@dataclass
class WheelsetMesh:
    """The meshed wheelset: a meshio.Mesh (tetra10) with its named sets.

    mesh        meshio.Mesh; points (m) in the wheelset body frame, y along the axle
    node_sets   name -> 0-based point indices (TREAD_LEFT, TREAD_RIGHT, AXLE, WHEEL_LEFT, WHEEL_RIGHT,
                BRAKE_DISCS)
    cell_sets   name -> 0-based tetra10 indices (AXLE, WHEEL_LEFT, WHEEL_RIGHT, BRAKE_DISCS)
    min_jacobian  smallest Jacobian ratio (tet10_jacobian_ratio) over the elements; > 0 valid
    brake_discs   the BrakeDiscs meshed (cell set BRAKE_DISCS unless "none")
    """

    mesh: meshio.Mesh
    node_sets: dict[str, np.ndarray]
    cell_sets: dict[str, np.ndarray]
    min_jacobian: float
    brake_discs: BrakeDiscs = BrakeDiscs("none")


def axle_outline(d: WheelsetDimensions) -> list[tuple[float, float]]:
    """Outer contour of the axle, (y, r) points from the left end (+y) to the right end (-y).

    Journal, dust-guard seat, wheel seat, taper, body, then the mirror image (m).
    """
    y_end = d.journal_centre_distance / 2 + d.journal_length / 2
    y_journal_in = d.journal_centre_distance / 2 - d.journal_length / 2
    y_hub = d.tape_circle_distance / 2 + d.web_offset
    y_seat_out = y_hub + d.hub_length / 2 + d.seat_overhang
    y_seat_in = y_hub - d.hub_length / 2 - d.seat_overhang
    r_seat, r_body = d.wheel_seat_diameter / 2, d.axle_body_diameter / 2
    left = [(y_end, d.journal_diameter / 2), (y_journal_in, d.journal_diameter / 2),
            (y_journal_in, d.dust_guard_diameter / 2), (y_seat_out, d.dust_guard_diameter / 2),
            (y_seat_out, r_seat), (y_seat_in, r_seat), (y_seat_in - d.transition_length, r_body)]
    return left + [(-y, r) for y, r in reversed(left)]


def wheel_outline(d: WheelsetDimensions, tread_y: np.ndarray, tread_dr: np.ndarray, side: int):
    """Contour of one wheel section and its tread polyline, (y, r) in the body frame (m).

    d         dimensions
    tread_y   lateral profile coordinates from the tape circle, flange at negative values (m)
    tread_dr  radius increase over the nominal radius at tread_y (m)
    side      +1 left wheel (+y, flange towards -y), -1 right wheel (mirror image)
    Returns (outboard, tread, inboard, fillets): the contour from the inner hub face around
    the hub bore and up the outboard web face to the field-side rim, the tread from the field
    side to the flange back, the inboard rim bore and web face; fillets maps the web corners
    (indices into the concatenated contour) to their radii.
    """
    y_tape = side * d.tape_circle_distance / 2
    y_web = y_tape + side * d.web_offset
    r_bore, r_hub, r_rim = d.wheel_seat_diameter / 2, d.hub_diameter / 2, d.rim_inner_diameter / 2
    half_hub, t_rim, t_hub = d.hub_length / 2, d.web_thickness_rim / 2, d.web_thickness_hub / 2
    y_field, y_back = y_tape + side * tread_y.max(), y_tape + side * tread_y.min()
    # walk: inner hub face -> hub bore -> outer hub face -> web (outboard face) -> rim bore ->
    # field face -> tread (reversed to field-to-flange) -> flange back -> rim bore -> web (inboard)
    outboard = [(y_web - side * half_hub, r_hub), (y_web - side * half_hub, r_bore),
                (y_web + side * half_hub, r_bore), (y_web + side * half_hub, r_hub),
                (y_web + side * t_hub, r_hub), (y_web + side * t_rim, r_rim),
                (y_field, r_rim)]
    inboard = [(y_back, r_rim), (y_web - side * t_rim, r_rim), (y_web - side * t_hub, r_hub)]
    order = np.argsort(-tread_y)  # field side first
    r0 = d.wheel_diameter / 2
    tread = [(y_tape + side * y, r0 + dr) for y, dr in zip(tread_y[order], tread_dr[order])]
    # web-to-hub and web-to-rim fillets on both faces of the web
    first_inboard = len(outboard) + len(tread)
    fillets = {4: d.hub_fillet_radius, 5: d.rim_fillet_radius,
               first_inboard + 1: d.rim_fillet_radius, first_inboard + 2: d.hub_fillet_radius}
    return outboard, tread, inboard, {k: r for k, r in fillets.items() if r > 0}


def _add_face(outboard, tread, inboard, fillets: dict[int, float]) -> int:
    """gmsh OCC plane face (its tag) from a closed polygon whose tread run is a spline.

    outboard, tread, inboard  consecutive (y, r) vertex runs of the closed contour; the
                              tread run becomes one spline, everything else straight lines
    fillets                   vertex index (in outboard + tread + inboard) -> fillet radius (m)
    Section coordinates (y, r) go to the gmsh point (x = r, y = y, z = 0); the revolution is
    about the y axis.
    """
    occ = gmsh.model.occ
    vertices = list(outboard) + list(tread) + list(inboard)
    tags = [occ.addPoint(r, y, 0.0) for y, r in vertices]
    n_out, n_tread, n = len(outboard), len(tread), len(vertices)
    edges = [(occ.addLine(tags[i], tags[i + 1]), i + 1) for i in range(n_out)]  # (curve, end vertex)
    edges.append((occ.addSpline(tags[n_out:n_out + n_tread]), n_out + n_tread - 1))
    edges += [(occ.addLine(tags[i], tags[(i + 1) % n]), (i + 1) % n) for i in range(n_out + n_tread - 1, n)]
    loop = []
    for k, (curve, end) in enumerate(edges):
        loop.append(curve)
        if end in fillets:
            try:
                loop.append(occ.fillet2D(curve, edges[(k + 1) % len(edges)][0], fillets[end]))
            except Exception:  # gmsh raises a bare Exception ("Could not compute fillet")
                y, r = vertices[end]
                raise WheelsetGeometryError(
                    f"a fillet of radius {fillets[end] * 1000:.1f} mm does not fit the wheel section's corner at "
                    f"r = {r * 1000:.1f} mm, y = {y * 1000:.1f} mm: an edge next to it is too short (check the "
                    "fillet radii against the web, hub and rim dimensions)") from None
    return occ.addPlaneSurface([occ.addCurveLoop(loop)])


def _add_polygon(points: list[tuple[float, float]]) -> int:
    """gmsh OCC plane face (its tag) bounded by the closed polygon of (y, r) section points."""
    occ = gmsh.model.occ
    tags = [occ.addPoint(r, y, 0.0) for y, r in points]
    lines = [occ.addLine(a, b) for a, b in zip(tags, tags[1:] + tags[:1])]
    return occ.addPlaneSurface([occ.addCurveLoop(lines)])


def axle_section(d: WheelsetDimensions) -> list[tuple[float, float]]:
    """Closed (y, r) section of the hollow axle: the outer contour, then back along the bore (m)."""
    outline = axle_outline(d)
    r_bore = d.axle_bore_diameter / 2
    return outline + [(outline[-1][0], r_bore), (outline[0][0], r_bore)]


def build_wheelset(dimensions: WheelsetDimensions = WheelsetDimensions(), profile: str = "S1002",
                   size: float = 0.06, rim_size: float | None = None, tread_points: int = 60,
                   progress=print, brake_discs: BrakeDiscs = BrakeDiscs()) -> WheelsetMesh:
    """Mesh the parametric wheelset in tetra10 and return it with its named sets.

    dimensions    WheelsetDimensions (m)
    profile       wheel profile spec for flexwheelset.profiles.load_profile ("S1002", a file, ...)
    size          target element edge length in the axle and hub (m)
    rim_size      element size in the web and rim (m); default size * 0.6 (the umbrella and
                  bending modes bend the web)
    tread_points  points of the tread spline (the profile is resampled to these)
    progress      callable taking a message string
    brake_discs   BrakeDiscs: arrangement and dimensions of the brake discs (BRAKE_DISCS sets)
    """
    dimensions.check()
    brake_discs.check(dimensions)
    if not size > 0:
        raise InputError(f"--size must be positive, got {size}")
    rim_size = 0.6 * size if rim_size is None else rim_size
    wheel = load_profile(profile, "wheel")
    sample = np.linspace(wheel.y[0], wheel.y[-1], tread_points)
    tread_dr = np.interp(sample, wheel.y, wheel.z)
    start = time.perf_counter()
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("wheelset")
        occ = gmsh.model.occ
        axle = _add_polygon(axle_section(dimensions))
        parts = [_add_face(*wheel_outline(dimensions, sample, tread_dr, side)) for side in (+1, -1)]
        parts += [_add_polygon(section) for section in brake_disc_sections(dimensions, brake_discs)]
        # conforming section: the wheel-seat edge is shared by the axle and the hub faces, the
        # disc seats by the axle (or web) and the discs: bonded, as FE wheelset models do
        occ.fragment([(2, axle)], [(2, tag) for tag in parts])
        occ.synchronize()
        faces = gmsh.model.getEntities(2)
        occ.revolve(faces, 0, 0, 0, 0, 1, 0, 2 * np.pi)
        occ.synchronize()
        # a full revolution closes each solid on itself: the section faces bound nothing now
        occ.remove([(2, tag) for _, tag in faces if len(gmsh.model.getAdjacencies(2, tag)[0]) == 0],
                   recursive=True)
        occ.removeAllDuplicates()
        occ.synchronize()
        volumes = _name_volumes(dimensions)
        treads = _name_treads(dimensions)
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.option.setNumber("Mesh.MeshSizeMin", rim_size / 4)
        # follow curvature: CURVATURE_ELEMENTS per full circle of the local radius (flange tip
        # radii of 12-13 mm): without it chords cut the flange and the wheel loses ~1 % of its
        # mass at the default size
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", CURVATURE_ELEMENTS)
        _set_sizes(dimensions, volumes, rim_size, size)
        progress(f"geometry built: {len(volumes)} volumes ({time.perf_counter() - start:.1f} s); meshing ...")
        gmsh.option.setNumber("Mesh.Algorithm3D", 1)  # Delaunay
        try:
            gmsh.model.mesh.generate(3)
        except Exception as exc:  # gmsh raises a bare Exception with its last error message
            raise InputError(f"gmsh could not mesh the wheelset ({exc}); try a smaller --size") from None
        progress(f"linear mesh done ({time.perf_counter() - start:.1f} s); second order on the geometry ...")
        gmsh.option.setNumber("Mesh.HighOrderOptimize", 2)  # elastic analogy + optimisation
        gmsh.model.mesh.setOrder(2)
        result = _collect(volumes, treads)
    finally:
        gmsh.finalize()
    result.brake_discs = brake_discs
    cells = result.mesh.cells[0].data
    straightened = straighten_inverted(result.mesh.points, cells)
    result.min_jacobian = float(tet10_jacobian_ratio(result.mesh.points, cells).min())
    if not result.min_jacobian > 0:
        raise InputError(f"mesh has inverted second-order elements (Jacobian ratio "
                         f"{result.min_jacobian:.3g}); try a smaller --size")
    progress(f"mesh: {len(result.mesh.points)} nodes, {len(cells)} tetra10, {straightened} curved "
             f"elements straightened, min Jacobian ratio {result.min_jacobian:.3f} "
             f"({time.perf_counter() - start:.1f} s)")
    return result


def _bbox_y(dim: int, tag: int) -> tuple[float, float, float]:
    """(y_min, y_max, radial extent) of a gmsh entity's bounding box."""
    x0, y0, z0, x1, y1, z1 = gmsh.model.getBoundingBox(dim, tag)
    return y0, y1, max(abs(x0), abs(x1), abs(z0), abs(z1))


def _name_volumes(d: WheelsetDimensions) -> dict[str, list[int]]:
    """Physical volume groups AXLE, WHEEL_LEFT, WHEEL_RIGHT (and BRAKE_DISCS when there are
    discs), recognised by their radial extent: the axle within the wheel seat, the wheels
    reaching the tread, the discs in between."""
    groups = {"AXLE": [], "WHEEL_LEFT": [], "WHEEL_RIGHT": [], "BRAKE_DISCS": []}
    for _, tag in gmsh.model.getEntities(3):
        y0, y1, r = _bbox_y(3, tag)
        if r <= d.wheel_seat_diameter / 2 + 1e-6:
            groups["AXLE"].append(tag)
        elif r > d.rim_inner_diameter / 2 + 1e-6:
            groups["WHEEL_LEFT" if y0 + y1 > 0 else "WHEEL_RIGHT"].append(tag)
        else:
            groups["BRAKE_DISCS"].append(tag)
    if not groups["BRAKE_DISCS"]:
        del groups["BRAKE_DISCS"]
    if any(len(groups[name]) != 1 for name in ("AXLE", "WHEEL_LEFT", "WHEEL_RIGHT")):
        raise InputError(f"wheelset geometry did not come out as one axle and two wheels: {groups}")
    for name, tags in groups.items():
        gmsh.model.addPhysicalGroup(3, tags, name=name)
    return groups


def _name_treads(d: WheelsetDimensions) -> dict[str, list[int]]:
    """Tread surfaces: revolved from the tread spline, i.e. near the wheel radius and not planar."""
    groups = {"TREAD_LEFT": [], "TREAD_RIGHT": []}
    for _, tag in gmsh.model.getEntities(2):
        y0, y1, r = _bbox_y(2, tag)
        if r > (d.rim_inner_diameter + d.wheel_diameter) / 4 and y1 - y0 > 0.02:
            groups["TREAD_LEFT" if y0 + y1 > 0 else "TREAD_RIGHT"].append(tag)
    if any(not tags for tags in groups.values()):
        raise InputError(f"tread surfaces not found in the wheelset geometry: {groups}")
    for name, tags in groups.items():
        gmsh.model.addPhysicalGroup(2, tags, name=name)
    return groups


# Elements per full circle of the local curvature radius (gmsh Mesh.MeshSizeFromCurvature):
# 5 keeps the wheel volume within 0.3 % of the CAD solid at the default size.
CURVATURE_ELEMENTS = 5


def _constant_field(size_inside: float, size_outside: float, what: str, tags: list[int]) -> int:
    """gmsh Constant size field: size_inside on the entities `tags` (what = VolumesList/SurfacesList)."""
    field = gmsh.model.mesh.field
    tag = field.add("Constant")
    field.setNumber(tag, "VIn", size_inside)
    field.setNumber(tag, "VOut", size_outside)
    field.setNumbers(tag, what, tags)
    field.setNumber(tag, "IncludeBoundary", 1)
    return tag


def _set_sizes(d: WheelsetDimensions, volumes: dict[str, list[int]], rim_size: float, size: float) -> None:
    """Element sizes: rim_size in the wheel and brake-disc volumes (web and rim bend in the
    umbrella modes, the disc plates are thin), eight elements around the axle bore (coarser
    surface triangles overlap there), size elsewhere."""
    r_bore = d.axle_bore_diameter / 2
    fine = volumes["WHEEL_LEFT"] + volumes["WHEEL_RIGHT"] + volumes.get("BRAKE_DISCS", [])
    bore = [t for _, t in gmsh.model.getEntities(2) if abs(_bbox_y(2, t)[2] - r_bore) < 1e-5]
    fields = [_constant_field(rim_size, size, "VolumesList", fine),
              _constant_field(min(size, 2 * np.pi * r_bore / 8), size, "SurfacesList", bore)]
    smallest = gmsh.model.mesh.field.add("Min")
    gmsh.model.mesh.field.setNumbers(smallest, "FieldsList", fields)
    gmsh.model.mesh.field.setAsBackgroundMesh(smallest)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)


# Sample points (barycentric L1, L2, L3 of the tet; L0 = 1 - L1 - L2 - L3) where the Jacobian
# of a tetra10 is checked: the 10 nodes, the centroid and the 4-point Gauss rule (CalculiX and
# scikit-fem integrate there).
_GAUSS_A, _GAUSS_B = 0.5854101966249685, 0.1381966011250105
_SAMPLES = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1],
                     [0.5, 0, 0], [0.5, 0.5, 0], [0, 0.5, 0], [0, 0, 0.5], [0.5, 0, 0.5], [0, 0.5, 0.5],
                     [0.25, 0.25, 0.25],
                     [_GAUSS_B, _GAUSS_B, _GAUSS_B], [_GAUSS_A, _GAUSS_B, _GAUSS_B],
                     [_GAUSS_B, _GAUSS_A, _GAUSS_B], [_GAUSS_B, _GAUSS_B, _GAUSS_A]])
# tetra10 mid-edge node k (VTK/ABAQUS order) sits between these corners
TET10_EDGES = np.array([[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]])


def _tet10_shape_gradients(xi: np.ndarray) -> np.ndarray:
    """(10, 3) derivatives of the tetra10 shape functions by (xi, eta, zeta) at one point.

    Corner i: N = L_i (2 L_i - 1); mid-edge (i, j): N = 4 L_i L_j, with L0 = 1 - xi - eta - zeta.
    """
    lam = np.array([1.0 - xi.sum(), *xi])
    dlam = np.vstack([-np.ones(3), np.eye(3)])  # (4, 3)
    grads = [(4.0 * lam[i] - 1.0) * dlam[i] for i in range(4)]
    grads += [4.0 * (lam[i] * dlam[j] + lam[j] * dlam[i]) for i, j in TET10_EDGES]
    return np.array(grads)


def tet10_jacobian_ratio(points: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Per element: min over the sample points of det J / det J of the straight-sided tet.

    points  (N, 3) node coordinates
    cells   (E, 10) tetra10 connectivity (VTK order)
    1 for a straight-sided element, <= 0 where the curved element is inverted.
    """
    x = points[cells]  # (E, 10, 3)
    corners = x[:, :4]
    straight = np.linalg.det(np.stack([corners[:, k] - corners[:, 0] for k in (1, 2, 3)], axis=2))
    ratio = np.full(len(cells), np.inf)
    for xi in _SAMPLES:
        jac = np.einsum("ekc,kd->ecd", x, _tet10_shape_gradients(xi.astype(float)))
        ratio = np.minimum(ratio, np.linalg.det(jac) / straight)
    return ratio


# local corners of the four faces of a tetrahedron
TET_FACES = np.array([[0, 1, 2], [0, 1, 3], [1, 2, 3], [0, 2, 3]])


def boundary_mid_nodes(cells: np.ndarray) -> np.ndarray:
    """Mid-edge nodes of the tetra10 mesh that lie on its outer surface (faces used once)."""
    local_edge = {frozenset(map(int, e)): 4 + k for k, e in enumerate(TET10_EDGES)}
    keys = np.sort(cells[:, TET_FACES], axis=2).reshape(-1, 3)  # (4E, 3), element-major
    _, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    on_boundary = (counts[inverse.ravel()] == 1).reshape(-1, 4)
    mids = []
    for f, face in enumerate(TET_FACES):
        elements = np.flatnonzero(on_boundary[:, f])
        for a, b in ((face[0], face[1]), (face[1], face[2]), (face[0], face[2])):
            mids.append(cells[elements, local_edge[frozenset((int(a), int(b)))]])
    return np.unique(np.concatenate(mids))


def straighten_inverted(points: np.ndarray, cells: np.ndarray, threshold: float = 0.05,
                        max_passes: int = 10) -> int:
    """Move mid-edge nodes of badly curved tetra10 to their edge midpoints, in place.

    points     (N, 3), modified in place
    cells      (E, 10) tetra10 (VTK order)
    threshold  elements whose Jacobian ratio (tet10_jacobian_ratio) is below this are fixed
    Gmsh's high-order optimisation leaves a few distorted elements where a coarse mesh meets a
    tight curvature (the flange tip, the axle bore). Interior mid-edge nodes are straightened
    first, so the surface nodes stay on the geometry (the tread set lies on the profile); only
    elements still bad after that get their surface edges straightened too (their surface
    mid-nodes then sit up to the chord sagitta, ~2 mm on the flange tip, off the geometry).
    Repeats while a shared edge spoils a neighbour; returns the number of elements touched.
    """
    surface = np.zeros(len(points), dtype=bool)
    surface[boundary_mid_nodes(cells)] = True
    fixed: set[int] = set()
    for keep_surface in (True, False):
        previous = None
        for _ in range(max_passes):
            bad = np.flatnonzero(tet10_jacobian_ratio(points, cells) < threshold)
            if bad.size == 0 or (previous is not None and np.array_equal(bad, previous)):
                break  # all valid, or interior nodes alone cannot fix the rest
            previous = bad
            fixed.update(bad.tolist())
            c = cells[bad]
            for k, (i, j) in enumerate(TET10_EDGES):
                m = ~surface[c[:, 4 + k]] if keep_surface else np.ones(len(c), dtype=bool)
                points[c[m, 4 + k]] = 0.5 * (points[c[m, i]] + points[c[m, j]])
    return len(fixed)


def _collect(volumes: dict[str, list[int]], treads: dict[str, list[int]]) -> WheelsetMesh:
    """The gmsh mesh as meshio (tetra10, VTK node order) with node and element sets."""
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    index_of_tag = np.full(int(node_tags.max()) + 1, -1, dtype=np.int64)
    index_of_tag[node_tags.astype(np.int64)] = np.arange(node_tags.size)
    points = coords.reshape(-1, 3)
    # gmsh's 10-node tetrahedron numbers its last two mid-edge nodes (edges 2-3, 1-3) the other
    # way round from VTK/ABAQUS (edges 1-3, 2-3): swap them
    gmsh_to_vtk = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8]
    blocks, cell_sets, node_sets, first = [], {}, {}, 0
    for name, tags in volumes.items():
        conn = []
        for tag in tags:
            types, _, nodes = gmsh.model.mesh.getElements(3, tag)
            for etype, enodes in zip(types, nodes):
                if gmsh.model.mesh.getElementProperties(etype)[0] != "Tetrahedron 10":
                    raise InputError(f"unexpected gmsh element type {etype} in volume {name}")
                conn.append(index_of_tag[enodes.astype(np.int64)].reshape(-1, 10)[:, gmsh_to_vtk])
        conn = np.vstack(conn)
        blocks.append(conn)
        cell_sets[name] = np.arange(first, first + len(conn))
        node_sets[name] = np.unique(conn)
        first += len(conn)
    for name, tags in treads.items():
        # the nodes of the surface's (6-node) triangles, corners and mid-edge nodes alike
        nodes = [n for tag in tags for n in gmsh.model.mesh.getElements(2, tag)[2]]
        node_sets[name] = np.unique(index_of_tag[np.concatenate(nodes).astype(np.int64)])
    # keep only the points used by the elements, renumbered 0..N-1 in gmsh order
    used = np.unique(np.concatenate(blocks))
    new_index = np.full(len(points), -1, dtype=np.int64)
    new_index[used] = np.arange(used.size)
    mesh = meshio.Mesh(points[used], [("tetra10", new_index[np.vstack(blocks)])])
    node_sets = {k: new_index[v] for k, v in node_sets.items()}
    if any(np.any(v < 0) for v in node_sets.values()):
        raise InputError("a named surface of the wheelset has nodes outside the solid mesh")
    return WheelsetMesh(mesh, node_sets, cell_sets, min_jacobian=np.nan)


DECK_TITLE = "fe2modal parametric wheelset (m); sets TREAD_LEFT, TREAD_RIGHT, AXLE"


def write_inp(path: str | Path, wheelset: WheelsetMesh, title: str = DECK_TITLE) -> None:
    """Write the mesh as an ABAQUS/CalculiX deck: *NODE (ids 1..N), *ELEMENT C3D10, *NSET, *ELSET.

    path      the .inp file, written atomically
    wheelset  WheelsetMesh; node ids and element ids are the 0-based indices + 1
    title     the *HEADING line (`fe2modal convert` keeps it in the body's provenance)
    Sets: ELSET and NSET AXLE, WHEEL_LEFT, WHEEL_RIGHT (elements and their nodes), NSET
    TREAD_LEFT and TREAD_RIGHT (nodes on the tread and flange surfaces), ELSET EALL.
    """
    path = Path(path)
    mesh = wheelset.mesh
    lines = ["*HEADING", " ".join(title.split()), "*NODE, NSET=NALL"]
    lines += [f"{i + 1}, {x:.9g}, {y:.9g}, {z:.9g}" for i, (x, y, z) in enumerate(mesh.points)]
    lines.append("*ELEMENT, TYPE=C3D10, ELSET=EALL")
    cells = mesh.cells[0].data + 1
    lines += [", ".join(map(str, [e + 1, *nodes])) for e, nodes in enumerate(cells)]
    for name, ids in wheelset.cell_sets.items():
        lines += [f"*ELSET, ELSET={name}"] + _id_lines(ids + 1)
    for name, ids in wheelset.node_sets.items():
        lines += [f"*NSET, NSET={name}"] + _id_lines(ids + 1)
    write_text(path, "\n".join(lines) + "\n")


def _id_lines(ids: np.ndarray, per_line: int = 16) -> list[str]:
    """Set members, at most 16 per line (ABAQUS data-line limit)."""
    return [", ".join(map(str, ids[i:i + per_line])) for i in range(0, len(ids), per_line)]


def dimension_fields():
    """(option name, default, help) for every WheelsetDimensions field, for the CLI."""
    return [(f.name, f.default, f.metadata["help"]) for f in fields(WheelsetDimensions)]
