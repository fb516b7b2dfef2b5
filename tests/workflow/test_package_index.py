"""The package's index (workflow/vibrochute/__init__.py) names every module of the package,
and only modules that exist: a module added or renamed without its line fails here."""
import os
import re
import unittest

import vibrochute

PACKAGE = os.path.dirname(vibrochute.__file__)


def indexed(doc=None):
    """Module names at the start of an indented index line ("    name   what it does")."""
    return set(re.findall(r"^ {4}([a-z_]+)\s{2,}", vibrochute.__doc__ if doc is None else doc, re.M))


def modules():
    return {f[:-3] for f in os.listdir(PACKAGE) if f.endswith(".py") and f != "__init__.py"}


class PackageIndex(unittest.TestCase):
    def test_every_module_is_indexed(self):
        self.assertEqual(sorted(modules() - indexed()), [])

    def test_every_indexed_name_is_a_module(self):
        self.assertEqual(sorted(indexed() - modules()), [])

    def test_the_index_is_read_as_written(self):
        doc = ("Title\n\nGroup\n    casedata         values with SEs\n    files  atomic writes\n"
               "    prose that wraps\n        deeper indented text\n")
        self.assertEqual(indexed(doc), {"casedata", "files"})


if __name__ == "__main__":
    unittest.main()
