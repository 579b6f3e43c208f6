#!/usr/bin/env python3
"""Checks the module arrows of docs/architecture.md on the source tree (includes only).

core includes nothing of io/render/hw/app/firmware and none of their libraries; inside core the
subsystems point one way (live -> pose_space -> reduction -> device -> rig, all may use common);
io, render and hw include nothing of app; CGAL and CBC appear in one core file each.
Usage: module_layering.py SOURCE_DIR
"""
import pathlib
import re
import sys

CORE_ORDER = ["common", "rig", "device", "reduction", "pose_space", "live"]  # a folder may use those before it
FOREIGN_LIBS = re.compile(r"#include <(GL|GLFW|EGL|glm|tiny_gltf|nlohmann|CLI|libserialport|imgui|stb|backends)")
INCLUDE = re.compile(r'#include "([a-z_]+)/([a-z_]+/)?')


def main():
    src = pathlib.Path(sys.argv[1])
    problems = []
    cgal, cbc = set(), set()
    for path in sorted(src.glob("core/**/*.[ch]*")):
        rel = path.relative_to(src)
        sub = rel.parts[1] if len(rel.parts) > 2 else ""
        text = path.read_text(errors="replace")
        if "#include <CGAL/" in text:
            cgal.add(str(rel))
        if "#include <coin/" in text or "Cbc_C_Interface" in text and "#include" in text:
            cbc.add(str(rel))
        if FOREIGN_LIBS.search(text):
            problems.append(f"{rel}: includes a library core must not use")
        for m in INCLUDE.finditer(text):
            module, folder = m.group(1), (m.group(2) or "").rstrip("/")
            if module != "core":
                problems.append(f"{rel}: includes {module}/ (core includes only core)")
            elif sub in CORE_ORDER and folder in CORE_ORDER:
                if CORE_ORDER.index(folder) > CORE_ORDER.index(sub):
                    problems.append(f"{rel}: core/{sub} includes core/{folder} (arrows point {' <- '.join(CORE_ORDER)})")
    if len(cgal) > 1:
        problems.append(f"CGAL is included by {len(cgal)} core files: {sorted(cgal)}")
    if len(cbc) > 1:
        problems.append(f"CBC is included by {len(cbc)} core files: {sorted(cbc)}")
    for module in ["io", "render", "hw"]:
        for path in sorted(src.glob(f"{module}/**/*.[ch]*")):
            if re.search(r'#include "app/', path.read_text(errors="replace")):
                problems.append(f"{path.relative_to(src)}: includes app/")
    for p in problems:
        print(p)
    print(f"module layering: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
