#!/usr/bin/env python3
"""Checks that #include arrows between uwbsim's modules point the way /work/shared/STYLE.md draws them.

Usage:
  check_layers.py [ROOT]        ROOT: the repository root (default: the parent of this script's folder)

Scans every C++ source and header under the module folders (core/ io/ sim/ model/ localization/
renders/ pipeline/ apps/ python/; missing folders are fine) and under tests/, reads each
`#include "X/..."` (or <X/...>) whose first path component X is a module, and reports one line per
include the table below does not allow:

  FILE:LINE: module A must not include X/...

Rules:
  * A module may include its own headers and those of the modules in ALLOWED_DEPS[A].
  * Nobody outside module M (or its tests, tests/M/) may include M's internal headers (any path
    M/.../internal/...), whatever ALLOWED_DEPS says.
  * tests/M/ may include M, the modules in TEST_EXTRA_DEPS, its own tests/M/ helpers and tests/testing/;
    tests/apps/ and tests/pipeline/ may include anything (they drive the whole stack), and so may
    tests/fuzz/ (one libFuzzer target per reader, each linking only its reader's module) and
    tests/install/ (a consumer of the installed package, which may use any public header).
  * tests/testing/ (the helper library every test binary links) may include only core.

Exit status: 0 when every include is allowed, 1 when any is not, 2 on a usage error.
Python 3 standard library only.
"""
import os
import re
import sys

# Who may include whom (besides itself). Keep in step with the layering diagram in STYLE.md:
#   core <- io <- {sim, model, localization, renders} <- pipeline <- {apps, python}
# with the stricter rule that sim, model, localization and renders see core only.
ALLOWED_DEPS = {
    "core": set(),
    "io": {"core"},
    "sim": {"core"},
    "model": {"core"},
    "localization": {"core"},
    "renders": {"core"},
    "pipeline": {"core", "io", "sim", "model", "localization", "renders"},
    "apps": {"core", "io", "sim", "model", "localization", "renders", "pipeline"},
    "python": {"core", "io", "sim", "model", "localization", "renders", "pipeline"},
}

MODULES = tuple(ALLOWED_DEPS)

# tests/<module>/ may include its own module plus these (and tests/testing/, and tests/<module>/).
TEST_EXTRA_DEPS = {"core"}

# tests/<module>/ folders that test the whole stack and may include any module.
TESTS_INCLUDING_ANYTHING = {"apps", "pipeline", "fuzz", "install"}

# tests/testing/ is linked into every test binary, so it may depend on core only.
TESTING_LIB_DEPS = {"core"}

SOURCE_SUFFIXES = (".h", ".cc", ".hpp", ".cpp")

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*["<]([^">]+)[">]')


def iter_sources(root, top):
    base = os.path.join(root, top)
    if not os.path.isdir(base):
        return
    for dirpath, dirnames, filenames in os.walk(base):
        dirnames.sort()
        for name in sorted(filenames):
            if name.endswith(SOURCE_SUFFIXES):
                yield os.path.join(dirpath, name)


def includes(path):
    """Yields (line number, included path) for every #include of a file."""
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, start=1):
            m = INCLUDE_RE.match(line)
            if m:
                yield number, m.group(1)


def owner_of(rel_path):
    """The layer a file belongs to: a module name, 'tests/<x>', or None for files outside the check."""
    parts = rel_path.split("/")
    if parts[0] in MODULES:
        return parts[0]
    if parts[0] == "tests" and len(parts) > 2:
        return "tests/" + parts[1]
    return None


def check_include(owner, included):
    """Returns the reason text when `owner` must not include `included`, else None."""
    if included.startswith("/") or ".." in included.split("/"):
        # A relative or absolute path would walk around every rule below.
        return "%s (includes name a module from the repository root, without '..' or '/')" % included
    parts = included.split("/")
    if len(parts) < 2:
        return None  # "log_builder.h": same folder, not a module header
    target = parts[0]
    if target == "tests":
        test_dir = parts[1]
        if owner.startswith("tests/"):
            mine = owner[len("tests/"):]
            if test_dir in ("testing", mine) or mine in TESTS_INCLUDING_ANYTHING:
                return None
        return "tests/%s/..." % test_dir
    if target not in MODULES:
        return None  # a third-party or system header
    if owner.startswith("tests/"):
        mine = owner[len("tests/"):]
        if "internal" in parts[1:-1] and target != mine:
            return "%s/internal/... (internal headers are private to %s)" % (target, target)
        if mine in TESTS_INCLUDING_ANYTHING:
            return None
        allowed = TESTING_LIB_DEPS if mine == "testing" else {mine} | TEST_EXTRA_DEPS
        return None if target in allowed else "%s/..." % target
    if target == owner:
        return None
    if "internal" in parts[1:-1]:
        return "%s/internal/... (internal headers are private to %s)" % (target, target)
    return None if target in ALLOWED_DEPS[owner] else "%s/..." % target


def main(argv):
    if len(argv) > 2 or (len(argv) == 2 and argv[1] in ("-h", "--help")):
        sys.stderr.write(__doc__)
        return 2
    root = argv[1] if len(argv) == 2 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if not os.path.isdir(root):
        sys.stderr.write("check_layers: %s: not a directory\n" % root)
        return 2
    violations = []
    scanned = 0
    for top in MODULES + ("tests",):
        for path in iter_sources(root, top):
            rel = os.path.relpath(path, root).replace(os.sep, "/")
            owner = owner_of(rel)
            if owner is None:
                continue
            scanned += 1
            for number, included in includes(path):
                reason = check_include(owner, included)
                if reason is not None:
                    violations.append("%s:%d: module %s must not include %s" % (rel, number, owner, reason))
    for line in violations:
        print(line)
    if violations:
        sys.stderr.write("check_layers: %d include(s) break the layering (table at the top of %s)\n"
                         % (len(violations), os.path.abspath(__file__)))
        return 1
    print("check_layers: %d files, every include follows the layering" % scanned)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
