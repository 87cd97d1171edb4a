#!/usr/bin/env python3
"""GeoJSON of `connect2d reconstruct` and `connect2d image`, read by shapely as a GIS would.

Every feature geometry must be valid, exteriors counter-clockwise and holes clockwise as written,
and the union of the Polygons must cover the filled region: its area is the outer areas minus the
hole areas (a plain union fills holes written as Polygons of their own). Exits 77 (skipped) when
shapely is missing.

With a server binary, the same inputs also go to a connect2d-server started on a free loopback
port, whose GeoJSON must be valid too and equal to the command line's.

With --lines FILE, every line of FILE (the newline-delimited GeoJSON of `connect2d video --format
geojson`) is checked the same way instead.

usage: geojson_consumer.py CONNECT2D_BINARY DATA_DIR [CONNECT2D_SERVER_BINARY]
       geojson_consumer.py --lines FILE
"""
import json
import math
import os
import re
import struct
import subprocess
import sys
import tempfile
import threading
import urllib.request

try:
    from shapely.geometry import shape
    from shapely.ops import unary_union
except ImportError:
    print("SKIP: shapely not found (Debian: python3-shapely)")
    sys.exit(77)

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def circle(cx, cy, r, n):
    return [(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n)) for k in range(n)]


def square(x0, y0, side, step=0.5):
    n = int(round(side / step))
    pts = []
    for k in range(n):
        t = k * step
        pts += [(x0 + t, y0), (x0 + side, y0 + t), (x0 + side - t, y0 + side), (x0, y0 + side - t)]
    return pts


def validate(name, document, expected_area=None, expected_polygons=None):
    check(document.get("type") == "FeatureCollection", f"{name}: not a FeatureCollection")
    polygons = []
    signed = 0.0
    for f in document["features"]:
        g = f["geometry"]
        if g is None:
            continue
        geometry = shape(g)
        check(geometry.is_valid, f"{name}: invalid {g['type']} (curve {f['properties'].get('curve')})")
        if g["type"] != "Polygon":
            continue
        for k, ring in enumerate(g["coordinates"]):
            check(ring[0] == ring[-1], f"{name}: ring {k} of curve {f['properties']['curve']} is not closed")
        check(geometry.exterior.is_ccw, f"{name}: exterior of curve {f['properties']['curve']} is clockwise")
        for hole in geometry.interiors:
            check(not hole.is_ccw, f"{name}: a hole of curve {f['properties']['curve']} is counter-clockwise")
        check(len(f["properties"]["holes"]) == len(geometry.interiors), f"{name}: holes and inner rings differ")
        polygons.append(geometry)
        signed += shape({"type": "Polygon", "coordinates": g["coordinates"][:1]}).area
        signed -= sum(shape({"type": "Polygon", "coordinates": [r]}).area for r in g["coordinates"][1:])
    union = unary_union(polygons).area if polygons else 0.0
    check(math.isclose(union, signed, rel_tol=1e-9, abs_tol=1e-9),
          f"{name}: union area {union} is not outer minus hole areas {signed}")
    if expected_area is not None:
        check(abs(union - expected_area) <= 0.03 * expected_area, f"{name}: area {union}, expected about {expected_area}")
    if expected_polygons is not None:
        check(len(polygons) == expected_polygons, f"{name}: {len(polygons)} Polygons, expected {expected_polygons}")
    print(f"ok {name}: {len(document['features'])} features, area {union:.3f}")


def run(binary, args, stdin=None):
    out = subprocess.run([binary] + args, input=stdin, capture_output=True, check=False)
    check(out.returncode == 0, f"{' '.join(args)}: exit {out.returncode}: {out.stderr.decode(errors='replace')}")
    return json.loads(out.stdout) if out.returncode == 0 else {"type": "FeatureCollection", "features": []}


def points_text(points):
    return "".join(f"{x!r} {y!r}\n" for x, y in points).encode()


def bmp(rows):
    """A 24-bit BMP of gray levels given row by row from the top."""
    height, width = len(rows), len(rows[0])
    stride = (width * 3 + 3) // 4 * 4
    pixels = bytearray()
    for row in reversed(rows):
        line = bytearray()
        for v in row:
            line += bytes((v, v, v))
        pixels += line + bytes(stride - len(line))
    header = b"BM" + struct.pack("<IHHI", 54 + len(pixels), 0, 0, 54)
    info = struct.pack("<IiiHHIIiiII", 40, width, height, 1, 24, 0, len(pixels), 2835, 2835, 0, 0)
    return header + info + bytes(pixels)


class Server:
    """connect2d-server on a free loopback port, stopped on exit."""

    def __init__(self, binary):
        self.process = subprocess.Popen([binary, "--host", "127.0.0.1", "--port", "0"], stderr=subprocess.PIPE,
                                        stdout=subprocess.DEVNULL, text=True)
        self.url = None
        for line in self.process.stderr:
            match = re.search(r"listening address=(http://127\.0\.0\.1:\d+)", line)
            if match:
                self.url = match.group(1)
                break
        if self.url is None:
            raise RuntimeError("connect2d-server did not report listening")
        # Its request log must not fill the pipe and stall it.
        threading.Thread(target=lambda: [None for _ in self.process.stderr], daemon=True).start()

    def post(self, path, body, content_type):
        request = urllib.request.Request(self.url + path, data=body, headers={"Content-Type": content_type})
        with urllib.request.urlopen(request, timeout=60) as answer:
            check(answer.headers["Content-Type"] == "application/geo+json", f"{path}: {answer.headers['Content-Type']}")
            return json.loads(answer.read())

    def stop(self):
        self.process.terminate()
        self.process.wait(timeout=30)


def lines(path):
    with open(path) as f:
        for number, line in enumerate(f, 1):
            validate(f"{path} line {number}", json.loads(line))


def main():
    if sys.argv[1] == "--lines":
        lines(sys.argv[2])
        if failures:
            print(f"{len(failures)} failures")
            sys.exit(1)
        return
    binary, data = sys.argv[1], sys.argv[2]
    server = Server(sys.argv[3]) if len(sys.argv) > 3 else None
    try:
        cases(binary, data, server)
    finally:
        if server:
            server.stop()
    if failures:
        print(f"{len(failures)} failures")
        sys.exit(1)


def cases(binary, data, server):
    shapes = {
        "annulus": (circle(0, 0, 10, 120) + circle(0, 0, 5, 60), math.pi * (100 - 25) * 0.995, 1),
        "square with two square holes": (square(0, 0, 30) + square(4, 4, 8) + square(18, 14, 8), 900 - 2 * 64, 1),
        "nested islands": (square(0, 0, 40) + square(5, 5, 30) + square(10, 10, 20) + square(15, 15, 10)
                           + square(50, 0, 10), 1600 - 900 + 400 - 100 + 100, 3),
    }
    for name, (points, area, polygons) in shapes.items():
        from_cli = run(binary, ["reconstruct", "--mode", "components", "--format", "geojson", "-"], points_text(points))
        validate(name, from_cli, area, polygons)
        if server:
            body = json.dumps({"points": points, "options": {"mode": "components"}}).encode()
            from_server = server.post("/v1/reconstruct?format=geojson", body, "application/json")
            validate(name + " (server)", from_server, area, polygons)
            check(from_server == from_cli, f"{name}: the server's GeoJSON is not the command line's")
    validate("example-annulus.json", run(binary, ["reconstruct", "--mode", "components", "--format", "geojson",
                                                  os.path.join(data, "example-annulus.json")]))
    validate("example-star.txt", run(binary, ["reconstruct", "--format", "geojson", os.path.join(data, "example-star.txt")]))
    validate("example-star.txt curves", run(binary, ["reconstruct", "--mode", "curves", "--format", "geojson",
                                                     os.path.join(data, "example-star.txt")]))

    # A bright frame with a square hole, and a disc in the hole: pixel coordinates, y down.
    rows = [[0] * 96 for _ in range(80)]
    for y in range(80):
        for x in range(96):
            in_frame = 8 <= y < 72 and 8 <= x < 88 and not (20 <= y < 60 and 20 <= x < 76)
            in_disc = (x - 48) ** 2 + (y - 40) ** 2 < 12 ** 2
            rows[y][x] = 255 if in_frame or in_disc else 0
    with tempfile.TemporaryDirectory() as tmp:
        picture = os.path.join(tmp, "frame.bmp")
        with open(picture, "wb") as f:
            f.write(bmp(rows))
        for method, area, polygons in (("silhouette", 80 * 64 - 56 * 40 + math.pi * 144, 2), ("edges", None, None)):
            from_cli = run(binary, ["image", "--method", method, "--format", "geojson", picture])
            validate("image " + method, from_cli, area, polygons)
            if server:
                with open(picture, "rb") as f:
                    from_server = server.post(f"/v1/reconstruct/image?method={method}&format=geojson", f.read(),
                                              "image/bmp")
                validate(f"image {method} (server)", from_server, area, polygons)
                check(from_server == from_cli, f"image {method}: the server's GeoJSON is not the command line's")


if __name__ == "__main__":
    main()
