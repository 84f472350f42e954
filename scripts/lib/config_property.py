"""Property test of the config readers: every numeric key of every config kind, given a hostile or
edge value, must end either refused (exit 2, the message naming the key and a file) or in a
completed run without collision (exit 0). Never a signal, a hang, bad_alloc or the time limit.

Keys: every numeric scalar (and every number in a list, as `key[i]`) of the shipped files under
config/scenarios (kind "scenario"), config/fields ("field") and config/tractors ("tractor"), so a
key added to a shipped file is covered without editing this module. Ranges: printed by the C++
itself (`tractor_coop_batch --print-ranges`: the ranges the readers checked while loading the
base scenario), so the edges tested are the ones the code enforces.

Also the strict parsing: `--skip` / `--seed` values that are negative, wrap, or carry other
characters, and files with a key that is a list, a key given twice (top level and nested) or no
content, each to both tools: all must be refused naming the option or key.

Values per key: 0, -1, 1e-300, 1e300, NaN, inf, and each edge of the key's range times 0.99 and
1.01 (an edge of 0: +-1 % of the range's width; integer keys: the edge +-1). Each value goes to
tractor_coop_batch on the short base scenarios (test_short_pair, test_short_single), and to
tractor_coop_plan on a field file for the planning keys (field.*, planner.*).
"""

import concurrent.futures
import copy
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

import yaml

from fault_harness import Report, tool

HANG_S = 10.0
BASES = ("test_short_pair", "test_short_single")
# Keys whose value is text or a flag, never a number, though YAML may read one as a number.
NOT_NUMERIC = {"name", "description", "id"}

OK_REFUSED = "refused, key named"
OK_COMPLETED = "completed, no collision"
BAD_UNNAMED = "refused, key not named"
BAD_NO_FILE = "refused, no file named"
BAD_ACCEPTED_OUTSIDE = "outside its range, taken"
BAD_FAILED_RUN = "run failed (exit 1)"
BAD_COLLISION = "collision"
BAD_SIGNAL = "signal"
BAD_HANG = "hang"
BAD_ALLOC = "bad_alloc"
BAD_TIME_LIMIT = "time limit"
BAD_EXCEPTION = "unexpected exception"
BAD_OTHER = "other exit"
OUTCOMES = [OK_REFUSED, OK_COMPLETED, BAD_UNNAMED, BAD_NO_FILE, BAD_ACCEPTED_OUTSIDE, BAD_FAILED_RUN, BAD_COLLISION,
            BAD_SIGNAL, BAD_HANG, BAD_ALLOC, BAD_TIME_LIMIT, BAD_EXCEPTION, BAD_OTHER]


def numeric_keys(node, path=""):
    """(dotted key, value) of every number in a loaded YAML tree (lists as key[i])."""
    out = []
    if isinstance(node, dict):
        for k, v in node.items():
            if k in NOT_NUMERIC:
                continue
            out += numeric_keys(v, k if not path else path + "." + k)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += numeric_keys(v, "%s[%d]" % (path, i))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        out.append((path, node))
    return out


def split_key(key):
    """"a.b[2].c" -> ["a", "b", 2, "c"]."""
    parts = []
    for token in key.split("."):
        m = re.fullmatch(r"([^\[]+)((?:\[\d+\])*)", token)
        parts.append(m.group(1))
        parts += [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]
    return parts


def has_key(doc, key):
    node = doc
    for p in split_key(key):
        if isinstance(p, int):
            if not isinstance(node, list) or p >= len(node):
                return False
        elif not isinstance(node, dict) or p not in node:
            return False
        node = node[p]
    return True


def set_key(doc, key, value):
    """Sets `key` in doc, creating maps on the way."""
    parts = split_key(key)
    node = doc
    for p in parts[:-1]:
        if isinstance(p, int):
            node = node[p]
        else:
            if not isinstance(node.get(p), (dict, list)):
                node[p] = {}
            node = node[p]
    node[parts[-1]] = value


def load(path):
    with open(path) as f:
        return yaml.safe_load(f)


def shipped_keys(repo):
    """{kind: {key: [files that hold it]}} from the shipped config files."""
    kinds = {"scenario": "scenarios", "field": "fields", "tractor": "tractors"}
    out = {}
    for kind, sub in kinds.items():
        d = os.path.join(repo, "config", sub)
        keys = {}
        for name in sorted(os.listdir(d)):
            if name.endswith(".yaml"):
                for key, _ in numeric_keys(load(os.path.join(d, name))):
                    keys.setdefault(key, []).append(os.path.join(d, name))
        out[kind] = keys
    return out


def print_ranges(batch, scenario, config_dir):
    """{key: (lo, hi, integer)} the C++ checked while loading `scenario` (intersected over files)."""
    p = subprocess.run([batch, "--scenario", scenario, "--config-dir", config_dir, "--print-ranges"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
    if p.returncode != 0:
        raise RuntimeError("--print-ranges of %s failed: %s" % (scenario, p.stderr.strip()))
    out = {}
    for line in p.stdout.splitlines():
        _, key, lo, hi, kind = line.split("\t")
        lo, hi = float(lo), float(hi)
        if key in out:
            lo, hi = max(lo, out[key][0]), min(hi, out[key][1])
        out[key] = (lo, hi, kind == "int")
    return out


def edge_values(lo, hi, integer):
    """Each edge +-1 % (see the module doc), as (value, inside the range)."""
    vals = []
    for edge in (lo, hi):
        if integer:
            cand = [edge - 1, edge + 1]
        elif edge == 0:
            step = 0.01 * (hi - lo)
            cand = [edge - step, edge + step]
        else:
            cand = [edge * 0.99, edge * 1.01]
        for v in cand:
            v = int(v) if integer else v
            vals.append((v, lo <= v <= hi))
    return vals


def hostile_values():
    return [0, -1, 1e-300, 1e300, float("nan"), float("inf")]


def range_of(ranges, key):
    """The checked range of a file key (the readers name a key by its path in its own file)."""
    return ranges.get(key)


class Case:
    """One run: a tool on a written config with key = value."""

    def __init__(self, tool_name, base, kind, key, value, inside, argv, files, out_dir):
        self.tool_name, self.base, self.kind, self.key, self.value = tool_name, base, kind, key, value
        self.inside = inside  # True / False against the printed range, None when no range applies
        self.argv, self.files, self.out_dir = argv, files, out_dir
        self.outcome, self.detail, self.seconds = None, "", 0.0

    def label(self):
        return "%s %s %s=%s" % (self.tool_name, self.base, self.key, value_text(self.value))


def value_text(v):
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return "%.6g" % v
    return str(v)


def names_of(key):
    """What counts as naming `key` in a message: the key itself, or for a number inside a list
    (field.vertices[2].x, gnss.antenna_offset[1]) also the list it belongs to: a polygon refused
    as self-intersecting or a swath count made odd is a fault of the vertex list as a whole."""
    names = [key]
    m = re.match(r"(.*?)\[\d+\]", key)
    if m:
        names.append(m.group(1))
    return names


def classify(case, rc, out, err):
    text = out + err
    if rc is None:
        return BAD_HANG, "no exit after %.0f s" % HANG_S
    if rc < 0:
        return BAD_SIGNAL, "signal %d: %s" % (-rc, err.strip()[-300:])
    if "bad_alloc" in text:
        return BAD_ALLOC, err.strip()[-300:]
    if rc == 2:
        first = err.strip().splitlines()[0] if err.strip() else ""
        if ": error: " in first:
            return BAD_EXCEPTION, first
        if not any(name in first for name in names_of(case.key)):
            return BAD_UNNAMED, first
        if case.files and not any(f in first for f in case.files):
            return BAD_NO_FILE, first
        return OK_REFUSED, first
    if rc == 0:
        if case.inside is False:
            return BAD_ACCEPTED_OUTSIDE, "a value outside its range (or a malformed file) was taken"
        if case.tool_name == "batch":
            try:
                with open(os.path.join(case.out_dir, "metrics.json")) as f:
                    m = json.load(f)
            except (OSError, ValueError) as e:
                return BAD_OTHER, "exit 0 without metrics.json: %s" % e
            if m.get("collision"):
                return BAD_COLLISION, "metrics.json: collision (min zone %s m)" % m.get("min_zone_distance")
        return OK_COMPLETED, ""
    if rc == 1:
        line = (out.strip().splitlines() or [""])[-1]
        m = {}
        try:
            with open(os.path.join(case.out_dir, "metrics.json")) as f:
                m = json.load(f)
        except (OSError, ValueError):
            pass
        why = [w for w, flag in (("collision", m.get("collision")), ("deadlock", m.get("deadlock")),
                                 ("zone limit violated while both moved", m.get("limit_violated_moving")),
                                 ("coverage", m.get("coverage_ok") is False)) if flag]
        line = "%s [%s]" % (line, ", ".join(why) or "see metrics.json")
        if "time limit" in text:
            return BAD_TIME_LIMIT, line
        if m.get("collision"):
            return BAD_COLLISION, line
        return BAD_FAILED_RUN, line
    return BAD_OTHER, "exit %d: %s" % (rc, err.strip()[-300:])


def run_case(case):
    t0 = time.monotonic()
    try:
        p = subprocess.run(case.argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=HANG_S)
        rc, out, err = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        rc, out, err = None, str(e.stdout or ""), str(e.stderr or "")
    case.seconds = time.monotonic() - t0
    case.outcome, case.detail = classify(case, rc, out, err)
    return case


def dump(doc, path):
    with open(path, "w") as f:
        yaml.safe_dump(doc, f, default_flow_style=None, sort_keys=False)


class Builder:
    """Writes the variant files of every case into one temporary directory."""

    def __init__(self, repo, batch, plan, tmp):
        self.repo, self.batch, self.plan, self.tmp = repo, batch, plan, tmp
        self.config_dir = os.path.join(repo, "config")
        self.n = 0
        self.bases = {b: load(os.path.join(self.config_dir, "scenarios", b + ".yaml")) for b in BASES}
        # Tractor files absolute, so a variant can live anywhere.
        for doc in self.bases.values():
            for tid, rel in list(doc["tractors"].items()):
                doc["tractors"][tid] = os.path.join(self.config_dir, rel)

    def new_dir(self):
        self.n += 1
        d = os.path.join(self.tmp, "c%05d" % self.n)
        os.makedirs(d)
        return d

    def batch_case(self, base, kind, key, value, inside, holder_files):
        d = self.new_dir()
        doc = copy.deepcopy(self.bases[base])
        scenario = os.path.join(d, "scenario.yaml")
        files = [scenario]
        if kind == "tractor":
            # The first shipped tractor file that holds the key and that this base uses.
            used = {os.path.realpath(p): tid for tid, p in doc["tractors"].items()}
            target = next((f for f in holder_files if os.path.realpath(f) in used), None)
            if target is None:
                return None
            tdoc = load(target)
            set_key(tdoc, key, value)
            tfile = os.path.join(d, os.path.basename(target))
            dump(tdoc, tfile)
            doc["tractors"][used[os.path.realpath(target)]] = tfile
            files.append(tfile)
        elif kind == "field" and key.startswith("field.") and not has_key(doc, key):
            # A key of another field shape (polygon): the base on that shipped field.
            holder = load(holder_files[0])
            doc["field"] = holder["field"]
            set_key(doc, key, value)
        else:
            set_key(doc, key, value)
        dump(doc, scenario)
        out = os.path.join(d, "out")
        return (scenario, files, out, [self.batch, "--scenario", scenario, "--config-dir", self.config_dir,
                                       "--out", out])

    def plan_case(self, key, value, holder_files):
        """tractor_coop_plan on the first shipped field file with a `field` map (the key's own, when
        it is a field file key) with key = value."""
        fields_dir = os.path.join(self.config_dir, "fields")
        source = next((f for f in holder_files if f.startswith(fields_dir)), os.path.join(fields_dir, "paper.yaml"))
        d = self.new_dir()
        doc = load(source)
        set_key(doc, key, value)
        cfg = os.path.join(d, os.path.basename(source))
        dump(doc, cfg)
        return (cfg, [cfg], d, [self.plan, cfg, "--png", os.path.join(d, "plan.png")])


def build_cases(builder, keys, ranges_by_base):
    cases = []
    for kind in ("scenario", "field", "tractor"):
        for key, holders in sorted(keys[kind].items()):
            planning = key.startswith("field.") or key.startswith("planner.")
            for base in BASES:
                if kind == "scenario" and key.split(".")[0] in ("formation", "cooperation", "baseline_planner") \
                        and base == "test_short_single":
                    continue  # formation-only maps: refused in single mode by design, not by range
                rng = range_of(ranges_by_base[base], key)
                values = [(v, None if rng is None else rng[0] <= v <= rng[1] if not math.isnan(v) else False)
                          for v in hostile_values()]
                if rng is not None:
                    values += edge_values(*rng)
                for value, inside in values:
                    made = builder.batch_case(base, kind, key, value, inside, holders)
                    if made is None:
                        continue
                    cfg, files, out, argv = made
                    cases.append(Case("batch", base, kind, key, value, inside, argv, files, out))
            if planning:
                rng = range_of(ranges_by_base[BASES[0]], key)
                values = [(v, None) for v in hostile_values()]
                if rng is not None:
                    # The plan tool knows no tractor: a speed cap from the tractors is no edge of its own.
                    values += [(v, None if key.endswith("_kmh") else inside) for v, inside in edge_values(*rng)]
                for value, inside in values:
                    cfg, files, out, argv = builder.plan_case(key, value, holders)
                    cases.append(Case("plan", "field file", kind, key, value, inside, argv, files, out))
    return cases


def strict_parsing_cases(builder):
    """The command-line integers and the YAML structure: each must end in exit 2 naming the
    option or key (and the file, for a file)."""
    cases = []
    pair = os.path.join(builder.config_dir, "scenarios", "test_short_pair.yaml")
    paper = os.path.join(builder.config_dir, "fields", "paper.yaml")
    for value in ("-1", "4294967297", "3x", "+2", ""):
        d = builder.new_dir()
        cases.append(Case("plan", "cli", "cli", "--skip", value, False,
                          [builder.plan, paper, "--skip", value, "--png", os.path.join(d, "p.png")], [], d))
    for value in ("99999999999999999999999", "-1", "1e3"):
        d = builder.new_dir()
        cases.append(Case("batch", "cli", "cli", "--seed", value, False,
                          [builder.batch, "--scenario", pair, "--out", d, "--seed", value], [], d))
    with open(pair) as f:
        text = f.read()
    variants = {
        "a key that is a list": (text + "? [a, b]\n: 1\n", "[a, b]"),
        "a key given twice": (text + "name: again\n", "name = <duplicate key>"),
        "a nested key given twice": (text.replace("sim: {seed: 5}", "sim: {seed: 5, seed: 6}"), "sim.seed = <duplicate key>"),
        "an empty file": ("# comments only\n", "is empty"),
    }
    for what, (body, named) in variants.items():
        d = builder.new_dir()
        cfg = os.path.join(d, "scenario.yaml")
        with open(cfg, "w") as f:
            f.write(body)
        argv = [builder.batch, "--scenario", cfg, "--config-dir", builder.config_dir, "--out", os.path.join(d, "out")]
        cases.append(Case("batch", "yaml", "yaml", named, what, False, argv, [cfg], d))
        field = os.path.join(d, "field.yaml")
        with open(field, "w") as f:
            f.write("field: {type: rectangle, row_length: 40.0, swaths: 4, swath_width: 2.2, headland_depth: 7.0}\n" +
                    ("planner: {skip: 1, skip: 2}\n" if "twice" in what else "? [a, b]\n: 1\n" if "list" in what else ""))
        if "empty" in what:
            open(field, "w").close()
        named_plan = "planner.skip = <duplicate key>" if "twice" in what else named
        cases.append(Case("plan", "yaml", "yaml", named_plan, what, False,
                          [builder.plan, field, "--png", os.path.join(d, "p.png")], [field], d))
    return cases


def main(argv):
    out_file, repo = argv[1], argv[2]
    report = Report("config_property_test", out_file)
    batch, plan = tool("tractor_coop_core", "tractor_coop_batch"), tool("tractor_coop_core", "tractor_coop_plan")
    if not batch or not plan:
        report.check("setup", False, "tractor_coop_batch or tractor_coop_plan is not built")
        report.write()
        return 1
    tmp = tempfile.mkdtemp(prefix="tcoop_cfgprop.")
    t0 = time.monotonic()
    keys = shipped_keys(repo)
    ranges_by_base = {b: print_ranges(batch, os.path.join(repo, "config", "scenarios", b + ".yaml"),
                                      os.path.join(repo, "config")) for b in BASES}
    builder = Builder(repo, batch, plan, tmp)
    cases = build_cases(builder, keys, ranges_by_base) + strict_parsing_cases(builder)
    print("config_property_test: %d keys (%s), %d runs, 2 workers" % (
        sum(len(k) for k in keys.values()), ", ".join("%s %d" % (k, len(v)) for k, v in keys.items()), len(cases)),
        flush=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        done = list(pool.map(run_case, cases))
    wall = time.monotonic() - t0

    counts = {o: 0 for o in OUTCOMES}
    by_key = {}
    for c in done:
        counts[c.outcome] += 1
        by_key.setdefault((c.tool_name, c.kind, c.key), []).append(c)
    print("\n%-28s %6s" % ("outcome", "runs"))
    for o in OUTCOMES:
        print("%-28s %6d" % (o, counts[o]))
    print("%-28s %6d\n" % ("total", len(done)))
    for (tool_name, kind, key), cs in sorted(by_key.items()):
        bad = [c for c in cs if c.outcome not in (OK_REFUSED, OK_COMPLETED)]
        why = "; ".join("%s -> %s: %s" % (c.label(), c.outcome, c.detail) for c in bad)
        report.check("%s %s %s" % (tool_name, kind, key), not bad, why)
    report.measure("runs", len(done), "")
    report.measure("wall_time", wall, "s")
    report.measure("slowest_run", max(c.seconds for c in done), "s")
    for o in OUTCOMES:
        report.measure("outcome " + o, counts[o], "runs")
    report.write()
    keep = os.environ.get("TCOOP_KEEP_TMP")
    if not keep:
        subprocess.run(["rm", "-rf", tmp])
    else:
        print("cases kept in", tmp)
    return 1 if report.failures() else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
