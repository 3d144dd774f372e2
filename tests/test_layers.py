"""The package's parts import only downwards (docs/architecture.md): a module imports modules of
its own part or of parts below it, never above, so that config needs no numerics, the numerics no
driver, and nothing but tests and tools the validation."""
import ast
import os

from conftest import ROOT

LAYERS = ["theory", "geometry", "config", "output", "sph", "bodies", "measure", "parallel", "driver", "validation"]
PACKAGE = os.path.join(ROOT, "taichisph")


def imported_parts(path, package):
    """(line, part) of every import of another taichisph module in the file at `path`."""
    tree = ast.parse(open(path).read())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package.split(".")[:len(package.split(".")) - (node.level - 1)]
            module = ".".join(base + ([node.module] if node.module else []))
            names = [module] if node.module else [f"{module}.{a.name}" for a in node.names]
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""]
        else:
            continue
        for name in names:
            parts = name.split(".")
            if parts[0] == "taichisph" and len(parts) > 1 and parts[1] in LAYERS:
                yield node.lineno, parts[1]


def upward_imports():
    found = []
    for folder, _, files in os.walk(PACKAGE):
        rel = os.path.relpath(folder, PACKAGE).split(os.sep)
        if rel[0] not in LAYERS:
            continue
        package = ".".join(["taichisph"] + rel)
        for name in files:
            if name.endswith(".py"):
                path = os.path.join(folder, name)
                for line, part in imported_parts(path, package):
                    if LAYERS.index(part) > LAYERS.index(rel[0]):
                        found.append(f"{os.path.relpath(path, ROOT)}:{line} imports {part}/")
    return found


def test_every_part_imports_only_its_own_or_lower_parts():
    assert upward_imports() == []


def test_every_part_is_placed_in_the_layers():
    parts = {d for d in os.listdir(PACKAGE) if os.path.isdir(os.path.join(PACKAGE, d)) and d not in ("data", "__pycache__")}
    assert parts == set(LAYERS)
