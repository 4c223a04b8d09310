"""`missionc plan --format waypoints` files loaded by pymavlink's MAVWPLoader (the loader of
MAVProxy and of pymavlink's tools), then checked item by item against the plan.

Usage: python check_waypoints.py MISSION PLAN.json TOUR1.waypoints [TOUR2.waypoints ...]

For each tour's file: the loader reads every line; line 0 is home (frame 0, the base); then the
take-off (22) to the first waypoint's altitude; then, leg by leg, NAV_WAYPOINT (16) items, each
at a planned sample of the leg (in order, within 1 mm once converted back into the local frame
by common.Frame), the leg's last one at its node; at an inspection point CONDITION_YAW (115) to
its heading and LOITER_TIME (19) for its dwell at the same place; the end is RTL (20) for a tour
back to the base, LAND (21) at the last waypoint otherwise. Every planned sample lies within
the decimation tolerance (half the smaller of the clearance and the position tolerance) of the
straight lines between the waypoints.
"""

import sys

from pymavlink import mavwp

from common import Mission, TOLERANCE_M, angle_gap_deg, check, compass_deg, distance, load_plan


def segment_distance(p, a, b):
    ab = [b[i] - a[i] for i in range(3)]
    len2 = sum(x * x for x in ab)
    t = 0.0 if len2 == 0.0 else sum((p[i] - a[i]) * ab[i] for i in range(3)) / len2
    t = min(1.0, max(0.0, t))
    return distance(p, [a[i] + t * ab[i] for i in range(3)])


class Items:
    def __init__(self, path, mission):
        loader = mavwp.MAVWPLoader()
        count = loader.load(path)
        check(count == loader.count() and count >= 3, f"{path}: {count} items loaded")
        self.items = [loader.wp(i) for i in range(count)]
        self.path, self.mission, self.at = path, mission, 0
        for i, w in enumerate(self.items):
            check(w.seq == i, f"{path}: item {i} has seq {w.seq}")
            check(w.autocontinue == 1, f"{path}: item {i} does not continue")
            check(w.current == (1 if i == 0 else 0), f"{path}: item {i} current={w.current}")
        self.home_h = self.items[0].z

    def peek(self):
        return self.items[self.at] if self.at < len(self.items) else None

    def take(self, command, frame):
        w = self.peek()
        check(w is not None, f"{self.path}: ends before a {command}")
        check(w.command == command, f"{self.path}: item {self.at} is {w.command}, expected {command}")
        check(w.frame == frame, f"{self.path}: item {self.at} ({command}) in frame {w.frame}")
        self.at += 1
        return w

    def local(self, w):
        """A frame-3 item's position in the local frame (altitude above home)."""
        return self.mission.frame.local(w.x, w.y, self.home_h + w.z)


def check_leg(items, leg, node, back_home, tolerance_m, counts):
    samples = [s["position_m"] for s in leg["samples"]]
    kept, j = [0], 0
    while True:
        w = items.peek()
        if back_home and w is not None and w.command == 20:
            kept.append(len(samples) - 1)  # the return flies the last line to home
            break
        w = items.take(16, 3)
        p = items.local(w)
        later = [k for k in range(j + 1, len(samples)) if distance(p, samples[k]) < TOLERANCE_M]
        check(later, f"{items.path}: waypoint {items.at - 1} at {p} is no later sample of {leg['from']} -> {leg['to']}")
        j = later[0]
        kept.append(j)
        counts["waypoints"] += 1
        if j == len(samples) - 1:
            check(not back_home, f"{items.path}: a waypoint at the base instead of the return")
            gap = angle_gap_deg(w.param4, compass_deg(node["heading_rad"]))
            check(gap < 1e-9, f"{items.path}: yaw {w.param4} at {node['name']}")
            break
    for a, b in zip(kept, kept[1:]):
        for k in range(a + 1, b):
            d = segment_distance(samples[k], samples[a], samples[b])
            check(d <= tolerance_m + TOLERANCE_M, f"{items.path}: sample {k} of {leg['to']} is {d} m off the lines")
    if node["kind"] == "inspect":
        yaw = items.take(115, 2)
        check(angle_gap_deg(yaw.param1, compass_deg(node["heading_rad"])) < 1e-9, f"{items.path}: yaw to {yaw.param1}")
        check(yaw.param2 > 0.0 and yaw.param3 == 0.0 and yaw.param4 == 0.0, f"{items.path}: yaw params")
        counts["yaws"] += 1
        if node["dwell_s"] > 0.0:
            loiter = items.take(19, 3)
            check(loiter.param1 == node["dwell_s"], f"{items.path}: loiter {loiter.param1} s at {node['name']}")
            check(distance(items.local(loiter), samples[-1]) < TOLERANCE_M, f"{items.path}: loiter off {node['name']}")
            counts["loiters"] += 1


def check_tour(path, mission, plan, tour):
    nodes = {n["name"]: n for n in plan["nodes"]}
    base = nodes[tour["nodes"][0]]
    items = Items(path, mission)
    home = items.take(16, 0)
    home_p = mission.frame.local(home.x, home.y, home.z)
    check(distance(home_p, base["position_m"]) < TOLERANCE_M, f"{path}: home at {home_p}")
    takeoff = items.take(22, 3)
    check(distance(items.local(takeoff)[:2], base["position_m"][:2]) < TOLERANCE_M, f"{path}: take-off off the base")
    check(angle_gap_deg(takeoff.param4, compass_deg(base["heading_rad"])) < 1e-9, f"{path}: take-off yaw")
    check(takeoff.z > 0.0 and takeoff.z == items.peek().z, f"{path}: take-off to {takeoff.z} m")
    tolerance_m = 0.5 * min(c for c in (mission.clearance_m, plan["supervision"]["position_tolerance_m"]) if c > 0)
    counts = {"waypoints": 0, "yaws": 0, "loiters": 0}
    returns = tour["nodes"][-1] == tour["nodes"][0]
    for k, leg in enumerate(tour["legs"]):
        back_home = returns and k + 1 == len(tour["legs"])
        check_leg(items, leg, nodes[leg["to"]], back_home, tolerance_m, counts)
    if returns:
        end = items.take(20, 2)
        check([end.param1, end.param2, end.param3, end.param4, end.x, end.y, end.z] == [0.0] * 7, f"{path}: RTL params")
    else:
        last = items.items[items.at - 1]
        land = items.take(21, 3)
        check((land.x, land.y, land.z) == (last.x, last.y, 0.0), f"{path}: LAND not under the last waypoint")
    check(items.peek() is None, f"{path}: {len(items.items) - items.at} items after the end")
    points = [n for n in tour["nodes"][1:] if nodes[n]["kind"] == "inspect"]
    check(counts["yaws"] == len(points), f"{path}: {counts['yaws']} yaws for {len(points)} points")
    check(counts["loiters"] == sum(1 for n in points if nodes[n]["dwell_s"] > 0), f"{path}: loiters")
    print(
        f"waypoints: {path}: MAVWPLoader loaded {len(items.items)} items: home, take-off, "
        f"{counts['waypoints']} waypoints, {counts['yaws']} yaws, {counts['loiters']} loiters, "
        f"{'RTL' if returns else 'LAND'}; every waypoint a planned sample within {TOLERANCE_M * 1e3:g} mm, "
        f"the plan within {tolerance_m:g} m of the lines"
    )


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    mission, plan, files = Mission(argv[0]), load_plan(argv[1]), argv[2:]
    check(len(files) == len(plan["tours"]), f"{len(files)} files for {len(plan['tours'])} tours")
    for path, tour in zip(files, plan["tours"]):
        check_tour(path, mission, plan, tour)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
