#!/usr/bin/python3
"""Writes the scenario a simulation run uses: the given scenario file with the launch arguments'
overrides applied (safety model, pass order, spacing) and its file references made absolute, so
every node of the run loads the same job from OUT. Prints OUT (roslaunch <param command=...>).

usage: sim_scenario.py SCENARIO OUT [--safety-model circle|rectangle] [--pass-order adjacent|skipN]
                       [--spacing M] [--single]   (an empty value leaves the scenario's own setting)
--single writes the single-tractor baseline of a formation scenario instead (RT1 alone, `planner`
overlaid with `baseline_planner`, as ScenarioOptions::singleBaseline does for the batch simulator).
"""
import argparse
import os
import sys

import yaml


def fail(msg):
    sys.exit("sim_scenario.py: " + msg)


def resolve(name, base_dir, config_dir):
    if os.path.isabs(name):
        return name
    for d in (base_dir, config_dir):
        p = os.path.join(d, name)
        if os.path.isfile(p):
            return os.path.abspath(p)
    return name  # the loader reports it, naming the key


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--safety-model", default="")
    ap.add_argument("--pass-order", default="")
    ap.add_argument("--spacing", default="")
    ap.add_argument("--single", action="store_true")
    a = ap.parse_args()
    if not os.path.isfile(a.scenario):
        fail(f"scenario {a.scenario}: no such file")
    try:
        with open(a.scenario) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError as e:
        fail(f"scenario {a.scenario}: not YAML: {e}")
    if not isinstance(doc, dict):
        fail(f"scenario {a.scenario}: the root must be a map")
    base_dir = os.path.dirname(os.path.abspath(a.scenario))
    config_dir = os.path.dirname(base_dir)
    if isinstance(doc.get("field"), str):
        doc["field"] = resolve(doc["field"], base_dir, config_dir)
    if isinstance(doc.get("tractors"), dict):
        doc["tractors"] = {k: resolve(v, base_dir, config_dir) if isinstance(v, str) else v
                           for k, v in doc["tractors"].items()}
    if a.safety_model:
        if a.safety_model not in ("circle", "rectangle"):
            fail(f"safety_model = {a.safety_model}: must be circle or rectangle")
        doc.setdefault("cooperation", {})["safety_model"] = a.safety_model
    if a.pass_order:
        planner = doc.setdefault("planner", {})
        if a.pass_order == "adjacent":
            planner["order"] = "adjacent"
            planner.pop("skip", None)
        elif a.pass_order.startswith("skip") and a.pass_order[4:].isdigit() and int(a.pass_order[4:]) >= 1:
            planner["order"] = "skip"
            planner["skip"] = int(a.pass_order[4:])
        else:
            fail(f"pass_order = {a.pass_order}: must be adjacent or skipN (N >= 1)")
    if a.spacing:
        try:
            spacing = float(a.spacing)
        except ValueError:
            fail(f"spacing = {a.spacing}: must be a number (m)")
        doc.setdefault("formation", {})["set_spacing"] = spacing
    if a.single and doc.get("mode", "formation") == "formation":
        planner = dict(doc.get("planner") or {})
        planner.update(doc.pop("baseline_planner", None) or {})
        doc["planner"] = planner
        base_name = str(doc.get("name", "scenario"))
        doc["name"] = base_name + "_single"
        doc["description"] = "single-tractor baseline of " + base_name
        doc["mode"] = "single"
        if isinstance(doc.get("tractors"), dict):
            doc["tractors"] = {"rt1": doc["tractors"].get("rt1")}
        for key in ("formation", "cooperation"):
            doc.pop(key, None)
        if isinstance(doc.get("sim"), dict):
            doc["sim"].pop("baseline", None)
            doc["sim"].pop("park_out", None)
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write(f"# Written by scripts/lib/sim_scenario.py from {os.path.abspath(a.scenario)}\n")
        yaml.safe_dump(doc, f, sort_keys=False)
    os.replace(tmp, a.out)
    print(os.path.abspath(a.out), end="")


if __name__ == "__main__":
    main()
