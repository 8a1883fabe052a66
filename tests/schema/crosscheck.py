#!/usr/bin/python3
"""Shows that schemas/ and pipegrasp's loader agree: every document accepted or rejected by
the loader's schema check is accepted or rejected alike by python3-jsonschema (an independent
implementation of JSON Schema 2020-12) reading the same schema files.

The documents are the shipped inputs in jobs/ and, for each, every single-field mutation: the
field removed, replaced by a string, a negative number, zero, a large number, a list, a
mapping; plus an unknown field added to every mapping. Documents are written as JSON (a subset
of YAML) so that both sides read exactly the same values.

usage: crosscheck.py SCHEMA_CHECK_BINARY SOURCE_DIR
"""
import copy
import glob
import json
import os
import subprocess
import sys
import tempfile

import jsonschema
import yaml


def load_schemas(schema_dir):
    store = {}
    for path in glob.glob(os.path.join(schema_dir, "*.schema.yaml")):
        with open(path) as f:
            schema = yaml.safe_load(f)
        store[os.path.basename(path)] = schema
    return store


def validator_for(name, store):
    schema = store[name + ".schema.yaml"]
    resolver = jsonschema.RefResolver(base_uri=schema["$id"], referrer=schema, store=store)
    return jsonschema.Draft202012Validator(schema, resolver=resolver)


def mutations(doc):
    """Yields (description, document) for single-field changes of doc."""
    replacements = [("a string", "x"), ("-1", -1), ("0", 0), ("1e7", 1e7), ("[]", []),
                    ("{}", {}), ("true", True), ("[1, 2, 3]", [1, 2, 3])]

    def walk(node, path):
        if isinstance(node, dict):
            yield ".".join(map(str, path + ["<unknown>"])), lambda d, p=path: get_at(d, p).update(zz_unknown=1)
            for key in list(node):
                sub = path + [key]
                yield ".".join(map(str, sub)) + " removed", lambda d, p=sub: remove_at(d, p)
                for label, value in replacements:
                    yield ".".join(map(str, sub)) + " = " + label, lambda d, p=sub, v=value: set_at(d, p, v)
                yield from walk(node[key], sub)
        elif isinstance(node, list):
            for i, item in enumerate(node[:3]):
                sub = path + [i]
                yield ".".join(map(str, sub)) + " removed", lambda d, p=sub: remove_at(d, p)
                for label, value in replacements:
                    yield ".".join(map(str, sub)) + " = " + label, lambda d, p=sub, v=value: set_at(d, p, v)
                yield from walk(item, sub)

    for label, change in walk(doc, []):
        mutated = copy.deepcopy(doc)
        change(mutated)
        yield label, mutated


def get_at(doc, path):
    for key in path:
        doc = doc[key]
    return doc


def set_at(doc, path, value):
    if not path:
        doc.clear()
        doc.update(value)
        return
    get_at(doc, path[:-1])[path[-1]] = value


def remove_at(doc, path):
    parent = get_at(doc, path[:-1])
    del parent[path[-1]]


def main():
    binary, source_dir = sys.argv[1], sys.argv[2]
    store = load_schemas(os.path.join(source_dir, "schemas"))
    inputs = {
        "order": sorted(glob.glob(os.path.join(source_dir, "jobs", "*.yaml")) +
                        glob.glob(os.path.join(source_dir, "jobs", "nightly", "**", "*.yaml"), recursive=True)),
        "cell": sorted(glob.glob(os.path.join(source_dir, "jobs", "cells", "*.yaml"))),
        "robot": sorted(glob.glob(os.path.join(source_dir, "jobs", "robots", "*.yaml"))),
    }
    total = disagreements = 0
    verdicts = {"valid": 0, "invalid": 0}
    with tempfile.TemporaryDirectory() as tmp:
        for schema_name, files in inputs.items():
            if schema_name + ".schema.yaml" not in store:
                continue
            validator = validator_for(schema_name, store)
            for source in files:
                with open(source) as f:
                    base = yaml.safe_load(f)
                if not isinstance(base, dict) or (schema_name == "order" and "pipe" not in base):
                    continue  # deliberately invalid orders in a batch are checked elsewhere
                cases = [("as shipped", base)] + list(mutations(base))
                paths = []
                for i, (_, doc) in enumerate(cases):
                    path = os.path.join(tmp, f"case{i}.json")
                    with open(path, "w") as f:
                        json.dump(doc, f)
                    paths.append(path)
                lines = []
                for start in range(0, len(paths), 500):
                    out = subprocess.run([binary, schema_name] + paths[start:start + 500],
                                         check=True, capture_output=True, text=True).stdout
                    lines += out.splitlines()
                assert len(lines) == len(cases), (len(lines), len(cases))
                for (label, doc), line in zip(cases, lines):
                    ours = line.split(" ", 1)[0]
                    if ours == "unrepresentable":
                        continue
                    theirs = "valid" if validator.is_valid(doc) else "invalid"
                    total += 1
                    verdicts[theirs] += 1
                    if ours != theirs:
                        disagreements += 1
                        print(f"DISAGREE {os.path.relpath(source, source_dir)} [{label}]: "
                              f"pipegrasp {line!r}, jsonschema {theirs}")
    print(f"{total} documents compared ({verdicts['valid']} valid, {verdicts['invalid']} invalid), "
          f"{disagreements} disagreements")
    if total == 0 or disagreements:
        sys.exit(1)


if __name__ == "__main__":
    main()
