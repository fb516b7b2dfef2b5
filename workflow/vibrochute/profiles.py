"""Reading chutepost's profiles.csv and comparing two of them: the scalar summaries a
preset or a warm start is judged by (surface velocity and bulk volume fraction from
`chutepost balance`, the mass-weighted mean velocity) and profile differences in units
of their combined standard error."""
import math
import os
import subprocess
import tempfile


BED_PHI = 0.3  # a bin is inside the bed in both profiles when phi is above this in each


def read_csv(path):
    """Rows of a numeric CSV with a header, as dicts; a bad line names file and line.
    Leading lines that start with # are comments (chutepost's bulk series says its settings
    there)."""
    with open(path) as fh:
        lineno, head = 1, fh.readline()
        while head.startswith("#"):
            lineno, head = lineno + 1, fh.readline()
        head = head.strip().split(",")
        rows = []
        for lineno, line in enumerate(fh, lineno + 1):
            if not line.strip():
                continue
            try:
                values = [float(x) for x in line.split(",")]
            except ValueError:
                raise ValueError(f"{path}:{lineno}: expected {len(head)} numbers, found {line.strip()!r}")
            if len(values) != len(head):
                raise ValueError(f"{path}:{lineno}: expected {len(head)} values, found {len(values)}")
            rows.append(dict(zip(head, values)))
    return rows


def phase_rows(rows, phase_bin=0):
    return [r for r in rows if int(r["phase_bin"]) == phase_bin]


def bulk_series(chutepost, profiles_csv, theta, phase_bin=0):
    """chutepost balance's bulk values of a profiles CSV at one phase bin: u_surface, BVF
    and BNS, each (value, SE) (the one definition of the free surface, cg/bulk.cpp; from
    the CSV alone, BVF's SE is the bins' mean SE, an upper bound)."""
    with tempfile.TemporaryDirectory() as tmp:
        bulk = os.path.join(tmp, "bulk.csv")
        cmd = [chutepost, "balance", profiles_csv, "--theta", repr(float(theta)),
               "-o", os.path.join(tmp, "balance.csv"), "--bulk", bulk]
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            raise ValueError(f"{' '.join(cmd)}: {res.stderr.strip()}")
        row = phase_rows(read_csv(bulk), phase_bin)[0]
    return {k: (row[k], row[k + "_se"]) for k in ("u_surface", "BVF", "BNS")}


def mean_ux(rows):
    """Mass-weighted mean u_x over the bins above the base (bin 0 left out) and an SE
    from the bins' SEs taken as moving together (their weighted mean, an upper bound: the
    whole profile speeds up and slows down together; as independent they gave a lower
    bound)."""
    sel = [r for r in rows[1:] if r["rho"] > 0]
    mass = sum(r["rho"] for r in sel)
    mean = sum(r["rho"] * r["ux"] for r in sel) / mass
    se = sum(r["rho"] * r["ux_se"] for r in sel) / mass
    return mean, se


def profile_difference(rows, ref, name, relative_scatter=(0.0, 0.0)):
    """Field `name` against the reference over the bins inside both beds: rms relative
    difference, rms and largest |difference| / combined SE, and the bins compared. Each
    bin's SE is widened by relative_scatter (of rows, of ref) of its value (the
    window-to-window scatter of a velocity, vibrochute.window_scatter), in quadrature."""
    rel, z = [], []
    for r, q in zip(rows, ref):
        if r["phi"] > BED_PHI and q["phi"] > BED_PHI and abs(q[name]) > 0:
            rel.append((r[name] - q[name]) / abs(q[name]))
            s_r, s_q = relative_scatter
            se = math.sqrt(r[name + "_se"] ** 2 + q[name + "_se"] ** 2 + (s_r * r[name]) ** 2 + (s_q * q[name]) ** 2)
            z.append((r[name] - q[name]) / max(1e-300, se))
    if not rel:
        return {"rms_rel": math.nan, "rms_z": math.nan, "max_z": math.nan, "bins": 0}
    return {"rms_rel": math.sqrt(sum(x * x for x in rel) / len(rel)),
            "rms_z": math.sqrt(sum(x * x for x in z) / len(z)),
            "max_z": max(abs(x) for x in z), "bins": len(rel)}


def scalar_difference(value, ref):
    """(relative difference, difference / combined SE) of two (mean, SE) pairs; the
    second is NaN when an SE is not known (a phase bin of one block has none)."""
    (a, sa), (b, sb) = value, ref
    se = math.hypot(sa, sb)
    return (a - b) / abs(b), (a - b) / max(1e-300, se) if math.isfinite(se) else math.nan
