"""The user documents (README.md, docs/*.md) and their fenced shell blocks, for the tests
that run what the documents show (tests/smoke/test_docs.py, tests/workflow/test_documented_make.py)."""
import glob
import os
import re

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
DOCS = [os.path.join(REPO, "README.md")] + sorted(glob.glob(os.path.join(REPO, "docs", "*.md")))


def shell_blocks():
    """(document relative to the repository, block text) of every fenced sh/bash block."""
    for path in DOCS:
        with open(path) as fh:
            text = fh.read()
        for block in re.findall(r"```(?:sh|bash)?\n(.*?)```", text, re.S):
            yield os.path.relpath(path, REPO), block
