#!/usr/bin/env python3
"""Draws the two ROS-style maps of the public benchmark, an office floor and
a warehouse, as map-server maps (binary PGM and map.yaml) under
scenes/maps/<name>/. Deterministic: the same files every run.

Occupied cells are black (0), free white (254), unknown grey (205).
Then `silrrt import ros-map` turns each into scenes/maps/<name>.json.
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent / "scenes" / "maps"
RES = 0.1  # metres per cell


def canvas(w_m, h_m):
    w, h = round(w_m / RES), round(h_m / RES)
    return w, h, [[254] * w for _ in range(h)]


def rect(img, x0, y0, x1, y1, v=0):
    """Fills [x0, x1] x [y0, y1] in metres (y up, as the map frame)."""
    w, h, px = img
    for y in range(max(0, round(y0 / RES)), min(h, round(y1 / RES))):
        for x in range(max(0, round(x0 / RES)), min(w, round(x1 / RES))):
            px[h - 1 - y][x] = v


def save(img, name, extra=""):
    w, h, px = img
    d = ROOT / name
    d.mkdir(parents=True, exist_ok=True)
    data = bytes(v for row in px for v in row)
    (d / f"{name}.pgm").write_bytes(b"P5\n%d %d\n255\n" % (w, h) + data)
    (d / "map.yaml").write_text(
        f"image: {name}.pgm\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra
    )


def office():
    """40 x 25 m: a corridor along the middle, offices on both sides with
    1 m doors, a meeting room with a table, and an unmapped corner."""
    img = canvas(40, 25)
    t = 0.2  # wall thickness
    rect(img, 0, 0, 40, t); rect(img, 0, 25 - t, 40, 25)
    rect(img, 0, 0, t, 25); rect(img, 40 - t, 0, 40, 25)
    # Corridor walls at y = 10 and y = 14, with a door per office.
    for y in (10, 14):
        x = 0.0
        for door in (3.0, 11.0, 19.0, 27.0, 35.0):
            rect(img, x, y, door, y + t)
            x = door + 1.0
        rect(img, x, y, 40, y + t)
    # Office partitions.
    for x in (8, 16, 24, 32):
        rect(img, x, 0, x + t, 10)
        rect(img, x, 14 + t, x + t, 25)
    # Desks in each office, a meeting table, cabinets.
    for x in (2, 10, 18, 26, 34):
        rect(img, x, 1.0, x + 3.0, 2.2)
        rect(img, x + 1.0, 21.5, x + 4.0, 22.7)
    rect(img, 17.5, 17.5, 22.5, 19.5)
    rect(img, 30.5, 5.0, 31.5, 8.5)
    # A corner the robot never mapped.
    rect(img, 36.5, 20.5, 39.5, 24.5, 205)
    save(img, "office")


def warehouse():
    """60 x 40 m: racks in rows with 2.5 m aisles, a cross aisle, pallets
    and a loading area along the bottom."""
    img = canvas(60, 40)
    t = 0.3
    rect(img, 0, 0, 60, t); rect(img, 0, 40 - t, 60, 40)
    rect(img, 0, 0, t, 40); rect(img, 60 - t, 0, 60, 40)
    # Racks: 1.2 m deep, in two blocks split by a cross aisle at x 28-32.
    y = 10.0
    while y + 1.2 < 37.0:
        rect(img, 4.0, y, 28.0, y + 1.2)
        rect(img, 32.0, y, 56.0, y + 1.2)
        y += 1.2 + 2.5
    # Pallets in the loading area, a pillar grid.
    for i, x in enumerate((6, 13, 21, 38, 45, 52)):
        rect(img, x, 3.0 + (i % 2), x + 1.2, 4.2 + (i % 2))
    for x in (15.0, 30.0, 45.0):
        rect(img, x, 7.0, x + 0.5, 7.5)
    # Dock doors in the bottom wall are open.
    for x in (8.0, 24.0, 40.0):
        rect(img, x, 0, x + 3.0, t, 254)
    save(img, "warehouse")


if __name__ == "__main__":
    office()
    warehouse()
    print(f"wrote {ROOT}/office and {ROOT}/warehouse")
