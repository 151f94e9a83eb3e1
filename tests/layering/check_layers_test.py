#!/usr/bin/env python3
"""Shows that tools/check_layers.py can fail: runs it on small fixture trees built in a temporary folder.

Usage: check_layers_test.py PATH/TO/check_layers.py
Each bad row is one file that breaks one rule, paired with the line the checker must print for it; the
clean tree uses every allowed kind of include and must pass. Python 3 standard library only.
"""
import os
import subprocess
import sys
import tempfile
import unittest

CHECKER = None  # set from argv in __main__

# A tree that uses every kind of include the layering allows.
CLEAN_TREE = {
    "core/pose.h": '#pragma once\n#include <Eigen/Core>\n#include "core/error.h"\n',
    "core/error.h": "#pragma once\n",
    "io/bag.h": '#include "core/pose.h"\n',
    "sim/world.cc": '#include "sim/world.h"\n#include "core/pose.h"\n#include "log_like.h"\n',
    "sim/world.h": '#include "sim/internal/bvh.h"\n',
    "sim/internal/bvh.h": '#include "core/pose.h"\n',
    "model/mlp.cc": '#include "core/pose.h"\n',
    "localization/solver.cc": '#include "core/pose.h"\n',
    "renders/frame.cc": '#include "core/pose.h"\n',
    "pipeline/run.cc": '#include "io/bag.h"\n#include "sim/world.h"\n#include "model/mlp.h"\n'
                       '#include "localization/solver.h"\n#include "renders/frame.h"\n',
    "apps/main.cc": '#include "pipeline/run.h"\n#include "sim/world.h"\n#include "model/mlp.h"\n',
    "python/module.cc": '#include "pipeline/run.h"\n',
    "tests/sim/world_test.cc": '#include "sim/world.h"\n#include "sim/internal/bvh.h"\n#include "core/pose.h"\n'
                               '#include "tests/testing/testing.h"\n#include "tests/sim/helpers.h"\n',
    "tests/apps/cli_test.cc": '#include "apps/commands.h"\n#include "model/mlp.h"\n#include "tests/model/util.h"\n',
    "tests/testing/testing.h": "#include <gtest/gtest.h>\n",
    # Not scanned: outside the module folders.
    "bench/sim_bench.cc": '#include "renders/frame.h"\n',
}

# (name, path, contents, the line check_layers.py must print)
BAD_ROWS = [
    ("core_walks_up_to_sim", "core/up.h", '#include "../sim/world.h"\n',
     "core/up.h:1: module core must not include ../sim/world.h (includes name a module from the repository "
     "root, without '..' or '/')"),
    ("core_includes_sim", "core/x.h", '#pragma once\n#include "sim/y.h"\n',
     "core/x.h:2: module core must not include sim/..."),
    ("sim_includes_io", "sim/world.cc", '#include "io/bag.h"\n', "sim/world.cc:1: module sim must not include io/..."),
    ("model_includes_sim", "model/features.cc", '// ok\n#include "core/pose.h"\n#include "sim/world.h"\n',
     "model/features.cc:3: module model must not include sim/..."),
    ("localization_includes_renders", "localization/a.h", '#include "renders/plots.h"\n',
     "localization/a.h:1: module localization must not include renders/..."),
    ("renders_includes_model", "renders/b.cc", '#  include <model/mlp.h>\n',
     "renders/b.cc:1: module renders must not include model/..."),
    ("io_includes_pipeline", "io/c.cc", '#include "pipeline/run.h"\n', "io/c.cc:1: module io must not include pipeline/..."),
    ("pipeline_includes_apps", "pipeline/d.cc", '#include "apps/commands.h"\n',
     "pipeline/d.cc:1: module pipeline must not include apps/..."),
    ("apps_includes_model_internal", "apps/e.cc", '#include "model/internal/kernels.h"\n',
     "apps/e.cc:1: module apps must not include model/internal/... (internal headers are private to model)"),
    ("pipeline_includes_sim_internal", "pipeline/f.cc", '#include "sim/detail/internal/bvh.h"\n',
     "pipeline/f.cc:1: module pipeline must not include sim/internal/... (internal headers are private to sim)"),
    ("test_includes_other_module", "tests/sim/g_test.cc", '#include "model/mlp.h"\n',
     "tests/sim/g_test.cc:1: module tests/sim must not include model/..."),
    ("test_includes_other_internal", "tests/apps/h_test.cc", '#include "sim/internal/bvh.h"\n',
     "tests/apps/h_test.cc:1: module tests/apps must not include sim/internal/... (internal headers are private to sim)"),
    ("test_includes_other_tests_helpers", "tests/sim/i_test.cc", '#include "tests/model/util.h"\n',
     "tests/sim/i_test.cc:1: module tests/sim must not include tests/model/..."),
    ("module_includes_tests", "core/j.cc", '#include "tests/testing/testing.h"\n',
     "core/j.cc:1: module core must not include tests/testing/..."),
    ("testing_lib_includes_sim", "tests/testing/k.cc", '#include "sim/world.h"\n',
     "tests/testing/k.cc:1: module tests/testing must not include sim/..."),
]


def write_tree(root, files):
    for rel, text in files.items():
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)


def run_checker(root):
    p = subprocess.run([sys.executable, CHECKER, root], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True)
    return p.returncode, p.stdout, p.stderr


class CheckLayers(unittest.TestCase):
    def test_clean_tree_passes(self):
        with tempfile.TemporaryDirectory() as root:
            write_tree(root, CLEAN_TREE)
            rc, out, err = run_checker(root)
            self.assertEqual(rc, 0, out + err)
            self.assertIn("every include follows the layering", out)

    def test_missing_module_folders_are_fine(self):
        with tempfile.TemporaryDirectory() as root:
            write_tree(root, {"core/a.h": "#pragma once\n"})
            rc, out, err = run_checker(root)
            self.assertEqual(rc, 0, out + err)

    def test_each_bad_include_fails_with_one_line_naming_file_and_line(self):
        for name, rel, text, expected in BAD_ROWS:
            with self.subTest(name), tempfile.TemporaryDirectory() as root:
                write_tree(root, CLEAN_TREE)
                write_tree(root, {rel: text})
                rc, out, err = run_checker(root)
                self.assertEqual(rc, 1, name + "\n" + out + err)
                self.assertEqual(out.splitlines(), [expected], name + "\n" + out + err)
                self.assertIn("1 include(s) break the layering", err)

    def test_every_violation_is_reported(self):
        with tempfile.TemporaryDirectory() as root:
            write_tree(root, CLEAN_TREE)
            write_tree(root, {rel: text for _, rel, text, _ in BAD_ROWS})
            rc, out, _ = run_checker(root)
            self.assertEqual(rc, 1)
            self.assertEqual(sorted(out.splitlines()), sorted(row[3] for row in BAD_ROWS))

    def test_missing_root_is_a_usage_error(self):
        with tempfile.TemporaryDirectory() as root:
            rc, _, err = run_checker(os.path.join(root, "nope"))
            self.assertEqual(rc, 2)
            self.assertIn("not a directory", err)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.stderr.write("usage: check_layers_test.py PATH/TO/check_layers.py\n")
        sys.exit(2)
    CHECKER = sys.argv.pop(1)
    unittest.main(verbosity=2)
