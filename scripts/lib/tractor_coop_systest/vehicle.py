"""A tractor's vehicle figures from the core itself (tools/tractor_coop_vehicle: the VehicleParams a
tractor config loads to, and the VehiclePlant run to a stop), so a test that bounds a stop time reads
the physics from the code that simulates it instead of re-deriving it."""
import json
import os
import subprocess

from fault_harness import tool
from tractor_coop_systest import REPO


def config_path(tractor):
    """config/tractors/<tractor>.yaml for an id (rt1), else `tractor` itself (a file)."""
    return tractor if os.sep in tractor else os.path.join(REPO, "config", "tractors", tractor + ".yaml")


def figures(tractor, speed=None, standstill=0.01):
    """tractor_coop_vehicle's JSON for `tractor` (an id or a config file): the vehicle parameters in
    SI units; with `speed` (m/s) also stop_time (s from a zero command taking effect until the speed
    is <= standstill), ecu_stop_time (s for the ECU's emergency stop to standstill) and
    stopping_distance (m)."""
    exe = tool("tractor_coop_core", "tractor_coop_vehicle")
    if not exe:
        raise RuntimeError("tractor_coop_vehicle (tractor_coop_core) not built")
    cmd = [exe, "--tractor", config_path(tractor)]
    if speed is not None:
        cmd += ["--speed", repr(float(speed)), "--standstill", repr(float(standstill))]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return json.loads(p.stdout)


def stop_time(tractor, speed, standstill):
    """s for the plant's speed to fall from |speed| to `standstill` once a zero speed command takes
    effect (after the dead time); 0 when it is there already."""
    v = abs(speed)
    return figures(tractor, v, standstill)["stop_time"] if v > standstill else 0.0


def ecu_stop_time(tractor, speed):
    """s for the ECU's emergency stop (max_decel, no dead time) to bring |speed| to standstill."""
    v = abs(speed)
    return figures(tractor, v)["ecu_stop_time"] if v > 0.0 else 0.0
