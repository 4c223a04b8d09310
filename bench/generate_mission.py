#!/usr/bin/env python3
"""Writes a viaduct inspection mission with N inspection points (bench/plan.sh).

Deterministic: the points are laid out in order along the piers' south and north faces and
under the deck, 4-8 m from the structure, with headings along the faces, so the mission is the
same for every run.
"""
import sys

n = int(sys.argv[1]) if len(sys.argv) > 1 else 50
piers = [60.0, 120.0, 180.0]
print(f'mission "Generated viaduct inspection, {n} points" {{')
print('''  vehicle "quad-x8" quadrotor {
    mass       2.4 kg
    inertia    (0.03, 0.03, 0.05) kg*m^2
    arm        0.3 m
    thrust     0 N .. 50 N
    endurance  12 min
    reserve    1 min
    turnaround 4 min
  }
  limits {
    speed      0.2 m/s .. 6 m/s
    path_angle -25 deg .. 25 deg
    climb_rate -20 deg/s .. 20 deg/s
    turn_rate  -45 deg/s .. 45 deg/s
    accel      -1.5 m/s^2 .. 1.5 m/s^2
  }
  wind {
    steady (1.2, 1.6, 0) m/s from 0 s
  }
  obstacles {
    clearance 2 m
    box "deck" (0, -6, 20) m .. (240, 6, 24) m''')
for k, x in enumerate(piers):
    print(f'    cylinder "pier P{k + 1}" center ({x}, 0) m radius 2 m height 0 m .. 20 m')
print('  }')
print('  base "home" at (-40, -30, 0) m heading 90 deg speed 0.2 m/s')
slots = []
# South faces (heading east, 2 m/s), north faces (heading west, 0.5 m/s), under the deck.
for x in piers:
    for z in (4.0, 8.0, 12.0, 16.0):
        slots.append((x - 6.0, -10.0, z, 0.0, 2.0))
        slots.append((x + 6.0, 8.0, z, 180.0, 0.5))
for i in range(8):
    slots.append((15.0 + 30.0 * i, 0.0, 15.0 if i % 2 else 14.0, 0.0, 0.5))
for i in range(8):
    slots.append((15.0 + 30.0 * i, -14.0, 26.0, 0.0, 2.0))
for i in range(8):
    slots.append((15.0 + 30.0 * i, 12.0, 27.0, 180.0, 0.5))
for i in range(4):
    slots.append((30.0 + 60.0 * i, 0.0, 30.0, 0.0, 0.5))
if n > len(slots):
    sys.exit(f"at most {len(slots)} points")
for i, (x, y, z, heading, speed) in enumerate(slots[:n]):
    print(f'  inspect "Q{i + 1:02}" at ({x}, {y}, {z}) m heading {heading} deg '
          f'path_angle 0 deg speed {speed} m/s dwell 20 s')
print('''  supervise {
    period             2 s
    position_tolerance 1.5 m
    arrival_tolerance  3 s
  }
  planner {
    trajectory   optimal
    intervals    60
    routing_time 5 s
    seed         1
  }
}''')
