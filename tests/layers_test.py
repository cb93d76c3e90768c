#!/usr/bin/env python3
"""Fails when a layer includes a layer above it (ARCHITECTURE.md: kernels <- engine <- io).

kernels/ may include only kernels/; engine/ may include kernels/ and engine/; io/ any.
Also refuses engine or kernel code that pulls in output libraries (HDF5, toml++, CLI11).
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1])
allowed = {"kernels": {"kernels"}, "engine": {"kernels", "engine"}}
forbidden_libs = ("hdf5", "H5", "toml++", "CLI/", "spdlog")
include = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]', re.M)
problems = []
checked = 0
for layer, ok in allowed.items():
    for f in sorted((root / layer).rglob("*.[ch]pp")):
        checked += 1
        for inc in include.findall(f.read_text()):
            top = inc.split("/")[0]
            if top in ("kernels", "engine", "io") and top not in ok:
                problems.append(f"{f.relative_to(root)}: includes {inc} (layer {top} is above {layer})")
            if inc.startswith(forbidden_libs):
                problems.append(f"{f.relative_to(root)}: includes {inc} (I/O library in {layer})")
if checked < 10:
    problems.append(f"only {checked} files found under {root}: wrong root?")
print("\n".join(problems) if problems else f"layers ok ({checked} files)")
sys.exit(1 if problems else 0)
