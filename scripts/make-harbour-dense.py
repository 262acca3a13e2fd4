#!/usr/bin/env python3
"""Writes assets/scenes/harbour-dense.toml: a dense harbour, hundreds of
objects made of the bundled models (posts, boats, crates, buoys), for
checking that the renderer copes with many objects (frame time, the
march's fixed boxes, the scene checks). Deterministic: the same file every
run (a fixed seed). Run from the repository root:

    python3 scripts/make-harbour-dense.py
"""

import random
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "assets/scenes/harbour-dense.toml"
rng = random.Random(14)

HEADER = """\
# harbour-dense: a crowded marina, {count} objects from the bundled models
# ({posts} mooring posts, {boats} boats, {buoys} buoys, {crates} crates, a quay
# wall, its bollards and the sea floor), for checking that the renderer
# copes with hundreds of objects: the frame time, the march's fixed boxes
# (the cover merges them all into its 24) and the scene checks. Written by
# `python3 scripts/make-harbour-dense.py` (do not edit by hand; change the
# script and run it again).
#
# Four rows of berths along x (z = 6, -2, -10, -18), each a row of posts
# every 2.5 m from x = -30 to 30 with boats moored between them; buoys
# scattered over the water in front; the quay at the back, its face at
# z = -26.25, stacked with crates. The camera stands 4 m above the water
# 26 m in front of the first row. Water rest height y = 0; the sea floor
# spans y = -4 .. -1.

[camera]
position = [4.0, 4.0, 32.0]
target = [0.0, 0.5, -6.0]
fov_y_degrees = 45.0
size = [1024, 576]

[sun]
direction = [0.45, 0.65, 0.6]
colour = [1.0, 0.95, 0.85]
ambient = [0.25, 0.3, 0.35]

[sky]
zenith = [0.18, 0.35, 0.7]
horizon = [0.7, 0.8, 0.9]

[water]
height = 0.0
grid = [64, 64]
tile = 24.0
colour = [0.02, 0.12, 0.14]
density = 0.35
ior = 1.333
typical_k = 1.2

# Harbor's waves: max slope 0.216.
[[water.waves]]
amplitude = 0.06
wavelength = 6.0
direction_degrees = 20.0

[[water.waves]]
amplitude = 0.035
wavelength = 3.5
direction_degrees = 65.0

[[water.waves]]
amplitude = 0.02
wavelength = 2.0
direction_degrees = -30.0

[[water.waves]]
amplitude = 0.02
wavelength = 4.5
direction_degrees = 140.0

[[objects]]
name = "seafloor"
model = "../models/seafloor.obj"
position = [0.0, -1.0, 0.0]
scale = [400.0, 3.0, 400.0]
colour = [0.35, 0.32, 0.22]

# --- the quay: 80 m long, 2 m above the water, its face at z = -26.25
[[objects]]
name = "quay-wall"
model = "../models/box.obj"
position = [0.0, -1.25, -28.0]
scale = [80.0, 6.5, 3.5]
colour = [0.62, 0.6, 0.56]
"""

HULL_COLOURS = [[0.88, 0.88, 0.84], [0.2, 0.35, 0.6], [0.75, 0.15, 0.12], [0.9, 0.8, 0.3], [0.3, 0.5, 0.35]]
WOOD = [[0.45, 0.32, 0.2], [0.5, 0.36, 0.22], [0.4, 0.3, 0.2], [0.55, 0.42, 0.28]]
CRATE = [[0.6, 0.5, 0.3], [0.2, 0.35, 0.55], [0.7, 0.3, 0.2], [0.75, 0.65, 0.35], [0.35, 0.5, 0.3]]
BUOY = [[0.95, 0.5, 0.1], [0.85, 0.1, 0.08], [0.9, 0.85, 0.2], [0.95, 0.95, 0.92]]


def f(x):
    return f"{x:.2f}"


def obj(name, model, position, scale, colour, rotation=None):
    rot = f"\nrotation_degrees = [{', '.join(f(r) for r in rotation)}]" if rotation else ""
    return (
        f'\n[[objects]]\nname = "{name}"\nmodel = "../models/{model}.obj"\n'
        f"position = [{', '.join(f(p) for p in position)}]{rot}\n"
        f"scale = [{', '.join(f(s) for s in scale)}]\n"
        f"colour = [{', '.join(f(c) for c in colour)}]\n"
    )


parts = []
posts = boats = buoys = crates = 0
for row, z in enumerate([6.0, -2.0, -10.0, -18.0]):
    parts.append(f"\n# --- berth row {row + 1}, z = {z:.0f}\n")
    for i in range(25):
        x = -30.0 + 2.5 * i
        height = rng.uniform(5.6, 6.6)
        parts.append(obj(f"post-{row + 1}-{i + 1}", "post", [x, -4.5, z], [0.3, height, 0.3], rng.choice(WOOD)))
        posts += 1
    for i in range(12):
        # boats in every other berth, moored alongside heading +x (hull.obj: 1 long,
        # bow at +z, waterline at y = 0), rocked a little
        x = -28.75 + 5.0 * i + rng.uniform(-0.2, 0.2)
        length = rng.uniform(3.4, 4.2)
        rotation = [rng.uniform(-1.5, 1.5), 90.0 + rng.uniform(-4, 4), rng.uniform(-3, 3)]
        parts.append(
            obj(f"boat-{row + 1}-{i + 1}", "hull", [x, 0.0, z - 1.2], [length] * 3, rng.choice(HULL_COLOURS), rotation)
        )
        boats += 1

parts.append("\n# --- buoys over the water in front of the berths\n")
for i in range(36):
    x, z = rng.uniform(-26, 26), rng.uniform(8.5, 18)
    r = rng.uniform(0.2, 0.4)
    parts.append(obj(f"buoy-{i + 1}", "sphere", [x, rng.uniform(-0.1, 0.1), z], [r] * 3, rng.choice(BUOY)))
    buoys += 1

parts.append("\n# --- bollards and crates on the quay (its top at y = 2)\n")
for i in range(9):
    x = -32.0 + 8.0 * i
    parts.append(obj(f"bollard-{i + 1}", "post", [x, 2.0, -26.8], [0.5, 0.7, 0.5], [0.15, 0.15, 0.17]))
for i in range(16):
    x = -30.0 + 4.0 * i + rng.uniform(-0.5, 0.5)
    stack = rng.randint(1, 3)
    for level in range(stack):
        s = 1.2
        parts.append(
            obj(
                f"crate-{i + 1}-{level + 1}",
                "box",
                [x + rng.uniform(-0.1, 0.1), 2.0 + s * (level + 0.5), -28.2],
                [s, s, s],
                rng.choice(CRATE),
                [0.0, rng.uniform(-8, 8), 0.0],
            )
        )
        crates += 1

count = 2 + 9 + posts + boats + buoys + crates
OUT.write_text(HEADER.format(count=count, posts=posts, boats=boats, buoys=buoys, crates=crates) + "".join(parts))
print(f"{OUT}: {count} objects")
