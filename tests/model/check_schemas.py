#!/usr/bin/env python3
"""The JSON Schemas under data/schema/ accept every bundled example and every
document coba itself writes (an instance with its defaults made explicit, an
allocation), and reject documents with a wrong shape.

usage: check_schemas.py SOURCE_DIR COBA_EXE SCRATCH_DIR
"""
import glob
import json
import os
import subprocess
import sys

import jsonschema

source, coba, scratch = sys.argv[1:4]
os.makedirs(scratch, exist_ok=True)
with open(os.path.join(source, "data/schema/instance.schema.json")) as f:
    instance_schema = json.load(f)
with open(os.path.join(source, "data/schema/allocation.schema.json")) as f:
    allocation_schema = json.load(f)
jsonschema.Draft202012Validator.check_schema(instance_schema)
jsonschema.Draft202012Validator.check_schema(allocation_schema)

failures = []


def check(path, schema, should_pass=True):
    with open(path) as f:
        doc = json.load(f)
    errors = list(jsonschema.Draft202012Validator(schema).iter_errors(doc))
    if should_pass and errors:
        failures.append(f"{path}: rejected: {errors[0].message} at /{'/'.join(map(str, errors[0].path))}")
    if not should_pass and not errors:
        failures.append(f"{path}: accepted, expected a schema error")


for path in sorted(glob.glob(os.path.join(source, "data/examples/*/*.json"))):
    if os.path.basename(path) == "instance.json":
        check(path, instance_schema)
        expanded = os.path.join(scratch, os.path.basename(os.path.dirname(path)) + "-expanded.json")
        # coba check exits 1 for an inconsistent tree, but still writes the instance.
        subprocess.run([coba, "check", path, "--expand", expanded], stdout=subprocess.DEVNULL, check=False)
        check(expanded, instance_schema)
    else:
        check(path, allocation_schema)

wrong_shapes = {
    "instance-missing-tree.json": ({"types": [], "robots": [], "auction": {"auctioneer": "a"}}, instance_schema),
    "instance-typo.json": ({"types": [], "robots": [], "tree": {"root": "x", "nodes": []},
                            "auction": {"auctioneer": "a"}, "bidz": []}, instance_schema),
    "allocation-both-winners.json": ({"awards": [{"node": "a", "robot": "r", "reserve": True, "start": 0}]},
                                     allocation_schema),
    "allocation-no-start.json": ({"awards": [{"node": "a", "robot": "r"}]}, allocation_schema),
    # Ids are one token of the line formats: no whitespace, no control characters.
    "instance-node-id-space.json": ({"types": [{"id": "t"}], "robots": [{"id": "a", "type": "t"}],
                                     "tree": {"root": "x y", "nodes": [{"id": "x y", "kind": "LEAF", "location": [0, 0], "capable": ["t"],
                                                                        "duration": 1}]},
                                     "auction": {"auctioneer": "a"}}, instance_schema),
    "instance-robot-id-newline.json": ({"types": [{"id": "t"}], "robots": [{"id": "a\nb", "type": "t"}],
                                        "tree": {"root": "x", "nodes": []}, "auction": {"auctioneer": "a\nb"}},
                                       instance_schema),
    "allocation-node-id-tab.json": ({"awards": [{"node": "a\tb", "robot": "r", "start": 0}]}, allocation_schema),
}
# ... and anything else is fine: UTF-8, punctuation.
unusual = {"types": [{"id": "t"}], "robots": [{"id": "Ω-1", "type": "t"}],
           "tree": {"root": "タスク#1", "nodes": [{"id": "タスク#1", "kind": "LEAF", "location": [0, 0], "capable": ["t"], "duration": 1}]},
           "auction": {"auctioneer": "Ω-1"}}
with open(os.path.join(scratch, "instance-unusual-ids.json"), "w") as f:
    json.dump(unusual, f)
check(os.path.join(scratch, "instance-unusual-ids.json"), instance_schema)
for name, (doc, schema) in wrong_shapes.items():
    path = os.path.join(scratch, name)
    with open(path, "w") as f:
        json.dump(doc, f)
    check(path, schema, should_pass=False)

for line in failures:
    print(line)
sys.exit(1 if failures else 0)
