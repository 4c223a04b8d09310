"""What the consumer checks share: an independent WGS-84 conversion, and the few facts of a test
mission (origin, clearance, obstacles) that the plan JSON does not carry.

The conversion goes the other way from missionc's (geodetic -> ECEF -> local east-north-up, in
closed form, no iteration): a file's coordinates are brought back into the mission's frame and
compared with the plan's local points. WGS-84: a = 6378137 m, 1/f = 298.257223563 (NIMA
TR8350.2); the formulas are the textbook ones (geodetic to ECEF with the prime-vertical radius
N, then the rotation into the local tangent plane at the origin).

Tolerance of every position comparison: 1 mm. The two conversions agree to about 1e-8 m
(double rounding of ~6.4e6 m ECEF coordinates); 1 mm is well under the 1.1 cm resolution of
the 1e-7 degree integers in which a ground station uploads a mission (MISSION_ITEM_INT), so any
mistake that would matter to a flight (a swapped axis, a wrong frame or reference, a dropped
height) fails it.
"""

import json
import math
import re
import sys

A_M = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)
TOLERANCE_M = 1e-3


def ecef(lat_deg, lon_deg, h_m):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = A_M / math.sqrt(1.0 - E2 * math.sin(lat) ** 2)
    return (
        (n + h_m) * math.cos(lat) * math.cos(lon),
        (n + h_m) * math.cos(lat) * math.sin(lon),
        (n * (1.0 - E2) + h_m) * math.sin(lat),
    )


class Frame:
    """The mission's local east-north-up frame at its origin."""

    def __init__(self, lat_deg, lon_deg, alt_m):
        self.origin = ecef(lat_deg, lon_deg, alt_m)
        lat, lon = math.radians(lat_deg), math.radians(lon_deg)
        sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
        self.axes = ((-so, co, 0.0), (-sl * co, -sl * so, cl), (cl * co, cl * so, sl))

    def local(self, lat_deg, lon_deg, h_m):
        p = ecef(lat_deg, lon_deg, h_m)
        d = [p[i] - self.origin[i] for i in range(3)]
        return tuple(sum(a[i] * d[i] for i in range(3)) for a in self.axes)


def distance(p, q):
    return math.sqrt(sum((a - b) ** 2 for a, b in zip(p, q)))


def compass_deg(heading_rad):
    """ENU heading (from east toward north) as compass degrees (clockwise from north)."""
    return (90.0 - math.degrees(heading_rad)) % 360.0


def angle_gap_deg(a, b):
    d = abs(a - b) % 360.0
    return min(d, 360.0 - d)


NUMBER = r"(-?[0-9.]+)"


class Mission:
    """The origin, clearance and obstacles of a test mission, read from its text (the test
    missions write them in deg and m)."""

    def __init__(self, path):
        text = open(path, encoding="utf-8").read()
        m = re.search(rf"origin lat {NUMBER} deg lon {NUMBER} deg alt {NUMBER} m", text)
        if not m:
            fail(f"{path}: no `origin lat .. deg lon .. deg alt .. m`")
        self.frame = Frame(*map(float, m.groups()))
        m = re.search(rf"clearance {NUMBER} m", text)
        self.clearance_m = float(m.group(1)) if m else 0.0
        v3 = rf"\({NUMBER}, {NUMBER}, {NUMBER}\) m"
        self.boxes = {
            name: tuple(map(float, rest))
            for name, *rest in re.findall(rf'box\s+"([^"]+)" {v3} \.\. {v3}', text)
        }
        cyl = rf'cylinder\s+"([^"]+)" center \({NUMBER}, {NUMBER}\) m radius {NUMBER} m height {NUMBER} m \.\. {NUMBER} m'
        self.cylinders = {name: tuple(map(float, rest)) for name, *rest in re.findall(cyl, text)}
        m = re.search(rf'base\s+"[^"]+" at {v3}', text)
        self.base_z_m = float(m.group(3)) if m else 0.0


def load_plan(path):
    with open(path, encoding="utf-8") as f:
        plan = json.load(f)
    if plan.get("schema") != "missionc.plan/1":
        fail(f"{path}: not a missionc.plan/1 document")
    return plan


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)
