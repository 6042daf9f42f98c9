#!/usr/bin/env python3
"""Generates the target meshes Sortie ships (shared/geometry/meshes/*.obj).

Each mesh is a union of closed, outward-oriented triangle meshes ("components") built
from three primitives: subdivided boxes, prisms (a convex polygon extruded along an
axis) and lofts (a sequence of convex cross-sections along an axis, closed by a cap or
an apex). Components may overlap; each is watertight on its own, so every edge of the
written mesh is shared by exactly two triangles, once in each direction.

Frames: metres, body axes x forward, y right, z down. Ground vehicles have their origin
on the ground at the vehicle's centre (z <= 0 is the vehicle); the banner and the drone
have it at the centre of their bounding box; the F-16 at its centre of gravity.

The aircraft also have display meshes (f16_display.obj, c172_display.obj) for the
stations: the same shapes with the moving surfaces as separate OBJ groups (`g NAME`),
each with a hinge in a sidecar table (NAME_display.hinges; README.md gives the format):
a pivot, an axis and the effectors whose sum turns the part about it.

Run from anywhere; rewrites the .obj files next to this script (or into the folder
given as the only argument). The output is deterministic: running it twice gives
byte-identical files, so a diff shows exactly what a change to this script did.
"""

import math
import os
import sys


class Component:
    """One closed triangle mesh. Vertices are welded by position, so faces generated
    separately (the six grids of a box) share the vertices along their common edges."""

    def __init__(self):
        self.vertices = []
        self.triangles = []
        self._index = {}

    def vertex(self, p):
        key = tuple(round(c, 6) + 0.0 for c in p)  # + 0.0 turns -0.0 into 0.0
        if key not in self._index:
            self._index[key] = len(self.vertices)
            self.vertices.append(key)
        return self._index[key]

    def triangle(self, a, b, c):
        ia, ib, ic = self.vertex(a), self.vertex(b), self.vertex(c)
        assert len({ia, ib, ic}) == 3, f"degenerate triangle {a} {b} {c}"
        self.triangles.append((ia, ib, ic))

    def quad(self, a, b, c, d):
        self.triangle(a, b, c)
        self.triangle(a, c, d)

    def signed_volume(self):
        v = self.vertices
        total = 0.0
        for a, b, c in self.triangles:
            (ax, ay, az), (bx, by, bz), (cx, cy, cz) = v[a], v[b], v[c]
            total += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)
        return total / 6.0

    def finish(self):
        """Orients the component outward and checks that it is closed."""
        if self.signed_volume() < 0:
            self.triangles = [(a, c, b) for a, b, c in self.triangles]
        directed = {}
        for a, b, c in self.triangles:
            for edge in ((a, b), (b, c), (c, a)):
                directed[edge] = directed.get(edge, 0) + 1
        for (a, b), n in directed.items():
            assert n == 1 and directed.get((b, a)) == 1, "component is not closed and oriented"
        return self


def axes_of(k):
    """The two in-plane axes (i, j) of axis k with e_i x e_j = e_k."""
    return (k + 1) % 3, (k + 2) % 3


def point(k, s, u, v):
    """The point at coordinate s along axis k and (u, v) along its in-plane axes."""
    i, j = axes_of(k)
    p = [0.0, 0.0, 0.0]
    p[k], p[i], p[j] = s, u, v
    return tuple(p)


def box(lo, hi, cell):
    """An axis-aligned box from corner lo to corner hi, each face a grid of cells no
    larger than `cell` metres."""
    m = Component()
    n = [max(1, math.ceil((hi[a] - lo[a]) / cell - 1e-9)) for a in range(3)]

    def coord(a, step):
        return lo[a] + (hi[a] - lo[a]) * step / n[a]

    for k in range(3):
        i, j = axes_of(k)
        for s in (lo[k], hi[k]):
            for p in range(n[i]):
                for q in range(n[j]):
                    corners = [point(k, s, coord(i, p + dp), coord(j, q + dq))
                               for dp, dq in ((0, 0), (1, 0), (1, 1), (0, 1))]
                    if s == lo[k]:
                        corners.reverse()
                    m.quad(*corners)
    return m.finish()


def polygon_area(points):
    return 0.5 * sum(u0 * v1 - u1 * v0
                     for (u0, v0), (u1, v1) in zip(points, points[1:] + points[:1]))


def loft(k, sections, cap_start=True, cap_end=True):
    """A closed solid along axis k through `sections`, each (s, [(u, v), ...]): the
    position along k and a convex polygon in the in-plane axes, all with the same
    number of points. A section with one point is an apex (first or last only); the
    other ends are closed by a fan from the polygon's centroid."""
    m = Component()
    rings = []
    for s, polygon in sections:
        if len(polygon) > 1 and polygon_area(polygon) < 0:
            polygon = list(reversed(polygon))
        rings.append([point(k, s, u, v) for u, v in polygon])
    for lower, upper in zip(rings, rings[1:]):
        if len(lower) == 1:
            for b in range(len(upper)):
                m.triangle(lower[0], upper[(b + 1) % len(upper)], upper[b])
        elif len(upper) == 1:
            for a in range(len(lower)):
                m.triangle(lower[a], lower[(a + 1) % len(lower)], upper[0])
        else:
            assert len(lower) == len(upper)
            count = len(lower)
            for a in range(count):
                b = (a + 1) % count
                m.quad(lower[a], lower[b], upper[b], upper[a])

    def centroid(ring):
        return tuple(sum(p[c] for p in ring) / len(ring) for c in range(3))

    for ring, first in ((rings[0], True), (rings[-1], False)):
        if len(ring) == 1:
            continue
        centre = centroid(ring)
        for a in range(len(ring)):
            b = (a + 1) % len(ring)
            if first:
                m.triangle(centre, ring[b], ring[a])
            else:
                m.triangle(centre, ring[a], ring[b])
    return m.finish()


def ellipse(cu, cv, ru, rv, segments):
    return [(cu + ru * math.cos(2 * math.pi * n / segments),
             cv + rv * math.sin(2 * math.pi * n / segments)) for n in range(segments)]


def prism(k, lo, hi, polygon):
    """A convex polygon (in the in-plane axes of k) extruded from lo to hi along k."""
    return loft(k, [(lo, polygon), (hi, polygon)])


def cylinder(k, centre_u, centre_v, radius, lo, hi, segments):
    return prism(k, lo, hi, ellipse(centre_u, centre_v, radius, radius, segments))


def body_of_revolution(k, cu, cv, stations, segments):
    """A loft along k of ellipses: stations are (s, ru, rv[, dcu, dcv]); a zero radius
    is an apex. (cu, cv) is the centre in the in-plane axes, shifted by dcu, dcv."""
    sections = []
    for station in stations:
        s, ru, rv = station[:3]
        du, dv = station[3:5] if len(station) > 3 else (0.0, 0.0)
        if ru == 0:
            sections.append((s, [(cu + du, cv + dv)]))
        else:
            sections.append((s, ellipse(cu + du, cv + dv, ru, rv, segments)))
    return loft(k, sections)


# Axis numbers and the in-plane axes they imply: x (0): (y, z); y (1): (z, x); z (2): (x, y).
X, Y, Z = 0, 1, 2


def truck():
    """A 7.0 x 2.5 x 3.0 m cargo truck: cab, box body, chassis and six wheels."""
    parts = [
        box((-3.4, -0.5, -1.1), (3.3, 0.5, -0.7), 0.5),          # chassis frame
        box((-3.5, -1.25, -3.0), (1.8, 1.25, -1.15), 0.5),       # cargo body
        # Cab: profile in (z, x), extruded across the width.
        prism(Y, -1.2, 1.2, [(-1.0, 1.9), (-1.0, 3.5), (-1.8, 3.5), (-2.8, 3.1), (-2.8, 1.9)]),
    ]
    for x in (2.6, -1.4, -2.6):
        for y_lo, y_hi in ((0.85, 1.2), (-1.2, -0.85)):
            # Wheel axis along y; in-plane axes of y are (z, x).
            parts.append(cylinder(Y, -0.5, x, 0.5, y_lo, y_hi, 24))
    return parts


def tank():
    """A T-72-like tank: hull 6.9 x 3.6 m, 2.2 m to the turret roof, gun forward
    (9.53 m overall with the gun)."""
    parts = []
    for y_lo, y_hi in ((1.2, 1.8), (-1.8, -1.2)):
        # Track run: profile in (z, x).
        parts.append(prism(Y, y_lo, y_hi, [(0.0, -3.0), (0.0, 3.0), (-0.75, 3.45),
                                           (-1.0, 3.3), (-1.0, -3.35), (-0.75, -3.45)]))
    parts.append(box((-3.3, -1.25, -1.0), (3.2, 1.25, -0.45), 0.4))  # lower hull
    # Upper hull with the sloped glacis, across the full width.
    parts.append(prism(Y, -1.8, 1.8, [(-0.95, -3.45), (-0.95, 3.45), (-1.45, 2.2), (-1.45, -3.4)]))
    # Turret: elliptical sections shrinking towards the roof (z decreasing is up).
    parts.append(body_of_revolution(Z, -0.3, 0.0, [(-1.40, 1.25, 1.15), (-1.90, 1.15, 1.05),
                                                   (-2.10, 0.95, 0.85), (-2.20, 0.70, 0.60)], 32))
    parts.append(box((0.6, -0.35, -2.0), (1.1, 0.35, -1.5), 0.25))  # gun mantlet
    # Gun: in-plane axes of x are (y, z); fume extractor midway.
    parts.append(body_of_revolution(X, 0.0, -1.75, [(0.7, 0.11, 0.11), (3.2, 0.09, 0.09),
                                                    (3.2, 0.13, 0.13), (4.0, 0.13, 0.13),
                                                    (4.0, 0.09, 0.09), (6.08, 0.08, 0.08)], 24))
    return parts


def container():
    """An ISO 20-ft container, 6.06 x 2.44 x 2.59 m."""
    return [box((-3.03, -1.22, -2.59), (3.03, 1.22, 0.0), 0.4)]


def banner():
    """A towed aerial banner, 9 x 2 m, as a closed box 0.05 m thick: length along x,
    height along z, thickness along y."""
    return [box((-4.5, -0.025, -1.0), (4.5, 0.025, 1.0), 0.25)]


def drone():
    """A target drone like a BQM-167: 6.0 m long, 3.4 m span, dorsal engine. The
    fuselage and nacelle are finer (64 and 48 sides) than the other meshes' round parts
    so that this small mesh still has over 1,000 triangles, like the others."""
    parts = [
        # Fuselage along x: (s, r_y, r_z).
        body_of_revolution(X, 0.0, 0.0, [(3.0, 0, 0), (2.6, 0.15, 0.15), (2.0, 0.27, 0.27),
                                         (1.0, 0.32, 0.32), (-1.5, 0.32, 0.32),
                                         (-2.6, 0.22, 0.22), (-3.0, 0.15, 0.15)], 64),
        # Dorsal engine nacelle.
        body_of_revolution(X, 0.0, -0.45, [(-0.2, 0.17, 0.17), (-0.4, 0.2, 0.2),
                                           (-2.2, 0.2, 0.2), (-2.4, 0.16, 0.16)], 48),
        # Wing planform in (x, y), through the fuselage, 0.08 m thick.
        prism(Z, 0.06, 0.14, [(0.7, 0.0), (0.25, 1.7), (-0.3, 1.7), (-0.5, 0.0),
                              (-0.3, -1.7), (0.25, -1.7)]),
        # Horizontal tail.
        prism(Z, -0.03, 0.03, [(-2.2, 0.0), (-2.6, 0.8), (-2.9, 0.8), (-3.0, 0.0),
                               (-2.9, -0.8), (-2.6, -0.8)]),
        # Vertical fin: profile in (z, x).
        prism(Y, -0.03, 0.03, [(-0.15, -2.0), (-0.9, -2.75), (-0.9, -3.0), (-0.15, -3.0)]),
    ]
    return parts


def f16():
    """The F-16's collision mesh: 15.0 m long, 9.45 m span over the wing-tip launchers,
    4.9 m high from the top of the fin to the wheels (gear down), origin at the c.g.,
    40 % of the length aft of the nose."""
    parts = [
        # Fuselage: (x, half-width, half-height, 0, centre z).
        body_of_revolution(X, 0.0, 0.0, [(6.0, 0, 0, 0.0, 0.0), (5.3, 0.22, 0.22, 0.0, -0.05),
                                         (4.3, 0.42, 0.42, 0.0, -0.1), (3.2, 0.55, 0.55, 0.0, -0.05),
                                         (1.5, 0.65, 0.62), (-2.0, 0.68, 0.62), (-5.5, 0.62, 0.6),
                                         (-7.5, 0.55, 0.55), (-8.6, 0.5, 0.5), (-9.0, 0.45, 0.45)], 32),
        # Canopy.
        body_of_revolution(X, 0.0, -0.45, [(4.2, 0, 0), (3.6, 0.3, 0.3), (2.4, 0.38, 0.4),
                                           (1.2, 0.3, 0.3), (0.4, 0, 0)], 24),
        # Inlet under the forward fuselage.
        body_of_revolution(X, 0.0, 0.0, [(2.3, 0.48, 0.36, 0.0, 0.62), (0.5, 0.48, 0.36, 0.0, 0.55),
                                         (-1.5, 0.40, 0.25, 0.0, 0.35)], 32),
        # Wing (40 deg leading-edge sweep), through the fuselage, planform in (x, y).
        prism(Z, -0.03, 0.13, [(1.4, 0.0), (-2.38, 4.5), (-3.45, 4.5), (-3.6, 0.0),
                               (-3.45, -4.5), (-2.38, -4.5)]),
        # Leading-edge extensions.
        prism(Z, -0.03, 0.09, [(3.6, 0.0), (0.3, 1.3), (-0.8, 0.0), (0.3, -1.3)]),
        # Horizontal stabilators, 5.58 m span.
        prism(Z, -0.04, 0.06, [(-6.3, 0.0), (-8.3, 2.79), (-8.95, 2.79), (-9.0, 0.0),
                               (-8.95, -2.79), (-8.3, -2.79)]),
        # Vertical fin: profile in (z, x), up to z = -2.9.
        prism(Y, -0.06, 0.06, [(-0.45, -5.0), (-2.9, -7.3), (-2.9, -8.3), (-0.45, -8.6)]),
    ]
    for sign in (1.0, -1.0):
        # Ventral fins: profile in (z, x).
        y_lo, y_hi = sorted((sign * 0.55, sign * 0.6))
        parts.append(prism(Y, y_lo, y_hi, [(0.45, -6.0), (1.0, -6.9), (1.0, -7.4), (0.45, -7.4)]))
        # Wing-tip launcher rails, to y = +-4.725.
        parts.append(body_of_revolution(X, sign * 4.6, 0.05, [(-0.9, 0, 0), (-1.3, 0.125, 0.125),
                                                              (-3.6, 0.125, 0.125),
                                                              (-3.8, 0.08, 0.08)], 16))
        # Main gear: strut and wheel (axis along y, in-plane axes (z, x)); wheels touch
        # z = +2.0.
        y_lo, y_hi = sorted((sign * 0.9, sign * 1.0))
        parts.append(box((-1.1, y_lo, 0.3), (-0.95, y_hi, 1.65), 0.5))
        y_lo, y_hi = sorted((sign * 1.0, sign * 1.2))
        parts.append(cylinder(Y, 1.65, -1.02, 0.35, y_lo, y_hi, 24))
    # Nose gear.
    parts.append(box((2.7, -0.05, 0.9), (2.85, 0.05, 1.72), 0.5))
    parts.append(cylinder(Y, 1.72, 2.78, 0.28, -0.08, 0.08, 24))
    return parts


def c172():
    """The Cessna 172's collision mesh: 8.3 m long from the spinner to the tail, 11.0 m
    span, high wing; origin at the c.g. (the JSBSim c172p's, 2.0 m aft of the spinner
    and 0.58 m under the wing's mean line), body axes x forward, z down. Gear legs and
    wheels as the data's contact points place them: mains 0.44 m aft and 1.09 m out,
    nose 1.21 m ahead, tyres touching at z = +1.32 (mains) and +1.42 (nose)."""
    parts = [
        # Fuselage: (x, half-width, half-height[, 0, centre z]).
        body_of_revolution(X, 0.0, 0.0, [(2.05, 0, 0, 0.0, 0.05), (1.9, 0.18, 0.18, 0.0, 0.05),
                                         (1.6, 0.45, 0.42, 0.0, 0.05), (0.9, 0.55, 0.62),
                                         (-0.9, 0.55, 0.62), (-2.2, 0.4, 0.45, 0.0, -0.1),
                                         (-4.5, 0.22, 0.25, 0.0, -0.2), (-6.2, 0.1, 0.12, 0.0, -0.25)], 40),
        # High wing (constant chord, 1.49 m), through the cabin roof.
        prism(Z, -0.66, -0.52, [(0.55, 0.0), (0.55, 5.5), (-0.94, 5.5), (-0.94, 0.0),
                                (-0.94, -5.5), (0.55, -5.5)]),
        # Horizontal tail, 3.45 m span.
        prism(Z, -0.3, -0.22, [(-5.2, 0.0), (-5.45, 1.72), (-6.05, 1.72), (-6.2, 0.0),
                               (-6.05, -1.72), (-5.45, -1.72)]),
        # Vertical fin: profile in (z, x), up to z = -1.6.
        prism(Y, -0.05, 0.05, [(-0.3, -4.4), (-1.6, -5.6), (-1.6, -6.1), (-0.3, -6.2)]),
    ]
    for sign in (1.0, -1.0):
        # Main gear: a spring-steel leg and the wheel (axis along y, in-plane (z, x)).
        y_lo, y_hi = sorted((sign * 0.45, sign * 1.0))
        parts.append(box((-0.5, y_lo, 0.55), (-0.38, y_hi, 1.1), 0.5))
        y_lo, y_hi = sorted((sign * 1.0, sign * 1.18))
        parts.append(cylinder(Y, 1.07, -0.44, 0.25, y_lo, y_hi, 20))
        # Wing struts, from the fuselage's lower side to the wing, 2.4 m out.
        y_lo, y_hi = sorted((sign * 0.5, sign * 2.4))
        parts.append(box((-0.1, y_lo, -0.52), (0.05, y_hi, 0.3), 0.5))
    # Nose gear.
    parts.append(box((1.15, -0.04, 0.5), (1.27, 0.04, 1.25), 0.5))
    parts.append(cylinder(Y, 1.22, 1.21, 0.2, -0.07, 0.07, 20))
    return parts


def hinge_axis(a, b):
    """The unit vector from point a to point b."""
    d = [b[i] - a[i] for i in range(3)]
    n = math.sqrt(sum(c * c for c in d))
    return tuple(c / n for c in d)


def mirror_y(polygon):
    """A planform polygon (x, y) mirrored to the other side."""
    return [(x, -y) for x, y in polygon]


def f16_display():
    """The F-16 for the stations: the collision mesh's body (its stabilator pair taken
    out), the stabilators as two all-moving halves, the flaperons and the rudder. Each
    moving part sits inside the fixed surface it belongs to (a little thinner) at zero
    deflection, so the shape at rest is the collision mesh's."""
    parts = f16()
    parts.pop(5)  # the stabilator pair, through the fuselage: replaced by the halves
    groups = [("body", parts)]
    # Stabilators from inside the fuselage (y = 0.5), pivoting at 7.6 m aft, about +y
    # (a positive angle is trailing edge down). Roll: 0.25 of the aileron, differential
    # (the flight control's ~5 degrees of tail at the aileron's 21.5).
    right_stab = [(-6.658, 0.5), (-8.3, 2.79), (-8.95, 2.79), (-8.991, 0.5)]
    # Flaperons: the inboard trailing edge, y 0.7..3.0, 0.6 m of chord.
    right_flaperon = [(-2.977, 0.7), (-2.9, 3.0), (-3.5, 3.0), (-3.577, 0.7)]
    hinges = []
    for side, sign, roll in (("right", 1.0, 1.0), ("left", -1.0, -1.0)):
        polygon = right_stab if sign > 0 else mirror_y(right_stab)
        groups.append((f"stabilator_{side}", [prism(Z, -0.035, 0.055, polygon)]))
        hinges.append((f"stabilator_{side}", (-7.6, sign * 0.5, 0.01), (0.0, 1.0, 0.0),
                       [("elevator_rad", 1.0), ("aileron_rad", 0.25 * roll)]))
        polygon = right_flaperon if sign > 0 else mirror_y(right_flaperon)
        groups.append((f"flaperon_{side}", [prism(Z, -0.02, 0.12, polygon)]))
        a, b = (-2.977, 0.7 * sign, 0.05), (-2.9, 3.0 * sign, 0.05)
        axis = hinge_axis(a, b) if sign > 0 else hinge_axis(b, a)  # towards +y either side
        # A positive aileron rolls left wing down: the right flaperon's trailing edge down.
        hinges.append((f"flaperon_{side}", a, axis, [("aileron_rad", roll)]))
    # Rudder: the fin's trailing edge from z = -0.9 to -2.5, 0.6 m of chord, hinged on
    # the line of its leading edge, axis pointing down (a positive angle is trailing edge
    # left).
    groups.append(("rudder", [prism(Y, -0.05, 0.05, [(-0.9, -7.945), (-2.5, -7.749),
                                                      (-2.5, -8.349), (-0.9, -8.545)])]))
    hinges.append(("rudder", (-7.945, 0.0, -0.9), hinge_axis((-7.749, 0.0, -2.5), (-7.945, 0.0, -0.9)),
                   [("rudder_rad", 1.0)]))
    return groups, hinges


def c172_display():
    """The Cessna 172 for the stations: the collision mesh's body, the elevator, the
    rudder, the ailerons and the flaps, each inside its fixed surface at rest."""
    groups = [("body", c172())]
    hinges = []
    # Elevator: the horizontal tail's aft 0.3-0.45 m, hinged at 5.75 m aft, about +y.
    groups.append(("elevator", [prism(Z, -0.29, -0.23, [(-5.75, -1.6), (-5.75, 1.6), (-6.06, 1.6),
                                                         (-6.2, 0.0), (-6.06, -1.6)])]))
    hinges.append(("elevator", (-5.75, 0.0, -0.26), (0.0, 1.0, 0.0), [("elevator_rad", 1.0)]))
    # Rudder: the fin aft of 5.75 m, a vertical hinge (axis down: trailing edge left).
    groups.append(("rudder", [prism(Y, -0.04, 0.04, [(-0.32, -5.75), (-1.58, -5.75), (-1.58, -6.098),
                                                      (-0.32, -6.198)])]))
    hinges.append(("rudder", (-5.75, 0.0, -0.32), (0.0, 0.0, 1.0), [("rudder_rad", 1.0)]))
    # Ailerons outboard (y 3.0..5.3) and flaps inboard (0.6..3.0): the wing's aft 0.34 m.
    # aileron_rad is the left one's (trailing edge down); the right one mirrors it. The
    # flaps' ratio is of their 30 degrees.
    for side, sign in (("left", -1.0), ("right", 1.0)):
        for name, y0, y1, effector, gain in (("aileron", 3.0, 5.3, "aileron_rad", -sign),
                                             ("flap", 0.6, 3.0, "flaps_ratio", math.radians(30.0))):
            polygon = [(-0.59, y0), (-0.59, y1), (-0.93, y1), (-0.93, y0)]
            if sign < 0:
                polygon = mirror_y(polygon)
            groups.append((f"{name}_{side}", [prism(Z, -0.65, -0.53, polygon)]))
            hinges.append((f"{name}_{side}", (-0.59, sign * y0, -0.59), (0.0, 1.0, 0.0),
                           [(effector, gain)]))
    return groups, hinges


def write_display(out_dir, name, description, groups, hinges):
    """The display mesh (one OBJ group per part, the body first) and its hinge table."""
    lines = [f"# {name}_display: {description}.",
             "# Authored for Sortie, generated by shared/geometry/meshes/generate.py; do not edit.",
             "# Metres; body axes x forward, y right, z down. Groups: the body, then each moving",
             f"# part (its hinge in {name}_display.hinges).",
             f"o {name}_display"]
    offset = 0
    triangles = 0
    for group, parts in groups:
        lines.append(f"g {group}")
        for part in parts:
            for v in part.vertices:
                lines.append("v " + " ".join(format_number(c) for c in v))
            for a, b, c in part.triangles:
                lines.append(f"f {a + 1 + offset} {b + 1 + offset} {c + 1 + offset}")
            offset += len(part.vertices)
            triangles += len(part.triangles)
    with open(os.path.join(out_dir, f"{name}_display.obj"), "w", encoding="ascii", newline="\n") as out:
        out.write("\n".join(lines) + "\n")
    table = [f"# {name}_display's moving parts: generated by shared/geometry/meshes/generate.py; do not edit.",
             "# part pivot_x pivot_y pivot_z axis_x axis_y axis_z effector*gain ...",
             "# The part turns about the axis through the pivot (body axes, m) by the sum of",
             "# gain x effector (rad), right-handed: a positive angle about +y is trailing edge down."]
    for group, pivot, axis, terms in hinges:
        table.append(" ".join([group] + [format_number(c) for c in pivot] +
                              [format_number(c) for c in axis] +
                              [f"{effector}*{format_number(gain)}" for effector, gain in terms]))
    with open(os.path.join(out_dir, f"{name}_display.hinges"), "w", encoding="ascii", newline="\n") as out:
        out.write("\n".join(table) + "\n")
    return offset, triangles


DISPLAY_MESHES = {
    "f16": (f16_display, "the F-16 as stations draw it: the body, stabilators, flaperons and rudder"),
    "c172": (c172_display, "the Cessna 172 as stations draw it: the body, elevator, rudder, ailerons "
                           "and flaps"),
}


def recentre(parts):
    """Translates the components so that the bounding box's centre is the origin."""
    lo = [min(v[a] for p in parts for v in p.vertices) for a in range(3)]
    hi = [max(v[a] for p in parts for v in p.vertices) for a in range(3)]
    shift = [-(lo[a] + hi[a]) / 2 for a in range(3)]
    for p in parts:
        p.vertices = [tuple(round(v[a] + shift[a], 6) + 0.0 for a in range(3)) for v in p.vertices]
    return parts


MESHES = {
    "truck": (truck, "cargo truck, 7.0 x 2.5 x 3.0 m; origin on the ground at the centre"),
    "tank": (tank, "T-72-like tank, hull 6.9 x 3.6 x 2.2 m, gun forward; origin on the ground "
                   "at the hull's centre"),
    "container": (container, "ISO 20-ft shipping container, 6.06 x 2.44 x 2.59 m; origin on "
                             "the ground at the centre"),
    "banner": (lambda: recentre(banner()), "towed aerial banner, 9 x 2 m, 0.05 m thick; origin "
                                           "at the centre"),
    "drone": (lambda: recentre(drone()), "target drone like a BQM-167, 6.0 m long, 3.4 m span; "
                                         "origin at the centre of its bounding box"),
    "f16": (f16, "F-16 collision mesh, 15.0 m long, 9.45 m span, 4.9 m high (gear down); "
                 "origin at the c.g., 40 % of the length aft of the nose"),
    "c172": (c172, "Cessna 172 collision mesh, 8.3 m long, 11.0 m span, high wing, fixed gear; "
                   "origin at the c.g. of the c172p data"),
}


def format_number(c):
    text = f"{c:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("", "-0") else text


def write_obj(path, name, description, parts):
    lines = [f"# {name}: {description}.",
             "# Authored for Sortie, generated by shared/geometry/meshes/generate.py; do not edit.",
             "# Metres; body axes x forward, y right, z down. Closed, outward-oriented components.",
             f"o {name}"]
    offset = 0
    triangles = 0
    for part in parts:
        for v in part.vertices:
            lines.append("v " + " ".join(format_number(c) for c in v))
        for a, b, c in part.triangles:
            lines.append(f"f {a + 1 + offset} {b + 1 + offset} {c + 1 + offset}")
        offset += len(part.vertices)
        triangles += len(part.triangles)
    with open(path, "w", encoding="ascii", newline="\n") as out:
        out.write("\n".join(lines) + "\n")
    return offset, triangles


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    for name, (build, description) in MESHES.items():
        parts = build()
        lo = [min(v[a] for p in parts for v in p.vertices) for a in range(3)]
        hi = [max(v[a] for p in parts for v in p.vertices) for a in range(3)]
        vertices, triangles = write_obj(os.path.join(out_dir, f"{name}.obj"), name, description,
                                        parts)
        print(f"{name:10s} {triangles:5d} triangles {vertices:5d} vertices  "
              f"x {lo[0]:+.3f}..{hi[0]:+.3f}  y {lo[1]:+.3f}..{hi[1]:+.3f}  "
              f"z {lo[2]:+.3f}..{hi[2]:+.3f}")
    for name, (build, description) in DISPLAY_MESHES.items():
        groups, hinges = build()
        vertices, triangles = write_display(out_dir, name, description, groups, hinges)
        print(f"{name + '_display':14s} {triangles:5d} triangles {vertices:5d} vertices  "
              f"{len(groups) - 1} moving parts")


if __name__ == "__main__":
    main()
