"""Every workflow script command shown in README.md and docs/*.md (`python3 workflow/NAME.py
...`, inline, fenced or indented) names a script that exists, and every option it shows
is one the script's --help lists: a renamed script or option fails here. (What the
scripts do is tested on fabricated inputs and by the smoke tests.)"""
import os
import re
import subprocess
import sys
import unittest

from documents import DOCS, REPO

COMMAND = re.compile(r"python3 (workflow/[A-Za-z_]+\.py)((?:[ \t]+(?:\\\n[ \t]*)?[^\s`|]+)*)")


def documented_script_commands():
    """(document, script, the options it shows) of every `python3 workflow/X.py` command
    in inline code or a fenced block (continued lines joined)."""
    found = []
    for path in DOCS:
        with open(path) as fh:
            text = fh.read()
        prose = re.sub(r"```.*?```", "", text, flags=re.S)  # a fence's backticks would pair with prose's
        spans = (re.findall(r"```(?:sh|bash)?\n(.*?)```", text, re.S) + re.findall(r"`([^`]+)`", prose)
                 + re.findall(r"^(?: {4}|\t)(python3 workflow/.*)$", prose, re.M))  # indented blocks
        for span in spans:
            for m in COMMAND.finditer(span.replace("\\\n", " ").replace("\n", " ")):
                options = re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", m.group(2))
                found.append((os.path.relpath(path, REPO), m.group(1), options))
    return found


class DocumentedScripts(unittest.TestCase):
    def test_the_documents_show_script_commands(self):
        scripts = {s for _, s, _ in documented_script_commands()}
        for expected in ("workflow/window_scatter.py", "workflow/preset_table.py", "workflow/flow_history.py"):
            self.assertIn(expected, scripts)

    def test_every_documented_option_is_known(self):
        helps = {}
        for doc, script, options in documented_script_commands():
            with self.subTest(doc=doc, script=script, options=options):
                self.assertTrue(os.path.exists(os.path.join(REPO, script)), f"{doc}: no {script}")
                if script not in helps:
                    res = subprocess.run([sys.executable, os.path.join(REPO, script), "--help"],
                                         capture_output=True, text=True)
                    self.assertEqual(res.returncode, 0, res.stderr)
                    helps[script] = set(re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", res.stdout))
                unknown = [o for o in options if o not in helps[script]]
                self.assertEqual(unknown, [], f"{doc}: {script} does not know {unknown}")

    def test_an_unknown_option_is_caught(self):
        res = subprocess.run([sys.executable, os.path.join(REPO, "workflow", "window_scatter.py"), "--help"],
                             capture_output=True, text=True)
        self.assertNotIn("--fromm", res.stdout)
        self.assertIn("--from", res.stdout)


if __name__ == "__main__":
    unittest.main()
