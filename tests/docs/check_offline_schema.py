#!/usr/bin/env python3
"""The etde-offline JSON Lines against docs/schemas/offline-report.schema.json and
docs/conventions.md ("Offline results"), with a third-party validator (Debian python3-jsonschema).

1. The schema is a valid draft 2020-12 schema; every object in it lists all its properties as
   required and allows no others (every key is always present).
2. The keys the document's table lists (`frame`, `pose.d_max`, `elbow.theta_deg`, ...) are
   exactly the schema's, in the same order.
3. etde-sim renders a short run of the prototype pipeline (straight pipe, the elbow, the tee)
   and etde-offline runs on it; its stdout must be one line per frame of frames.csv, in frame
   order, each line a JSON object without duplicate keys, valid under the schema, with the keys
   in the documented order; the run must exercise straight, elbow and tee lines with estimates
   and a frame whose pose fit failed (inside the elbow).
4. The validator must reject each of a set of lines that break the contract, made from real
   lines, so the check above can fail.

Usage: check_offline_schema.py --sim ETDE_SIM --offline ETDE_OFFLINE --source-dir DIR
"""

import argparse
import copy
import csv
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    import jsonschema
except ImportError:
    sys.exit("check_offline_schema: the Python module jsonschema is missing; install the Debian "
             "package python3-jsonschema (tools/etde setup does)")

FAILURES = []


def fail(what):
    FAILURES.append(what)
    print("FAIL: " + what)


def resolve(schema, node):
    """Follows a local $ref."""
    while "$ref" in node:
        ref = node["$ref"]
        assert ref.startswith("#/"), ref
        node = schema
        for part in ref[2:].split("/"):
            node = node[part]
    return node


def object_branch(schema, node):
    """The object alternative of a property (itself, its oneOf/anyOf object branch, or the items
    of an array of objects: `tracks.id` names the key of every element)."""
    node = resolve(schema, node)
    if node.get("type") == "object":
        return node
    if node.get("type") == "array" and "items" in node:
        return object_branch(schema, node["items"])
    for alt in node.get("oneOf", []) + node.get("anyOf", []):
        alt = resolve(schema, alt)
        if alt.get("type") == "object":
            return alt
    return None


def schema_keys(schema, node=None, prefix=""):
    """Key paths in document order: 'frame', 'pose', 'pose.d_max', ..."""
    node = schema if node is None else node
    keys = []
    for key in node["required"]:
        path = prefix + key
        keys.append(path)
        sub = object_branch(schema, node["properties"][key])
        if sub is not None:
            keys += schema_keys(schema, sub, path + ".")
    return keys


def check_objects_closed(schema, node, where):
    node = resolve(schema, node)
    if node.get("type") == "object":
        if list(node.get("properties", {})) != node.get("required"):
            fail(f"{where}: 'required' must list every property, in order")
        if node.get("additionalProperties") is not False:
            fail(f"{where}: additionalProperties must be false")
        for key, sub in node.get("properties", {}).items():
            check_objects_closed(schema, sub, f"{where}.{key}")
    if node.get("type") == "array" and "items" in node:
        check_objects_closed(schema, node["items"], f"{where}[]")
    for alt in node.get("oneOf", []) + node.get("anyOf", []):
        if "$ref" in alt:
            check_objects_closed(schema, alt, where)


def document_keys(doc_text):
    """Backticked key paths in the first column of the table in "Offline results", in order."""
    section = re.search(r"^## Offline results.*?(?=^## )", doc_text, re.S | re.M)
    if not section:
        fail("docs/conventions.md has no '## Offline results' section")
        return []
    keys = []
    for line in section.group(0).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.lstrip().startswith("|") and cells and cells[0].startswith("`"):
            keys += re.findall(r"`([a-z_.]+)`", cells[0])
    return keys


def ordered(path_keys, prefix):
    return [k[len(prefix):] for k in path_keys
            if k.startswith(prefix) and "." not in k[len(prefix):]]


def no_duplicates(pairs):
    seen = {}
    for key, value in pairs:
        if key in seen:
            raise ValueError(f"duplicate key '{key}'")
        seen[key] = value
    return seen


def run(cmd):
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"check_offline_schema: {' '.join(map(str, cmd))} exited {result.returncode}:\n"
                 f"{result.stderr[-2000:]}")
    return result


def mutations(lines_by_type):
    """(what, line) pairs that break the contract, each from a real line."""
    straight, elbow, tee = (lines_by_type[t] for t in ("straight", "elbow", "tee"))
    out = []

    def mutate(what, base, change):
        line = copy.deepcopy(base)
        change(line)
        out.append((what, line))

    mutate("a top-level key missing", tee, lambda j: j.pop("tee"))
    mutate("an extra top-level key", straight, lambda j: j.update(confidence=0.9))
    mutate("an unknown pipe_type", straight, lambda j: j.update(pipe_type="bend"))
    mutate("frame negative", straight, lambda j: j.update(frame=-1))
    mutate("frame not an integer", straight, lambda j: j.update(frame=1.5))
    mutate("odometer_m as text", straight, lambda j: j.update(odometer_m="4.6"))
    mutate("straight with an elbow object", straight,
           lambda j: j.update(elbow=copy.deepcopy(elbow["elbow"])))
    mutate("elbow without its object", elbow, lambda j: j.update(elbow=None))
    mutate("elbow with a tee object too", elbow,
           lambda j: j.update(tee=copy.deepcopy(tee["tee"])))
    mutate("tee with its object under 'elbow'", tee,
           lambda j: j.update(elbow=j["tee"], tee=None))
    # An elbow line has a trusted pose (seven numbers) to break.
    mutate("pose partly null", elbow, lambda j: j["pose"].update(d_max=None))
    mutate("pose key missing", elbow, lambda j: j["pose"].pop("dz"))
    mutate("pose angle as text", elbow, lambda j: j["pose"].update(roll_deg="0.1"))
    mutate("pose pitch beyond 90°", elbow, lambda j: j["pose"].update(pitch_deg=91.0))
    mutate("pose diameter zero", elbow, lambda j: j["pose"].update(d_min=0))
    mutate("theta_deg = -180 (the range is (-180, 180])", elbow,
           lambda j: j["elbow"].update(theta_deg=-180))
    mutate("theta_deg beyond 180", tee, lambda j: j["tee"].update(theta_deg=181.0))
    mutate("radius_m zero", tee, lambda j: j["tee"].update(radius_m=0))
    mutate("feature key missing", elbow, lambda j: j["elbow"].pop("length_m"))
    mutate("extra feature key", tee, lambda j: j["tee"].update(branch="right"))
    mutate("distance_m as text", elbow, lambda j: j["elbow"].update(distance_m="1.5"))
    mutate("tracks missing", straight, lambda j: j.pop("tracks"))
    mutate("tracks not an array", straight, lambda j: j.update(tracks={}))
    # A line with a track: the last one seen (every frame after the first detection has one).
    tracked = copy.deepcopy(next(l for l in (tee, elbow) if l["tracks"]))
    mutate("a track with an unknown status", tracked,
           lambda j: j["tracks"][0].update(status="lost"))
    mutate("a track with an unknown kind", tracked, lambda j: j["tracks"][0].update(kind="bend"))
    mutate("a track id 0", tracked, lambda j: j["tracks"][0].update(id=0))
    mutate("a track key missing", tracked, lambda j: j["tracks"][0].pop("distance_sigma_m"))
    mutate("an extra track key", tracked, lambda j: j["tracks"][0].update(score=1))
    mutate("a negative sigma", tracked, lambda j: j["tracks"][0].update(theta_sigma_deg=-1.0))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sim", required=True)
    parser.add_argument("--offline", required=True)
    parser.add_argument("--source-dir", required=True, type=Path)
    args = parser.parse_args()
    src = args.source_dir
    schema_file = src / "docs/schemas/offline-report.schema.json"
    doc_file = src / "docs/conventions.md"

    # 1. The schema itself.
    schema = json.loads(schema_file.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    check_objects_closed(schema, schema, "(root)")

    # 2. The document against the schema.
    doc_keys = document_keys(doc_file.read_text(encoding="utf-8"))
    keys = schema_keys(schema)
    missing = [k for k in keys if k not in doc_keys]
    extra = [k for k in doc_keys if k not in keys]
    if missing or extra or len(doc_keys) != len(set(doc_keys)):
        fail(f"docs/conventions.md and the schema list different keys: not in the document "
             f"{missing}, not in the schema {extra}, document {doc_keys}")
    for prefix in ("", "pose.", "elbow.", "tee.", "tracks."):
        if ordered(doc_keys, prefix) != ordered(keys, prefix):
            fail(f"keys of '{prefix or '(root)'}' in a different order: document "
                 f"{ordered(doc_keys, prefix)}, schema {ordered(keys, prefix)}")
    top_order = ordered(keys, "")
    pose_order = ordered(keys, "pose.")
    feature_order = ordered(keys, "elbow.")
    track_order = ordered(keys, "tracks.")
    if feature_order != ordered(keys, "tee."):
        fail("elbow and tee objects must have the same keys")
    if not FAILURES:
        print(f"schema and document agree on {len(keys)} keys and their order")

    # 3. The real program on a simulated recording.
    scratch = Path(tempfile.mkdtemp(prefix="etde_docs_schema_"))
    try:
        recording = scratch / "prototype"
        # The prototype (§6.1): S_E at station 6.0 m, O_T at 13.34 m; one frame every 0.5 m.
        run([args.sim, str(src / "config" / "scenarios" / "prototype.yaml"), str(recording),
             "--from", "3.5", "--to", "13.5", "--rate", "1", "--seed", "3", "--quiet"])
        with open(recording / "frames.csv", newline="") as f:
            indices = [int(row["index"]) for row in csv.DictReader(f)]
        result = run([args.offline, str(recording), "--quiet"])
    finally:
        shutil.rmtree(scratch, ignore_errors=True)

    text = result.stdout
    if not text.endswith("\n"):
        fail("stdout does not end with a newline")
    lines = text.splitlines()
    if len(lines) != len(indices):
        fail(f"{len(lines)} lines on stdout for {len(indices)} frames")
    by_type = {}
    for number, raw in enumerate(lines, 1):
        try:
            line = json.loads(raw, object_pairs_hook=no_duplicates)
        except ValueError as e:
            fail(f"line {number} is not one JSON object: {e}: {raw[:200]}")
            continue
        errors = sorted(validator.iter_errors(line), key=lambda e: list(e.absolute_path))
        for e in errors:
            fail(f"line {number}: {'/'.join(map(str, e.absolute_path)) or '(root)'}: "
                 f"{e.message}")
        if not isinstance(line, dict):
            continue
        if list(line) != top_order:
            fail(f"line {number}: keys {list(line)}, expected {top_order}")
        if isinstance(line.get("pose"), dict) and list(line["pose"]) != pose_order:
            fail(f"line {number}: pose keys {list(line['pose'])}, expected {pose_order}")
        for kind in ("elbow", "tee"):
            if isinstance(line.get(kind), dict) and list(line[kind]) != feature_order:
                fail(f"line {number}: {kind} keys {list(line[kind])}, expected {feature_order}")
        for track in line.get("tracks") or []:
            if isinstance(track, dict) and list(track) != track_order:
                fail(f"line {number}: track keys {list(track)}, expected {track_order}")
        if number <= len(indices) and line.get("frame") != indices[number - 1]:
            fail(f"line {number}: frame {line.get('frame')}, frames.csv row says "
                 f"{indices[number - 1]}")
        kind = line.get("pipe_type")
        # Keep, per class, the line with the most known values, for the mutations below.
        known = sum(v is not None for v in (line.get(kind) or {}).values())
        if kind not in by_type or known > by_type[kind][0]:
            by_type[kind] = (known, line)
    print(f"{len(lines)} lines from etde-offline: "
          + ", ".join(f"{k}: best with {v[0]} known" for k, v in sorted(by_type.items())))
    for kind in ("straight", "elbow", "tee"):
        if kind not in by_type:
            fail(f"no '{kind}' line: the recording does not exercise the schema's {kind} branch")
        elif kind != "straight" and by_type[kind][0] == 0:
            fail(f"no '{kind}' line with an estimate")
    if not any(json.loads(raw).get("tracks") for raw in lines):
        fail("no line with a track: the schema's track items are not exercised")
    if not any(json.loads(raw)["pose"]["d_max"] is None for raw in lines):
        fail("no line with a failed pose fit: the schema's null-pose branch is not exercised")
    if FAILURES:
        return 1

    # 4. The validator must reject lines that break the contract.
    lines_by_type = {k: v[1] for k, v in by_type.items()}
    for kind, line in lines_by_type.items():
        if not validator.is_valid(line):
            fail(f"the real {kind} line used for the mutations is rejected")
    cases = mutations(lines_by_type)
    for what, line in cases:
        if validator.is_valid(line):
            fail(f"the schema accepts a line with {what}: {json.dumps(line)}")
    if FAILURES:
        return 1
    print(f"the schema rejects all {len(cases)} contract-breaking lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
