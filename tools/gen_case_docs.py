"""Write docs/cases.md, the case-file reference, from the schema in taichisph/config/case.py.

The schema is the one source of truth: every key, what it takes, its default and its meaning
come from the Spec objects that also check a case. After changing the schema, run

    python tools/gen_case_docs.py           # rewrite docs/cases.md
    python tools/gen_case_docs.py --check   # exit 1 if docs/cases.md is not what it would write
"""
import argparse
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from taichisph.config import case
from taichisph.config import schema

TARGET = os.path.join(ROOT, "docs", "cases.md")

INTRO = """# Case file reference

A case is one YAML file. This page lists every key it may hold, as the schema in
`taichisph/config/case.py` defines it (the page is generated from it by `python tools/gen_case_docs.py`:
edit the schema, not this page). Units are SI; a vector has `dim` entries. A key that is not
listed is an error, and so is a value out of range: `taichisph check case.yaml` reports the key,
the value and what was expected before any work starts. Any key can be set from the command line,
`--set physics.viscosity.alpha=0.02` (list entries by index: `--set geometry.0.name=water`), or
from Python, `taichisph.load_case(path, overrides={"dp": 0.02})`.
"""


def default_text(spec):
    if spec.default is schema.REQUIRED:
        return "required"
    if callable(spec.default):
        return spec.default.__doc__.strip()
    if spec.default is None or spec.default == {}:
        return ""
    return json.dumps(spec.default).replace('"', "")


def cell(text):
    return str(text).replace("|", "\\|")


def rows(spec, path):
    """(key, values, default, meaning) of `spec` at `path` and of every key below it."""
    out = []
    if path:
        out.append((path, spec.describe(), default_text(spec), spec.doc))
    if isinstance(spec, schema.Section):
        for key, sub in spec.fields.items():
            out += rows(sub, f"{path}.{key}" if path else key)
    elif isinstance(spec, schema.ListOf):
        out += rows(spec.item, f"{path}[]")
    elif isinstance(spec, schema.OneOf):
        for key, sub in spec.options.items():
            shape, *below = rows(sub, f"{path}.{key}")
            out += [shape[:2] + ("one shape of these",) + shape[3:], *below]
        for key, sub in spec.extra.items():
            out += rows(sub, f"{path}.{key}")
    elif isinstance(spec, schema.Raw) and spec.then is not None:
        out += rows(spec.then, path)[1:]
    return out


def table(spec, path, title, intro=""):
    """A Markdown table of the keys below `spec` (not of `spec` itself), named from `path`."""
    lines = [f"## {title}", ""]
    if intro:
        lines += [intro, ""]
    lines += ["| key | values | default | meaning |", "|---|---|---|---|"]
    for key, values, default, doc in rows(spec, path)[1 if path else 0:]:
        lines.append(f"| `{key}` | {cell(values)} | {cell(default)} | {cell(doc)} |")
    return lines


def document():
    top = schema.Section({k: v for k, v in case.SCHEMA.fields.items() if k not in ("geometry", "gauges")})
    lines = [INTRO]
    lines += table(top, "", "Top level and sections")
    lines += [""] + table(case.GEOMETRY_ENTRY, "geometry[]", "`geometry`: the bodies",
                          "A list; " + case.GEOMETRY_ENTRY.doc + ". A fluid entry: "
                          + case.FLUID.doc + "; a boundary entry: " + case.BOUNDARY.doc + "; a floating entry: "
                          + case.FLOATING.doc + ".")
    lines += [""] + table(case.GAUGE, "gauges[]", "`gauges`: measurements",
                          "A list; " + case.GAUGE.doc + ".")
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="compare instead of writing")
    args = parser.parse_args(argv)
    text = document()
    if args.check:
        current = open(TARGET).read() if os.path.exists(TARGET) else ""
        if current != text:
            print(f"{TARGET} is stale: run python tools/gen_case_docs.py")
            return 1
        print(f"{TARGET} is current")
        return 0
    os.makedirs(os.path.dirname(TARGET), exist_ok=True)
    with open(TARGET, "w") as f:
        f.write(text)
    print(f"wrote {TARGET}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
