#!/usr/bin/python3
"""Checks a coop_snapshot PNG against its JSON sidecar: both tractors' body colours where the
tractors are, their safety-zone outlines in zone colours, and not a blank or all-grey picture.

    check_snapshot.py SNAPSHOT.png [--config-dir CONFIG] [--model rectangle|circle]

The zone model is the one in the sidecar's safety status when it has one, else --model.

Exit 0 when every check passes; prints one line per check. The view mapping is the TopDownOrtho
one (angle 0): pixel u = W/2 + (x - X) * Scale, v = H/2 - (y - Y) * Scale.
"""
import argparse
import collections
import colorsys
import json
import math
import os
import sys

import yaml
from PIL import Image

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "..", ".."))


def is_red(p):
    r, g, b = p[:3]
    return r > 110 and r > 2.2 * g and r > 2.2 * b


def is_blue(p):
    r, g, b = p[:3]
    return b > 110 and b > 2.0 * r and b > 1.3 * g


def is_zone_colour(p):
    """A colour of tractor_coop_viz::zoneColour: red (hue ~0), or yellow through green (hue 40-140 deg),
    strong and bright. The implement's orange (hue ~29 deg) is not one."""
    h, s, v = colorsys.rgb_to_hsv(*(c / 255.0 for c in p[:3]))
    hue = 360.0 * h
    return s > 0.55 and v > 0.55 and (hue <= 10.0 or hue >= 350.0 or 40.0 <= hue <= 140.0)


BODY_TEST = {"rt1": is_red, "rt2": is_blue}


class View:
    def __init__(self, view, size):
        self.w, self.h = size
        self.scale = float(view["Scale"])
        self.x0, self.y0 = float(view["X"]), float(view["Y"])
        if abs(float(view.get("Angle", 0.0))) > 1e-9:
            raise ValueError("only an unrotated top-down view is supported")

    def pixel(self, x, y):
        return (self.w / 2.0 + (x - self.x0) * self.scale, self.h / 2.0 - (y - self.y0) * self.scale)


def body_frame(t, bx, by):
    c, s = math.cos(t["yaw"]), math.sin(t["yaw"])
    return t["x"] + c * bx - s * by, t["y"] + s * bx + c * by


def count_in_box(img, view, t, x_range, half_width, test):
    """Pixels passing `test` sampled on a grid over the body-frame box x_range x [-half_width, half_width]."""
    step = 0.5 / view.scale  # half a pixel, in m
    hits = total = 0
    x = x_range[0]
    while x <= x_range[1]:
        y = -half_width
        while y <= half_width:
            u, v = view.pixel(*body_frame(t, x, y))
            if 0 <= u < view.w and 0 <= v < view.h:
                total += 1
                hits += test(img.getpixel((int(u), int(v))))
            y += step * 2
        x += step * 2
    return hits, total


def outline_hits(img, view, t, fp, model):
    """Points on the zone outline with a zone-coloured pixel within 2 px, and how many were looked at."""
    pts = []
    if model == "circle":
        r = math.hypot(0.5 * fp["l_width"], max(fp["l_front"], fp["l_rear"]))
        pts = [(t["x"] + r * math.cos(a / 90.0 * math.pi), t["y"] + r * math.sin(a / 90.0 * math.pi)) for a in range(180)]
    else:
        corners = [(fp["l_front"], -0.5 * fp["l_width"]), (fp["l_front"], 0.5 * fp["l_width"]),
                   (-fp["l_rear"], 0.5 * fp["l_width"]), (-fp["l_rear"], -0.5 * fp["l_width"])]
        for i in range(4):
            (ax, ay), (bx, by) = corners[i], corners[(i + 1) % 4]
            for k in range(40):
                f = k / 40.0
                pts.append(body_frame(t, ax + f * (bx - ax), ay + f * (by - ay)))
    hits = total = 0
    for x, y in pts:
        u, v = view.pixel(x, y)
        if not (2 <= u < view.w - 2 and 2 <= v < view.h - 2):
            continue
        total += 1
        hits += any(is_zone_colour(img.getpixel((int(u) + du, int(v) + dv))) for du in (-2, 0, 2) for dv in (-2, 0, 2))
    return hits, total


def check(png, config_dir=None, model="rectangle", sidecar=None):
    """Returns a list of (name, ok, detail)."""
    config_dir = config_dir or os.path.join(REPO, "config")
    with open(sidecar or os.path.splitext(png)[0] + ".json") as f:
        meta = json.load(f)
    model = (meta.get("safety") or {}).get("model") or model
    img = Image.open(png).convert("RGB")
    view = View(meta["view"], img.size)
    results = []

    # Not blank, not all grey: enough pixels away from the dominant colour, and enough saturated ones.
    small = img.resize((img.size[0] // 4, img.size[1] // 4))
    pixels = list(small.getdata())
    dominant = collections.Counter(pixels).most_common(1)[0][0]
    off = sum(1 for p in pixels if sum(abs(a - b) for a, b in zip(p, dominant)) > 30) / len(pixels)
    saturated = sum(1 for p in pixels if max(p) - min(p) > 60) / len(pixels)
    results.append(("not blank", off > 0.05, "%.1f %% of pixels differ from the dominant colour %s" % (100 * off, dominant)))
    results.append(("not all grey", saturated > 0.02, "%.1f %% saturated pixels" % (100 * saturated)))

    for tid, t in sorted(meta["tractors"].items()):
        with open(os.path.join(config_dir, "tractors", tid + ".yaml")) as f:
            cfg = yaml.safe_load(f)
        body, fp = cfg["body"], cfg["footprint"]
        test = BODY_TEST.get(tid)
        if test:
            # The body box shrunk by 15 % (edges are shaded and anti-aliased).
            x0 = fp["l_front"] - body["length"]
            margin = 0.15 * body["length"]
            hits, total = count_in_box(img, view, t, (x0 + margin, fp["l_front"] - margin), 0.35 * body["width"], test)
            frac = hits / total if total else 0.0
            results.append(("%s colour on %s" % (tid, tid), frac > 0.25, "%d of %d body samples (%.0f %%)" % (hits, total, 100 * frac)))
            # The colour is where this tractor is, not smeared everywhere.
            everywhere = sum(1 for p in pixels if test(p)) / len(pixels)
            results.append(("%s colour is local" % tid, everywhere < 0.2, "%.1f %% of the image" % (100 * everywhere)))
        hits, total = outline_hits(img, view, t, fp, model)
        frac = hits / total if total else 0.0
        results.append(("%s zone outline" % tid, frac > 0.85, "%d of %d outline samples (%.0f %%)" % (hits, total, 100 * frac)))
    return results


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("png")
    ap.add_argument("--config-dir", help="repo config/ (default: the one beside this script's package)")
    ap.add_argument("--model", default="rectangle", choices=("rectangle", "circle"))
    args = ap.parse_args(argv)
    results = check(args.png, args.config_dir, args.model)
    for name, ok, detail in results:
        print("%-4s %-24s %s" % ("ok" if ok else "FAIL", name, detail))
    return 0 if all(ok for _, ok, _ in results) else 1


if __name__ == "__main__":
    sys.exit(main())
