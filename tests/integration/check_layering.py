#!/usr/bin/env python3
"""Fails if a library includes a header of a library it must not depend on.

The allowed dependencies are those of docs/ARCHITECTURE.md: they point one
way, so that, for example, the runtime (recognition + grasping) never reaches
the compiler, the simulator or the reports.
    check_layering.py SOURCE_DIR
"""
import os
import re
import sys

# library folder -> the graspdb libraries its headers and sources may include
ALLOWED = {
    "schema": set(),
    "primitives": {"schema", "detail"},
    "recognition": {"primitives", "schema", "detail"},
    "grasping": {"recognition", "primitives", "schema"},
    "io": {"grasping", "recognition", "primitives", "schema", "detail"},
    "compiler": {"primitives", "schema"},
    "report": {"grasping", "recognition", "primitives", "schema", "io"},
    "sim": {"compiler", "grasping", "recognition", "primitives", "schema", "io", "report", "detail"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"graspdb/([a-z_]+)/')


def violations(root):
    found = []
    for lib, allowed in ALLOWED.items():
        for folder, _, files in os.walk(os.path.join(root, lib)):
            if "node_modules" in folder:
                continue
            for name in files:
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.join(folder, name)
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if m and m.group(1) != lib and m.group(1) not in allowed:
                            found.append(f"{os.path.relpath(path, root)}:{number}: {lib} must not include "
                                         f"graspdb/{m.group(1)}/ (it may use: {', '.join(sorted(allowed)) or 'nothing'})")
    return found


def main():
    root = sys.argv[1]
    # The check itself must be able to fail: a tree with a runtime header
    # that reaches the compiler is refused.
    import tempfile
    with tempfile.TemporaryDirectory() as bad:
        os.makedirs(os.path.join(bad, "grasping"))
        with open(os.path.join(bad, "grasping", "x.h"), "w") as f:
            f.write('#include "graspdb/compiler/mesh.h"\n')
        if not violations(bad):
            print("check_layering: the check did not see a planted violation")
            return 1
    found = violations(root)
    for v in found:
        print(v)
    if found:
        return 1
    print(f"layering: {len(ALLOWED)} libraries include only what they may depend on")
    return 0


if __name__ == "__main__":
    sys.exit(main())
