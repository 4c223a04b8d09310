"""`missionc plan --format kml` documents validated against the OGC KML 2.2 schema and read by
fastkml, then checked against the plan.

Usage: python check_kml.py MISSION PLAN.json FILE.kml

1. Schema: the document is validated by lxml against `ogckml22.xsd` (OGC 07-147r2, with its
   Atom and xAL imports), the copy shipped inside the fastkml package, so the check needs no
   network. The schema fixes the elements, their order and their value types.
2. Reader: fastkml parses the document into its objects (Document, Folders, Placemarks,
   geometries) and the checks below run on what it read:
   - one Style per tour, and a LineString Placemark per tour (or the track's reference) with
     `altitudeMode` absolute, whose coordinates are every planned sample of the tour's legs,
     each within 1 mm of the plan once brought back into the local frame (common.Frame);
   - a Point Placemark per node at its position, with its dwell and compass heading;
   - a Placemark per obstacle of the mission: a cylinder on the ground is the extruded top face
     of its circumscribed 32-gon (every corner at r / cos(pi / 32) from the axis, at the top
     height), a box above the base the six faces of its closed surface.
"""

import math
import pathlib
import sys

from fastkml import kml, validator
from fastkml.enums import AltitudeMode

from common import Mission, TOLERANCE_M, angle_gap_deg, check, compass_deg, distance, load_plan

SIDES = 32


def by_name(features, kind):
    return {f.name: f for f in features if type(f).__name__ == kind}


def local(mission, coords):
    return [mission.frame.local(lat_deg=c[1], lon_deg=c[0], h_m=c[2]) for c in coords]


def check_paths(path, mission, plan, doc, folder):
    styles = {s.id for s in doc.styles}
    lines = by_name(folder.features, "Placemark")
    expected = {}
    for k, tour in enumerate(plan["tours"]):
        samples = [s["position_m"] for s in tour["legs"][0]["samples"]]
        for leg in tour["legs"][1:]:
            samples += [s["position_m"] for s in leg["samples"][1:]]
        expected[f"Tour {k + 1}"] = (f"tour-{k + 1}", samples)
    if plan.get("reference"):
        expected["Reference"] = ("reference", [s["position_m"] for s in plan["reference"]["samples"]])
    check(set(lines) == set(expected), f"{path}: paths {sorted(lines)}")
    positions = 0
    for name, (style, samples) in expected.items():
        p = lines[name]
        check(style in styles and p.style_url.url == f"#{style}", f"{path}: {name} has style {p.style_url}")
        g = p.kml_geometry
        check(type(g).__name__ == "LineString" and g.altitude_mode == AltitudeMode.absolute, f"{path}: {name}")
        got = local(mission, p.geometry.coords)
        check(len(got) == len(samples), f"{path}: {name}: {len(got)} positions for {len(samples)} samples")
        worst = max(distance(a, b) for a, b in zip(got, samples))
        check(worst < TOLERANCE_M, f"{path}: {name} is {worst} m off the plan")
        positions += len(got)
    check(len(styles) == len(expected) + 1, f"{path}: styles {sorted(styles)}")
    return positions


def check_points(path, mission, plan, folder):
    marks = by_name(folder.features, "Placemark")
    check(list(marks) == [n["name"] for n in plan["nodes"]], f"{path}: points {list(marks)}")
    for node in plan["nodes"]:
        p = marks[node["name"]]
        check(p.kml_geometry.altitude_mode == AltitudeMode.absolute, f"{path}: {node['name']} altitude mode")
        (got,) = local(mission, p.geometry.coords)
        check(distance(got, node["position_m"]) < TOLERANCE_M, f"{path}: {node['name']} at {got}")
        data = {d.name: d.value for d in p.extended_data.elements}
        check(float(data["dwell_s"]) == node["dwell_s"], f"{path}: {node['name']} dwell {data}")
        gap = angle_gap_deg(float(data["heading_deg"]), compass_deg(node["heading_rad"]))
        check(gap < 1e-9 and data["kind"] == node["kind"], f"{path}: {node['name']} data {data}")
    return len(marks)


def rings(geometry):
    """The polygons of a Placemark, as (extrude, local vertices)."""
    kind = type(geometry).__name__
    polygons = geometry.kml_geometries if kind == "MultiGeometry" else [geometry]
    out = []
    for g in polygons:
        check(type(g).__name__ == "Polygon" and g.altitude_mode == AltitudeMode.absolute, "polygon")
        out.append((bool(g.extrude), g.geometry.exterior.coords))
    return kind, out


def check_obstacles(path, mission, folder):
    marks = by_name(folder.features, "Placemark")
    check(set(marks) == set(mission.boxes) | set(mission.cylinders), f"{path}: obstacles {sorted(marks)}")
    corner = 1.0 / math.cos(math.pi / SIDES)
    for name, (cx, cy, r, z_min, z_max) in mission.cylinders.items():
        kind, polygons = rings(marks[name].kml_geometry)
        check(z_min <= mission.base_z_m and kind == "Polygon", f"{path}: {name} is a {kind}")
        ((extrude, coords),) = polygons
        ring = local(mission, coords)
        check(extrude and len(ring) == SIDES + 1 and ring[0] == ring[-1], f"{path}: {name} ring")
        for p in ring:
            check(abs(math.hypot(p[0] - cx, p[1] - cy) - r * corner) < TOLERANCE_M, f"{path}: {name} corner {p}")
            check(abs(p[2] - z_max) < TOLERANCE_M, f"{path}: {name} top {p[2]}")
    for name, (x0, y0, z0, x1, y1, z1) in mission.boxes.items():
        kind, polygons = rings(marks[name].kml_geometry)
        faces = [local(mission, coords) for _, coords in polygons]
        if z0 <= mission.base_z_m:
            check(kind == "Polygon" and polygons[0][0], f"{path}: {name} is not an extruded face")
            check(all(abs(p[2] - z1) < TOLERANCE_M for p in faces[0]), f"{path}: {name} top")
        else:
            check(kind == "MultiGeometry" and len(faces) == 6, f"{path}: {name}: {len(faces)} faces")
            check(not any(e for e, _ in polygons), f"{path}: {name}: an elevated face extruded")
        for p in (p for f in faces for p in f):
            on = [abs(p[0] - x) < TOLERANCE_M for x in (x0, x1)] + [abs(p[1] - y) < TOLERANCE_M for y in (y0, y1)]
            check(sum(on) == 2 and min(abs(p[2] - z) for z in (z0, z1)) < TOLERANCE_M, f"{path}: {name} vertex {p}")
    return len(marks)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    mission, plan, path = Mission(argv[0]), load_plan(argv[1]), argv[2]
    try:
        # None when lxml is missing: then nothing was validated, which fails too.
        valid = validator.validate(file_to_validate=pathlib.Path(path))
    except AssertionError as e:
        valid = f"invalid: {e}"
    check(valid is True, f"{path}: not valid against the KML 2.2 schema ({valid})")
    document = kml.KML.parse(path)
    check(len(document.features) == 1, f"{path}: {len(document.features)} top-level features")
    doc = document.features[0]
    folders = by_name(doc.features, "Folder")
    positions = check_paths(path, mission, plan, doc, folders["Paths"])
    points = check_points(path, mission, plan, folders["Points"])
    obstacles = check_obstacles(path, mission, folders["Obstacles"]) if "Obstacles" in folders else 0
    print(
        f"kml: {path}: valid against ogckml22.xsd; fastkml read {len(folders['Paths'].features)} paths "
        f"({positions} positions), {points} points, {obstacles} obstacles, all within {TOLERANCE_M * 1e3:g} mm"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
