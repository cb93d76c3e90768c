#!/usr/bin/env python3
"""Fails when a layer includes a layer above it (ARCHITECTURE.md: kernels <- engine <- io,
and inside io/ the formats <- io/app/, the application).

kernels/ may include only kernels/; engine/ may include kernels/ and engine/; io/ (the
formats) kernels/, engine/ and io/ but not io/app/; io/app/ any of them.
Also refuses engine or kernel code that pulls in output libraries (HDF5, toml++, CLI11),
and format code that pulls in the command line's (CLI11).
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1])
allowed = {"kernels": {"kernels"}, "engine": {"kernels", "engine"},
           "io": {"kernels", "engine", "io"}}
forbidden_libs = {"kernels": ("hdf5", "H5", "toml++", "CLI/", "spdlog"),
                  "engine": ("hdf5", "H5", "toml++", "CLI/", "spdlog"),
                  "io": ("CLI/",)}


def layer_of(inc):
    parts = inc.split("/")
    if parts[0] == "io" and len(parts) > 2 and parts[1] == "app":
        return "io/app"
    return parts[0]


def files_of(layer):
    for f in sorted((root / layer).rglob("*.[ch]pp")):
        if layer == "io" and f.relative_to(root / "io").parts[0] == "app":
            continue
        yield f


include = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]', re.M)
problems = []
checked = 0
for layer, ok in allowed.items():
    for f in files_of(layer):
        checked += 1
        for inc in include.findall(f.read_text()):
            top = layer_of(inc)
            if top in ("kernels", "engine", "io", "io/app") and top not in ok:
                problems.append(f"{f.relative_to(root)}: includes {inc} (layer {top} is above {layer})")
            if inc.startswith(forbidden_libs[layer]):
                problems.append(f"{f.relative_to(root)}: includes {inc} (I/O library in {layer})")
if not any((root / "io" / "app").glob("*.cpp")):
    problems.append("no io/app/*.cpp: the application is not where the layers put it")
if checked < 10:
    problems.append(f"only {checked} files found under {root}: wrong root?")
print("\n".join(problems) if problems else f"layers ok ({checked} files)")
sys.exit(1 if problems else 0)
