#!/usr/bin/env python3
"""Data flows one way: a module includes only modules below it (docs/design.md). Fails naming
every include from a module to one at its level's right or above."""
import os
import re
import sys

ORDER = ["util", "geometry", "data", "motion", "lidar", "io", "occupancy", "index", "cost", "search", "baseline", "pipeline",
         "synth", "app"]
INCLUDE = re.compile(r'#include\s+"liraco/([a-z_]+)/')
root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
violations, files = [], 0
for module in ORDER:
    for folder in (os.path.join(root, "include", "liraco", module), os.path.join(root, "src", module)):
        for base, _, names in os.walk(folder):
            for name in names:
                if not name.endswith((".hpp", ".cpp")):
                    continue
                path = os.path.join(base, name)
                files += 1
                with open(path, encoding="utf-8") as handle:
                    for number, line in enumerate(handle, 1):
                        match = INCLUDE.search(line)
                        if not match:
                            continue
                        target = match.group(1)
                        if target not in ORDER:
                            violations.append(f"{path}:{number}: includes unknown module '{target}'")
                        elif ORDER.index(target) > ORDER.index(module):
                            violations.append(f"{path}:{number}: {module} includes {target}, a module above it")
for violation in violations:
    print("FAIL:", os.path.relpath(violation, root) if violation.startswith(root) else violation)
print(f"{len(violations)} violations in {files} files; order, lowest first: {' < '.join(ORDER)}")
sys.exit(1 if violations else 0)
