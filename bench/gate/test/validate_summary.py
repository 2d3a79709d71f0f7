#!/usr/bin/env python3
"""Validates faultbench summaries against bench/gate/summary.schema.json.

Test-only (needs Debian's python3-jsonschema, see ci/install-deps).

  validate_summary.py SCHEMA --suite FILE...   suite summaries (OUT/summary.json)
  validate_summary.py SCHEMA --run FILE...     per-run summaries (#/$defs/run)
  validate_summary.py SCHEMA --folder OUT...   OUT/summary.json as a suite summary and
                                               every OUT/<case>/<controller>/summary.json
                                               as a run summary

Prints one line per violation, "<file>: <JSON pointer>: <message>", and
exits 1 if any document is invalid or unreadable (a folder without
summary.json included), 2 for bad usage, 0 otherwise.
"""
import json
import pathlib
import sys

import jsonschema


def pointer(path):
    return "/" + "/".join(str(p) for p in path)


def main(argv):
    if len(argv) < 4 or argv[2] not in ("--suite", "--run", "--folder"):
        print(__doc__, file=sys.stderr)
        return 2
    schema = json.loads(pathlib.Path(argv[1]).read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    suite = jsonschema.Draft202012Validator(schema)
    run = jsonschema.Draft202012Validator({"$ref": "#/$defs/run", **{k: v for k, v in schema.items() if k in ("$schema", "$id", "$defs")}})
    documents = []  # (file, validator)
    for arg in argv[3:]:
        if argv[2] == "--suite":
            documents.append((pathlib.Path(arg), suite))
        elif argv[2] == "--run":
            documents.append((pathlib.Path(arg), run))
        else:
            folder = pathlib.Path(arg)
            documents.append((folder / "summary.json", suite))
            documents += [(f, run) for f in sorted(folder.glob("*/*/summary.json"))]
    bad = 0
    for file, validator in documents:
        try:
            document = json.loads(file.read_text())
        except (OSError, ValueError) as e:
            print(f"{file}: cannot read: {e}")
            bad += 1
            continue
        errors = sorted(validator.iter_errors(document), key=lambda e: list(e.absolute_path))
        for e in errors:
            # For "anyOf" (an object or null) name the deepest reason.
            e = jsonschema.exceptions.best_match([e])
            print(f"{file}: {pointer(e.absolute_path)}: {e.message}")
        bad += bool(errors)
    print(f"validate_summary: {len(documents)} documents, {bad} invalid")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
