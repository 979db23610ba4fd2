#!/usr/bin/env python3
"""Fails when a file includes a header from a layer above its own.

Layers, lowest first: solver <- api <- service. A file under solver/ may not
include "api/..." or "service/..."; a file under api/ may not include
"service/...". Usage: check_layering.py ROOT
"""
import pathlib
import re
import sys

FORBIDDEN = {
    "solver": ("api/", "service/", "clients/"),
    "api": ("service/", "clients/"),
}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def violations(root: pathlib.Path):
    for layer, banned in FORBIDDEN.items():
        base = root / layer
        if not base.is_dir():
            continue
        for path in sorted(base.rglob("*")):
            if path.suffix not in (".h", ".cc", ".hpp", ".cpp", ".in"):
                continue
            for lineno, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if m and m.group(1).startswith(banned):
                    yield f"{path.relative_to(root)}:{lineno}: layer '{layer}' includes '{m.group(1)}'"


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    found = list(violations(root))
    for v in found:
        print(v)
    if found:
        print(f"layering: {len(found)} violation(s); dependencies must point solver <- api <- service")
        return 1
    print("layering: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
