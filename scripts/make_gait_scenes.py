#!/usr/bin/env python3
"""Writes the legged-foot scenes (issue 12) from one step cycle, so that their keyframes can be
changed in one place:

  datasets/scenes/foot-steps.json           one hemispherical foot taking three steps
  datasets/scenes/crawler-tripod-gait.json  six such feet in a tripod gait (the DLR Crawler's
                                            layout: three legs a side)

A step: the foot comes down from above the soil to `depth` below it (loading), slides back by
`slide` while pressed (stance: the slip of a leg pushing the body forward), lifts clear and
swings forward by `stride` to the next touch-down. Prescribed motion (a "press" scene): the
forces are the soil's answer to the motion. Usage: python3 scripts/make_gait_scenes.py
"""
import json
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RADIUS = 0.025    # foot radius [m]
DEPTH = 0.010     # lowest point below the undisturbed surface in stance [m]
SLIDE = 0.010     # backward slide while pressed [m]
STRIDE = 0.10     # forward swing between touch-downs [m]
CLEAR = 0.010     # lowest point above the surface in swing [m]
# One cycle [s]: touch-down (load), stance slide, lift-off, swing.
T_LOAD, T_SLIDE, T_LIFT, T_SWING = 0.3, 0.4, 0.2, 0.3
CYCLE = T_LOAD + T_SLIDE + T_LIFT + T_SWING


def keys(x0, y, steps, start):
    """Keyframes of one foot: `steps` steps from x0, the first touch-down beginning at `start`."""
    out = [{"t": 0.0, "position": [x0, y, CLEAR]}]
    t, x = start, x0
    if start > 0:
        out.append({"t": round(t, 6), "position": [x, y, CLEAR]})
    for _ in range(steps):
        out.append({"t": round(t + T_LOAD, 6), "position": [round(x, 6), y, -DEPTH]})
        out.append({"t": round(t + T_LOAD + T_SLIDE, 6), "position": [round(x - SLIDE, 6), y, -DEPTH]})
        out.append({"t": round(t + T_LOAD + T_SLIDE + T_LIFT, 6), "position": [round(x - SLIDE, 6), y, CLEAR]})
        x += STRIDE
        out.append({"t": round(t + CYCLE, 6), "position": [round(x, 6), y, CLEAR]})
        t += CYCLE
    return out


def foot(name, x0, y, steps, start):
    return {"name": name, "mesh": {"type": "hemisphere", "radius": RADIUS, "segments": 128, "rings": 32},
            "motion": {"type": "keyframes", "keys": keys(x0, y, steps, start)}}


def scene(name, description, bodies, size, origin, duration):
    return {"name": name, "description": description, "scenario": "press", "soil": "../soils/dry-sand.json",
            "terrain": {"spacing": 0.0025, "size": size, "origin": origin},
            "options": {"footprint": "subcell", "centrality": "paper", "friction": True, "friction_model": "janosi",
                        "bulldozing": True, "deposition": True, "erosion": True},
            "dt": 0.005, "duration": duration,
            "outputs": {"snapshots": [round(CYCLE * (k + 1), 6) for k in range(int(duration / CYCLE) - 1)],
                        "vdb": True, "png": True},
            "bodies": bodies}


common = (f"Hemispherical feet (r {RADIUS} m) on dry sand with Janosi-Hanamoto shear: each step comes down to "
          f"{1e3 * DEPTH:g} mm below the surface in {T_LOAD} s (loading), slides back {1e3 * SLIDE:g} mm while pressed "
          f"in {T_SLIDE} s (the stance's slip), lifts clear in {T_LIFT} s and swings {1e3 * STRIDE:g} mm forward in "
          f"{T_SWING} s. Written by scripts/make_gait_scenes.py.")
one = scene("foot-steps", "One legged foot taking three steps along +x. " + common,
            [foot("foot", 0.0, 0.0, 3, 0.0)], [0.5, 0.2], [-0.1, -0.1], 3 * CYCLE)
# The Crawler's layout: legs at x = -0.12, 0, 0.12 m on each side (y = +-0.15 m); tripod A
# (front left, middle right, rear left) and tripod B (the others) half a cycle apart: while one
# slides back on the ground the other swings forward, both down together for 0.1 s of the cycle.
legs = []
for i, x in enumerate((0.12, 0.0, -0.12)):
    for side, y in (("left", 0.15), ("right", -0.15)):
        tripod_a = (i % 2 == 0) == (side == "left")
        legs.append(foot(f"{('front', 'middle', 'rear')[i]}-{side}", x, y, 3, 0.0 if tripod_a else 0.5 * CYCLE))
six = scene("crawler-tripod-gait", "Six legged feet in a tripod gait (the DLR Crawler's layout, three legs a side 0.12 m "
            "apart, 0.3 m between the sides): tripod A (front left, middle right, rear left) and tripod B (the others) step "
            "half a cycle apart, three steps each. " + common, legs, [0.75, 0.5], [-0.25, -0.25], 3.5 * CYCLE)
for s in (one, six):
    path = os.path.join(ROOT, "datasets", "scenes", s["name"] + ".json")
    with open(path, "w") as f:
        json.dump(s, f, indent=1)
        f.write("\n")
    print("wrote", path)
