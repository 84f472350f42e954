#!/usr/bin/python3
"""Generates a tractor's URDF from its config (config/tractors/<id>.yaml), the same file the safety
model reads, so the drawn tractor and its safety zone cannot disagree.

    make_urdf.py CONFIG.yaml             URDF on stdout (launch files: <param command="...">)
    make_urdf.py CONFIG.yaml -o FILE     write FILE
    make_urdf.py CONFIG.yaml --check FILE  exit 1 if FILE differs from what CONFIG gives

Geometry (base_link = rear-axle centre on the ground, x forward, y left, z up; REP 103):
- body.{length, width, height}: the tractor from x = footprint.l_front - length to
  x = footprint.l_front (its front is the safety zone's front), |y| <= width / 2, z <= height;
- footprint.l_width and l_rear: the rotary tiller behind it, l_width wide, its rear edge at
  x = -l_rear (the safety zone's rear);
- vehicle.wheelbase: front axle position; type: wheel (4 wheels) or half_crawler (front wheels, rear
  tracks); gnss.antenna_offset: the rtN/gnss frame; body.mass: the chassis inertial.
Proportions of hood, cabin, wheels and tracks are drawing choices (fractions of the body size),
not data. Every frame is prefixed with the config's id ("rt1/base_link"), so two tractors share
one tf tree without name clashes and robot_state_publisher needs no prefix support.
"""
import argparse
import sys

import yaml

# Body colours match tractor_coop_viz's marker colours (CoopMarkers.cpp tractorColour).
BODY_COLOURS = {"rt1": (0.80, 0.10, 0.10), "rt2": (0.10, 0.30, 0.85)}
OTHER_BODY_COLOUR = (0.60, 0.20, 0.70)
MATERIALS = {
    "frame": (0.20, 0.20, 0.20),
    "tyre": (0.08, 0.08, 0.08),
    "implement": (0.95, 0.50, 0.05),  # rotary tiller orange
    "antenna": (0.95, 0.95, 0.95),
}


class ConfigError(Exception):
    pass


def num(v):
    """Shortest stable text for a number (no '-0')."""
    text = "%.6g" % v
    return "0" if text in ("-0", "0") else text


def get(cfg, path):
    node = cfg
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            raise ConfigError("%s: missing (required by the URDF generator)" % path)
        node = node[key]
    return node


def positive(cfg, path):
    v = get(cfg, path)
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not v > 0:
        raise ConfigError("%s = %r: must be a positive number" % (path, v))
    return float(v)


class Urdf:
    def __init__(self, name):
        self.name = name
        self.lines = []

    def link(self, link, visuals=(), inertial=None):
        self.lines.append('  <link name="%s/%s">' % (self.name, link))
        if inertial:
            mass, (ixx, iyy, izz), xyz = inertial
            self.lines += [
                "    <inertial>",
                '      <origin xyz="%s %s %s" rpy="0 0 0"/>' % tuple(num(c) for c in xyz),
                '      <mass value="%s"/>' % num(mass),
                '      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>' % (num(ixx), num(iyy), num(izz)),
                "    </inertial>",
            ]
        for v in visuals:
            self.lines += v
        self.lines.append("  </link>")

    def joint(self, child, xyz, parent="base_link"):
        self.lines += [
            '  <joint name="%s/%s_joint" type="fixed">' % (self.name, child),
            '    <parent link="%s/%s"/>' % (self.name, parent),
            '    <child link="%s/%s"/>' % (self.name, child),
            '    <origin xyz="%s %s %s" rpy="0 0 0"/>' % tuple(num(c) for c in xyz),
            "  </joint>",
        ]


def box(name, material, x0, x1, y_width, z0, z1, dx=0.0, dy=0.0):
    """A box spanning [x0, x1] x [-y_width/2, y_width/2] x [z0, z1] in its link, shifted by dx, dy."""
    return [
        '    <visual name="%s">' % name,
        '      <origin xyz="%s %s %s" rpy="0 0 0"/>' % (num(0.5 * (x0 + x1) + dx), num(dy), num(0.5 * (z0 + z1))),
        '      <geometry><box size="%s %s %s"/></geometry>' % (num(x1 - x0), num(y_width), num(z1 - z0)),
        '      <material name="%s"/>' % material,
        "    </visual>",
    ]


def cylinder(name, material, radius, length, axis_y, z=0.0):
    rpy = "1.5708 0 0" if axis_y else "0 0 0"
    return [
        '    <visual name="%s">' % name,
        '      <origin xyz="0 0 %s" rpy="%s"/>' % (num(z), rpy),
        '      <geometry><cylinder radius="%s" length="%s"/></geometry>' % (num(radius), num(length)),
        '      <material name="%s"/>' % material,
        "    </visual>",
    ]


def generate(cfg, source="config"):
    tid = get(cfg, "id")
    if not isinstance(tid, str) or not tid:
        raise ConfigError("id = %r: must be a non-empty string" % tid)
    kind = get(cfg, "type")
    if kind not in ("wheel", "half_crawler"):
        raise ConfigError("type = %r: must be wheel or half_crawler" % kind)
    length, width, height, mass = (positive(cfg, "body." + k) for k in ("length", "width", "height", "mass"))
    l_width, l_front, l_rear = (positive(cfg, "footprint." + k) for k in ("l_width", "l_front", "l_rear"))
    wheelbase = positive(cfg, "vehicle.wheelbase")
    antenna = get(cfg, "gnss.antenna_offset")
    if not (isinstance(antenna, list) and len(antenna) == 3 and all(isinstance(a, (int, float)) for a in antenna)):
        raise ConfigError("gnss.antenna_offset = %r: must be [x, y, z]" % (antenna,))

    x_front = l_front
    x_back = l_front - length  # rear of the tractor body
    r_rear, w_rear = 0.26 * height, 0.20 * width
    r_front, w_front = 0.17 * height, 0.15 * width
    track_len, track_h = 0.32 * length, 0.28 * height
    tiller_depth = 1.0
    checks = [
        (x_back < 0.0, "the body must reach behind the rear axle (footprint.l_front < body.length)"),
        (-l_rear + tiller_depth < x_back, "footprint.l_rear must leave room for the %.1f m tiller behind the body" % tiller_depth),
        (wheelbase + r_front <= x_front, "vehicle.wheelbase + front wheel radius must stay inside the body front"),
        (-r_rear >= x_back and -0.5 * track_len >= x_back, "rear wheels or tracks must stay inside the body rear"),
        (l_width >= width, "footprint.l_width must cover the body width (the tiller is the widest part)"),
        (0.0 < antenna[2] <= height, "gnss.antenna_offset z must lie within the body height"),
    ]
    for ok, why in checks:
        if not ok:
            raise ConfigError("%s (id %s): %s" % (source, tid, why))

    u = Urdf(tid)
    colour = BODY_COLOURS.get(tid, OTHER_BODY_COLOUR)
    head = [
        '<?xml version="1.0"?>',
        "<!-- Generated by tractor_coop_viz/scripts/make_urdf.py from %s: do not edit; regenerate. -->" % source,
        "<!-- %s: %s, body %s x %s x %s m, %s kg; tiller %s m wide; safety zone x in [-%s, %s] m. -->"
        % (tid, kind, num(length), num(width), num(height), num(mass), num(l_width), num(l_rear), num(l_front)),
        '<robot name="%s">' % tid,
        '  <material name="body"><color rgba="%s %s %s 1"/></material>' % tuple(num(c) for c in colour),
    ]
    for name, rgb in MATERIALS.items():
        head.append('  <material name="%s"><color rgba="%s %s %s 1"/></material>' % ((name,) + tuple(num(c) for c in rgb)))
    u.lines += head

    u.link("base_link")
    cab_front = x_back + 0.42 * length
    chassis = (
        box("frame", "frame", x_back, x_front, 0.45 * width, 0.20 * height, 0.38 * height)
        + box("hood", "body", cab_front, x_front, 0.55 * width, 0.30 * height, 0.55 * height)
        + box("cabin", "body", x_back, cab_front, 0.80 * width, 0.35 * height, height - 0.06)
    )
    inertia = (
        mass / 12.0 * (width ** 2 + height ** 2),
        mass / 12.0 * (length ** 2 + height ** 2),
        mass / 12.0 * (length ** 2 + width ** 2),
    )
    u.link("chassis", [chassis], (mass, inertia, (0.5 * (x_back + x_front), 0.0, 0.4 * height)))
    u.joint("chassis", (0, 0, 0))

    for side, sign in (("left", 1), ("right", -1)):
        name = "wheel_front_" + side
        u.link(name, [cylinder("tyre", "tyre", r_front, w_front, True)])
        u.joint(name, (wheelbase, sign * (0.5 * width - 0.5 * w_front - 0.05), r_front))
    for side, sign in (("left", 1), ("right", -1)):
        if kind == "wheel":
            name = "wheel_rear_" + side
            u.link(name, [cylinder("tyre", "tyre", r_rear, w_rear, True)])
            u.joint(name, (0.0, sign * (0.5 * width - 0.5 * w_rear), r_rear))
        else:
            name = "track_" + side
            u.link(name, [box("track", "tyre", -0.5 * track_len, 0.5 * track_len, w_rear, -0.5 * track_h, 0.5 * track_h)])
            u.joint(name, (0.0, sign * (0.5 * width - 0.5 * w_rear), 0.5 * track_h))

    # The implement frame sits at the tiller's centre on the ground.
    x_tiller = -l_rear + 0.5 * tiller_depth
    tiller = box("tiller", "implement", -0.5 * tiller_depth, 0.5 * tiller_depth, l_width, 0.10, 0.90)
    hitch = box("hitch", "frame", 0.5 * tiller_depth, x_back - x_tiller, 0.30 * width, 0.50, 0.90)
    u.link("implement", [tiller + hitch])
    u.joint("implement", (x_tiller, 0.0, 0.0))

    # rtN/gnss is the antenna's phase centre; the drawn antenna sits just below it, on the roof.
    u.link("gnss", [cylinder("antenna", "antenna", 0.12, 0.06, False, z=-0.03)])
    u.joint("gnss", tuple(float(a) for a in antenna))
    u.lines.append("</robot>")
    return "\n".join(u.lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("config", help="tractor config YAML (config/tractors/<id>.yaml)")
    ap.add_argument("-o", "--output", help="write the URDF here instead of stdout")
    ap.add_argument("--check", metavar="FILE", help="exit 1 if FILE is not what the config generates")
    ap.add_argument("--source-name", help="config name written into the header comment (default: the path given)")
    args = ap.parse_args(argv)
    try:
        with open(args.config) as f:
            cfg = yaml.safe_load(f)
        text = generate(cfg, args.source_name or args.config)
    except (OSError, yaml.YAMLError, ConfigError) as e:
        print("make_urdf.py: %s: %s" % (args.config, e), file=sys.stderr)
        return 2
    if args.check:
        try:
            with open(args.check) as f:
                old = f.read()
        except OSError as e:
            print("make_urdf.py: %s" % e, file=sys.stderr)
            return 1
        if old != text:
            print("make_urdf.py: %s is stale: regenerate it from %s" % (args.check, args.config), file=sys.stderr)
            return 1
        return 0
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
