"""Fabricated inputs shared by tests in more than one folder (on PYTHONPATH through
tests/CMakeLists.txt)."""
import csv


def scaled_profiles(path, out, factor):
    """A copy of a profiles.csv with u_x multiplied by factor, all else as it was: a run
    that is exactly factor times faster (out may be path)."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        for r in rows:
            r["ux"] = repr(float(r["ux"]) * factor)
            w.writerow(r)
