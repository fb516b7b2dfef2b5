"""workflow/findings.py on fabricated sweeps whose answers are known: a sweep built to
behave as the study says is judged consistent finding by finding; one that breaks a
finding is judged not consistent on that finding; a missing case is not measured."""
import csv
import math
import json
import os
import subprocess
import sys
import tempfile
import unittest

from vibrochute.findings import master_branches

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FINDINGS = os.path.join(REPO, "workflow", "findings.py")
NPHASE, GAMMA, H = 8, 0.5, 12


def write_csv(path, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def stage(path, nphase, bns, bvf, u_surf, ux=lambda z: 0.0, mu=0.34, ab=1.0, ab_se=0.01, binary=0.1,
          spans=1.0, window=200, balance_b=lambda k, j: 1.0, b_force=None, cycle_se=None, bulk_ab=None,
          bulk_mu=None, dz=1.0, ab_z=lambda z: 1.0, plateau=None, cd=lambda k: 1.0):
    """A post-processed stage: functions of the phase (and depth) give every column; its
    profiles average over `window` t0. balance_b(phase bin, depth bin): B of the momentum
    balance (A = ab x B, plus 0.05 where B < 0.01: a bin of a bed in free flight); ab a
    number or a function of the phase bin; b_force(phase bin): B_force over B (None: a
    balance.csv without B_force); cycle_se: a bulk-cycle.csv (the cycle means, as chutepost
    profiles writes them from its blocks) with that SE for every value (None: none);
    bulk_ab: (A/B, SE) of every phase in bulk.csv, as chutepost profiles writes the bulk's
    balance from its blocks (None: bulk.csv without it, as before); bulk_mu(phase): the
    bulk stress ratio in bulk.csv (None: none, the profiles' depth mean is taken); dz: the
    depth bins' thickness, d (the surface at H d whatever it is); ab_z(z): a factor on A at
    depth z (d); cd(phase bin): C/D of the tangential balance (D = 1 +/- 0.01); plateau: the NAME_plateau of every value of bulk.csv and bulk-cycle.csv
    (0: their blocking analysis found none, the SE a lower bound; None: no such columns,
    as older outputs)."""
    ab_of = ab if callable(ab) else (lambda k: ab)
    phases = [k / nphase for k in range(nphase)]
    write_csv(os.path.join(path, "bulk.csv"), [
        {"phase_bin": k, "phase": p, "BNS": bns(p), "BNS_se": 0.01, "BVF": bvf(p), "BVF_se": 1e-4,
         "surface": H, "u_surface": u_surf(p), "u_surface_se": 0.005,
         **({} if bulk_ab is None else {"A_over_B": bulk_ab[0], "A_over_B_se": bulk_ab[1],
                                        "A_over_B_force": 1.0, "A_over_B_force_se": 0.001}),
         **({} if bulk_mu is None else {"mu_zz": bulk_mu(p), "mu_zz_se": 0.002}),
         **({} if plateau is None else {n + "_plateau": plateau for n in
                                        ("BNS", "BVF", "u_surface", "mu_zz", "A_over_B", "A_over_B_force")})}
        for k, p in enumerate(phases)])
    if cycle_se is not None:
        means = {name: sum(fn(p) for p in phases) / nphase for name, fn in
                 (("BNS", bns), ("BVF", bvf), ("u_surface", u_surf))}
        write_csv(os.path.join(path, "bulk-cycle.csv"), [dict(
            {"cycles": 64, "surface": H, "mu_zz": mu, "mu_zz_se": cycle_se},
            **{n: v for name, m in means.items() for n, v in ((name, m), (name + "_se", cycle_se))},
            **({} if plateau is None else {n + "_plateau": plateau for n in list(means) + ["mu_zz"]}))])
    prof, bal = [], []
    for k, p in enumerate(phases):
        for j in range(round((H + 2) / dz)):
            z = (j + 0.5) * dz
            prof.append({"phase_bin": k, "phase": p, "z_lo": j * dz, "z_mid": z, "z_hi": (j + 1) * dz,
                         "ux": ux(min(z, H)), "ux_se": 0.01, "mu_zz": mu, "mu_zz_se": 0.005})
            b = balance_b(k, j)
            a = ab_of(k) * ab_z(z) * b + (0.05 if b < 0.01 else 0.0)
            bal.append({"phase_bin": k, "phase": p, "z_mid": z, "A": a, "A_se": ab_se * b, "B": b, "B_se": 0.0,
                        "A_over_B": a / b, "A_over_B_se": ab_se, "C": cd(k), "C_se": 0.01, "D": 1.0,
                        "D_se": 0.01})
            if b_force is not None:
                bal[-1].update({"B_force": b * b_force(k), "B_force_se": 0.0})
    write_csv(os.path.join(path, "profiles.csv"), prof)
    write_csv(os.path.join(path, "balance.csv"), bal)
    # the sample window in steps of 1e-4 t0
    with open(os.path.join(path, "profiles.json"), "w") as f:
        json.dump({"first_step": 1000000, "last_step": 1000000 + round(window * 1e4)}, f)
    with open(os.path.join(path, "meta.json"), "w") as f:
        json.dump({"dt": 1e-4}, f)
    if nphase > 1:
        write_csv(os.path.join(path, "network.csv"), [
            {"phase_bin": k, "phase": p, "cluster_spans": spans, "cluster_spans_se": 0,
             "binary_fraction": binary(p) if callable(binary) else binary, "binary_fraction_se": 0.01}
            for k, p in enumerate(phases)])


MASTER = {"b": 0.172, "a_QS": 0.172, "a_int": 0.064, "phi_c": 0.59, "constants_source": "test"}
# chutepost scales with b_used, phi_c_used (a fit may change them): not the master's own
FLOWCURVE = {"master": MASTER, "b_used": 0.2, "phi_c_used": 0.6}


def flowcurve(path, pstar, dphi=lambda k: 0.05, nphase=NPHASE):
    """flowcurve.csv of usable bins at g* = 1e-4 ... 1e3 (scaled at phi_c) whose P* is
    pstar(g*, k) (k the bin's index) and whose phi is phi_c - dphi(k), unscaled to P^ and
    g^ as chutepost writes them; a base bin flagged; and its flowcurve.json."""
    gs = [10 ** (-4 + 7 * k / 39) for k in range(40)]
    rows = [{"phase_bin": 0, "phase": 0.0, "z_mid": 0.5, "phi": 0.4, "P_hat": 1e-4, "g_hat": 1e-5,
             "P_star": 1.0, "g_star": 1.0, "flag": "base"}]
    for k, g in enumerate(gs):
        d = dphi(k)
        rows.append({"phase_bin": k % nphase, "phase": (k % nphase) / nphase, "z_mid": k // nphase + 1.5,
                     "phi": FLOWCURVE["phi_c_used"] - d, "P_hat": pstar(g, k) * d ** (2 / 3),
                     "g_hat": g * d ** (4 / 3), "P_star": pstar(g, k), "g_star": g, "flag": ""})
    write_csv(os.path.join(path, "flowcurve.csv"), rows)
    with open(os.path.join(path, "flowcurve.json"), "w") as f:
        json.dump(dict(FLOWCURVE, misfit=0.01, usable_points=len(gs),
                       inertial_branch={"points_below_phi_c": len(gs), "usable_points": len(gs),
                                        "rms_log_misfit": 0.1}), f)


def geometric_middle(g, k):
    lo, hi = master_branches(FLOWCURVE, g)
    return math.sqrt(lo * hi)


def study_like_19(scene, break_stress=False):
    stage(os.path.join(scene, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59, lambda p: 0.0)
    for f, speed in ((0.1, 3.0), (0.2, 2.0), (10, 0.05)):
        # a bed moving rigidly with the base: 1 - Gamma sin(2 pi p) / cos(theta) (SPEC.md 5)
        bns = (lambda p: 10.0) if break_stress else (
            lambda p: 10.0 * (1 - GAMMA * math.sin(2 * math.pi * p) / math.cos(math.radians(19))))
        d = os.path.join(scene, "theta19", f"f{f}-G{GAMMA}-n{NPHASE}", "vibrate")
        stage(d, NPHASE, bns, lambda p: 0.592, lambda p, s=speed: s * (1 + 0.5 * math.sin(2 * math.pi * (p - 0.25))),
              cd=lambda k: 1 - GAMMA * math.sin(2 * math.pi * k / NPHASE) / math.cos(math.radians(19)))
        flowcurve(d, geometric_middle)  # between the quasi-static and inertial curves (Fig. 8)


def balance_case_19(scene, **balance):
    """An NV control and one f = 0.1 case at 19 degrees whose momentum balance is given by
    `balance` (stage's ab, ab_se, balance_b, b_force, bulk_ab)."""
    stage(os.path.join(scene, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59, lambda p: 0.0)
    stage(os.path.join(scene, "theta19", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
          lambda p: 10.0 * (1 - GAMMA * math.sin(2 * math.pi * p)), lambda p: 0.592,
          lambda p: 1 + 0.5 * math.sin(2 * math.pi * (p - 0.25)), **balance)


def scatter_file(scene, relative, window, theta=None, name="scatter.json"):
    """A window-scatter JSON (workflow/window_scatter.py's keys) in the scene folder,
    measured at `theta` (None: no angle recorded)."""
    path = os.path.join(scene, name)
    with open(path, "w") as f:
        json.dump({"window_t0": window, "u_x": {"relative_scatter": relative},
                   **({} if theta is None else {"theta": theta})}, f)
    return path


def run(scene, thetas, freqs, *extra):
    subprocess.run([sys.executable, FINDINGS, scene, "--thetas", thetas, "--freqs", freqs, *extra],
                   check=True, capture_output=True)
    with open(os.path.join(scene, "findings.csv")) as f:
        return list(csv.DictReader(f))


class Findings(unittest.TestCase):
    def test_study_like_19_is_consistent(self):
        with tempfile.TemporaryDirectory() as scene:
            study_like_19(scene)
            rows = run(scene, "19", "0.1 0.2 10")
            bad = [(r["finding"], r["measured"]) for r in rows if r["verdict"] != "consistent"]
            # the f = 10 case has no velocity-phase finding; every listed finding holds
            self.assertEqual(bad, [])
            self.assertGreaterEqual(len(rows), 15)

    def test_broken_stress_scaling_is_caught(self):
        with tempfile.TemporaryDirectory() as scene:
            study_like_19(scene, break_stress=True)
            rows = run(scene, "19", "0.1 0.2 10")
            verdicts = {r["finding"]: r["verdict"] for r in rows}
            self.assertEqual(verdicts["f = 0.1: stresses scale with the phase (0.5x at T/4, 1.5x at 3T/4)"],
                             "not consistent")
            self.assertEqual(verdicts["f = 0.1: A/B close to 1"], "consistent")
            # at f = 10 (nearly static) the stress scaling is not a finding of the study
            self.assertNotIn("f = 10: stresses scale with the phase (0.5x at T/4, 1.5x at 3T/4)", verdicts)
            self.assertIn("f = 10: A/B close to 1", verdicts)

    def test_a_miss_within_two_standard_errors_is_told_apart(self):
        # A/B = 0.85 misses the 0.1 band; each phase's sums over 11 bins of SE s have SE s,
        # their errors taken as moving together (the centred gradients of a depth sum
        # telescope to its end stresses): s / sqrt(11) as independent would decide s = 0.05
        for se, verdict in ((0.05, "undecided"), (0.01, "not consistent")):
            with tempfile.TemporaryDirectory() as scene:
                balance_case_19(scene, ab=0.85, ab_se=se)
                verdicts = {r["finding"]: r["verdict"] for r in run(scene, "19", "0.1")}
                self.assertEqual(verdicts["f = 0.1: A/B close to 1"], verdict, se)

    def test_the_bulk_balance_from_the_blocks_is_the_one_judged(self):
        # balance.csv's sums say A/B = 0.85 +/- 0.05 (undecided); bulk.csv's, from the
        # cycles, 0.85 +/- 0.01: not consistent, with that error shown
        with tempfile.TemporaryDirectory() as scene:
            balance_case_19(scene, ab=0.85, ab_se=0.05, bulk_ab=(0.85, 0.01))
            row = {r["finding"]: r for r in run(scene, "19", "0.1")}["f = 0.1: A/B close to 1"]
            self.assertEqual(row["verdict"], "not consistent", row)
            self.assertIn("0.85 +/- 0.01", row["measured"])

    def test_the_bulk_stress_ratio_is_bulk_csvs_where_given(self):
        # the profiles say 0.34 at every depth and phase; bulk.csv (chutepost profiles's
        # bulk mean from its blocks) says 0.45 at T/4 (a change of 0.32) or not a number
        def row(case_mu):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59,
                      lambda p: 0.0, bulk_mu=lambda p: 0.34)
                stage(os.path.join(scene, "theta19", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                      lambda p: 10.0, lambda p: 0.592, lambda p: 1.0, bulk_mu=case_mu)
                return {r["finding"]: r for r in run(scene, "19", "0.1")}["f = 0.1: stress ratio about the same"]
        self.assertEqual(row(None)["verdict"], "consistent")
        self.assertEqual(row(lambda p: 0.45 if p == 0.25 else 0.34)["verdict"], "not consistent")
        # a change of 0.206 at SE 0.006 (bulk.csv's 0.002 over 0.34): beyond 0.2 by less
        # than 2 SE, undecided; 0.221 by more, a miss
        self.assertEqual(row(lambda p: 0.34 * 1.206 if p == 0.25 else 0.34)["verdict"], "undecided")
        self.assertEqual(row(lambda p: 0.34 * 1.221 if p == 0.25 else 0.34)["verdict"], "not consistent")
        self.assertEqual(row(lambda p: math.nan if p == 0.25 else 0.34)["verdict"], "not measured")

    def test_the_tangential_balance_follows_the_normal_one(self):
        # the study's Fig. 7: C/D about 0.5 at T/4 and 1.5 at 3T/4 (a rigid bed's 0.471,
        # 1.529); a bed in balance at every phase (C/D = 1), or one in anti-phase (as the
        # reference f = 1 case: 1.64 at T/4, 0.70 at 3T/4), is not the study's; a
        # balance.csv without C and D leaves it not measured
        name = "f = 0.1: tangential balance C/D about 0.5 at T/4, 1.5 at 3T/4"
        rigid = lambda k: 1 - GAMMA * math.sin(2 * math.pi * k / NPHASE) / math.cos(math.radians(19))  # noqa: E731
        anti = lambda k: 2 - rigid(k)  # noqa: E731
        for cd, verdict in ((rigid, "consistent"), (lambda k: 1.0, "not consistent"), (anti, "not consistent")):
            with tempfile.TemporaryDirectory() as scene:
                balance_case_19(scene, cd=cd)
                row = {r["finding"]: r for r in run(scene, "19", "0.1")}[name]
            self.assertEqual(row["verdict"], verdict, row["measured"])
        with tempfile.TemporaryDirectory() as scene:
            balance_case_19(scene)
            path = os.path.join(scene, "theta19", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate", "balance.csv")
            with open(path) as fh:
                rows = [{k: v for k, v in r.items() if k not in ("C", "C_se", "D", "D_se")} for r in csv.DictReader(fh)]
            write_csv(path, rows)
            row = {r["finding"]: r for r in run(scene, "19", "0.1")}[name]
        self.assertEqual(row["verdict"], "not measured")
        # a bin whose d sigma_zx / dz reached no blocking plateau: the sum's SE a lower bound
        with tempfile.TemporaryDirectory() as scene:
            balance_case_19(scene, cd=rigid)
            path = os.path.join(scene, "theta19", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate", "profiles.csv")
            with open(path) as fh:
                rows = [dict(r, dszx_dz_plateau=0 if r["z_mid"] == "10.5" else 1) for r in csv.DictReader(fh)]
            write_csv(path, rows)
            row = {r["finding"]: r for r in run(scene, "19", "0.1")}[name]
        self.assertIn("T/4 0.4712 +/- >=", row["measured"])
        # bulk.csv's C/D (chutepost profiles, its error from blocks of cycles) where it has it
        with tempfile.TemporaryDirectory() as scene:
            balance_case_19(scene, cd=lambda k: 1.0)
            path = os.path.join(scene, "theta19", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate", "bulk.csv")
            with open(path) as fh:
                rows = [dict(r, C_over_D=rigid(int(r["phase_bin"])), C_over_D_se=0.02, C_over_D_plateau=1)
                        for r in csv.DictReader(fh)]
            write_csv(path, rows)
            row = {r["finding"]: r for r in run(scene, "19", "0.1")}[name]
        self.assertEqual(row["verdict"], "consistent", row["measured"])
        self.assertIn("SE from blocks of cycles): T/4 0.4712 +/- 0.02", row["measured"])

    def test_a_lower_frequency_has_the_greater_effect_at_24_degrees(self):
        # the abstract's statement: cycle-mean u_surface / NV falling from f = 0.1 to 0.2 to
        # 1 by more than 2 SE each; the reference campaign's order (0.2 above 0.1) is not it;
        # with f = 1 missing an order that holds so far is not measured, a broken one is not
        # consistent
        name = "the vibration's effect grows as f falls (f = 0.1, 0.2, 1)"
        def verdict(gains):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
                for f, g in gains.items():
                    stage(os.path.join(scene, "theta24", f"f{f}-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                          lambda p: 10.0, lambda p: 0.56, lambda p, g=g: 4.0 * g)
                return {r["finding"]: r["verdict"] for r in run(scene, "24", "0.1 0.2 1 10")}[name]
        self.assertEqual(verdict({0.1: 1.15, 0.2: 1.08, 1: 1.0, 10: 1.0}), "consistent")
        self.assertEqual(verdict({0.1: 1.10, 0.2: 1.19, 1: 1.0, 10: 1.0}), "not consistent")
        self.assertEqual(verdict({0.1: 1.15, 0.2: 1.08}), "not measured")
        self.assertEqual(verdict({0.1: 1.10, 0.2: 1.19}), "not consistent")

    def test_a_balance_broken_at_two_phases_is_not_consistent(self):
        # A/B = 1.3 at T/4 and 0.75 at 3T/4 (1 elsewhere): the mean over the cycle is 1.006, the
        # balance is broken; each phase is held to the finding
        with tempfile.TemporaryDirectory() as scene:
            balance_case_19(scene, ab=lambda k: {2: 1.3, 6: 0.75}.get(k, 1.0))
            row = {r["finding"]: r for r in run(scene, "19", "0.1")}["f = 0.1: A/B close to 1"]
            self.assertEqual(row["verdict"], "not consistent", row)
            self.assertIn("farthest at phase 0.25", str(row))

    def test_the_balance_with_the_forces_acceleration_is_shown_beside(self):
        # A/B with a_z from the phase derivative misses at T/4 (1.3); with a_z from the
        # forces (B_force = 1.3 B there) it is 1 at every phase: shown, the verdict is A/B's
        with tempfile.TemporaryDirectory() as scene:
            balance_case_19(scene, ab=lambda k: 1.3 if k == 2 else 1.0, b_force=lambda k: 1.3 if k == 2 else 1.0)
            row = {r["finding"]: r for r in run(scene, "19", "0.1")}["f = 0.1: A/B close to 1"]
            self.assertEqual(row["verdict"], "not consistent", row)
            self.assertIn("with a_z from the particles' forces (B_force) 1 to 1", str(row))

    def test_the_bulk_bins_of_half_d_bins_reach_the_surface(self):
        # balance.csv alone (no bulk A/B in bulk.csv: older outputs), bins 0.5 d thick, the
        # balance broken (A = 1.5 B) in the upper half of the bed: the bulk bins run to the
        # surface at H d (bin 2H - 1), not to bin H (H d of 1 d bins), and see the break
        def verdict(dz, ab_z):
            with tempfile.TemporaryDirectory() as scene:
                balance_case_19(scene, dz=dz, ab_z=ab_z)
                return {r["finding"]: r for r in run(scene, "19", "0.1")}["f = 0.1: A/B close to 1"]["verdict"]
        self.assertEqual(verdict(0.5, lambda z: 1.0), "consistent")
        self.assertEqual(verdict(0.5, lambda z: 1.5 if z > H / 2 else 1.0), "not consistent")

    def test_a_bed_in_free_flight_still_balances(self):
        # at phase 4 one bulk bin has B = 0.001 (g cos theta + a_z near 0) and A 0.05 above
        # it: its own ratio is 51, the mean of the bins' ratios 5.5, while the bulk's sums
        # balance (sum A / sum B = 1 + 0.05 / 11.001): A/B stays consistent
        with tempfile.TemporaryDirectory() as scene:
            balance_case_19(scene, balance_b=lambda k, j: 0.001 if (k, j) == (4, 5) else 1.0)
            rows = {r["finding"]: r for r in run(scene, "19", "0.1")}
            self.assertEqual(rows["f = 0.1: A/B close to 1"]["verdict"], "consistent", rows["f = 0.1: A/B close to 1"])

    def test_missing_case_is_not_measured(self):
        with tempfile.TemporaryDirectory() as scene:
            study_like_19(scene)
            rows = run(scene, "19", "0.1 0.2 1 10")
            missing = [r for r in rows if r["finding"] == "f = 1"]
            self.assertEqual(len(missing), 1)
            self.assertEqual(missing[0]["verdict"], "not measured")
            # findings about every f <= 1: not decided while f = 1 is missing, though the
            # cases there hold them; f = 10 is slow beside them already, whatever f = 1 does
            rows = {r["finding"]: r for r in rows}
            for name in ("vibrated at f <= 1 the bed flows", "faster as f falls"):
                self.assertEqual(rows[name]["verdict"], "not measured", name)
                self.assertIn("not measured yet: f=1", rows[name]["measured"])
            self.assertEqual(rows["at f = 10 nearly static"]["verdict"], "consistent")

    def test_replicas_side_by_side(self):
        with tempfile.TemporaryDirectory() as runs:
            good, broken = os.path.join(runs, "a"), os.path.join(runs, "b")
            study_like_19(good)
            study_like_19(broken, break_stress=True)
            out = os.path.join(runs, "replicas.md")
            subprocess.run([sys.executable, FINDINGS, good, broken, "--thetas", "19", "--freqs", "0.1 0.2 10",
                            "--replicas", out], check=True, capture_output=True)
            with open(out) as f:
                table = {line.split(" | ")[1]: line for line in f if line.startswith("| 19 |")}
            self.assertTrue(table["f = 0.1: stresses scale with the phase (0.5x at T/4, 1.5x at 3T/4)"]
                            .rstrip().endswith("| 1 of 2 |"))
            self.assertTrue(table["f = 0.1: A/B close to 1"].rstrip().endswith("| 2 of 2 |"))
            self.assertTrue(os.path.exists(os.path.join(broken, "findings.md")))

    def test_bagnold_exponent_of_half_d_bins(self):
        # the same Bagnold profile binned at 0.5 d: the fit takes every bulk bin up to the
        # surface at H d (not the lower half: a wrong exponent and H)
        with tempfile.TemporaryDirectory() as scene:
            stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0,
                  ux=lambda z: H ** 1.5 - (H - z) ** 1.5, dz=0.5)
            row = {r["finding"]: r for r in run(scene, "24", "0.1")}["NV: Bagnold profile u_x ~ H^3/2 - (H - z)^3/2"]
            self.assertIn("fitted exponent 1.5 (H = 12 d", row["measured"])
            self.assertEqual(row["verdict"], "consistent")

    def test_a_surface_that_is_no_bins_top_is_refused(self):
        with tempfile.TemporaryDirectory() as scene:
            balance_case_19(scene)
            path = os.path.join(scene, "theta19", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate", "bulk.csv")
            with open(path) as f:
                text = f.read().replace(f",{H},", f",{H - 0.3},")
            with open(path, "w") as f:
                f.write(text)
            res = subprocess.run([sys.executable, FINDINGS, scene, "--thetas", "19", "--freqs", "0.1"],
                                 capture_output=True, text=True)
            self.assertNotEqual(res.returncode, 0)
            self.assertIn("is the top (z_hi) of no bin of profiles.csv", res.stderr)
            self.assertIn("bulk.csv's surface of phase bin 0", res.stderr)

    def test_bagnold_exponent_of_a_bagnold_profile(self):
        with tempfile.TemporaryDirectory() as scene:
            bagnold = lambda z: 0.1 * (H ** 1.5 - (H - z) ** 1.5)  # noqa: E731
            stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57,
                  lambda p: 4.0, ux=bagnold)
            stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                  lambda p: 10.0, lambda p: 0.56 + 0.02 * (p == 0.75), lambda p: 4.6, binary=0.6)
            rows = {r["finding"]: r for r in run(scene, "24", "0.1")}
            self.assertEqual(rows["NV: Bagnold profile u_x ~ H^3/2 - (H - z)^3/2"]["verdict"], "consistent")
            self.assertIn("exponent 1.5 ", rows["NV: Bagnold profile u_x ~ H^3/2 - (H - z)^3/2"]["measured"])
            self.assertEqual(rows["f = 0.1: surface velocity rises (by up to about 15 %)"]["verdict"], "consistent")
            self.assertEqual(rows["f = 0.1: the bed compresses and dilates, phi peaks near 3T/4"]["verdict"],
                             "consistent")
            self.assertEqual(rows["f = 0.1: phi lower than NV except at its peak"]["verdict"], "consistent")
            self.assertEqual(rows["f = 0.1: binary collisions dominate"]["verdict"], "consistent")
            # BNS flat: no stress response at all, so none out of phase either
            self.assertEqual(rows["f = 0.1: stress response out of phase with the base"]["verdict"],
                             "not consistent")

    def test_fast_vibration_at_24_degrees_is_held_to_what_the_study_says_of_it(self):
        # the study: f = 1 and 10 change little; its compression, binary collisions and
        # out-of-phase stresses are statements about slow vibration, not tested at f = 10
        with tempfile.TemporaryDirectory() as scene:
            stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
            stage(os.path.join(scene, "theta24", f"f10-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                  lambda p: 10.0, lambda p: 0.57, lambda p: 4.1, binary=0.03)
            rows = {r["finding"]: r["verdict"] for r in run(scene, "24", "10")}
        self.assertEqual(rows.pop("f = 10: surface velocity changes little"), "consistent")
        self.assertEqual([name for name in rows if name.startswith("f = 10")], [])

    def verdicts_24(self, bns, bvf):
        with tempfile.TemporaryDirectory() as scene:
            stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
            stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE, bns, bvf,
                  lambda p: 4.6)
            return {r["finding"]: r["verdict"] for r in run(scene, "24", "0.1")}

    def test_a_dilated_bed_and_one_that_is_not(self):
        # phi 0.56 +- 0.005 peaking at 0.1 (not near 3T/4, as ours): lower than NV (0.57)
        # away from that peak; +- 0.02 instead, phase 0.25 (0.15 from the peak) is at
        # 0.56 + 0.02 cos(0.3 pi) = 0.5718, above NV
        late = lambda p: 10.0 * (1 - 0.5 * math.sin(2 * math.pi * (p - 0.2)))  # noqa: E731
        for amplitude, lower in ((0.005, "consistent"), (0.02, "not consistent")):
            rows = self.verdicts_24(late, lambda p, a=amplitude: 0.56 + a * math.cos(2 * math.pi * (p - 0.1)))
            self.assertEqual(rows["f = 0.1: the bed compresses and dilates, phi peaks near 3T/4"], "not consistent")
            self.assertEqual(rows["f = 0.1: phi lower than NV except at its peak"], lower, amplitude)

    def test_a_sinusoidal_stress_is_not_what_the_study_saw(self):
        bvf = lambda p: 0.56 + 0.005 * math.cos(2 * math.pi * (p - 0.75))  # noqa: E731
        sine = lambda p: 10.0 * (1 - 0.5 * math.sin(2 * math.pi * (p - 0.2)))  # noqa: E731
        # a second harmonic of a fifth of the fundamental (200 SE)
        skewed = lambda p: sine(p) + 1.0 * math.cos(4 * math.pi * p)  # noqa: E731
        name = "f = 0.1: stress response periodic but not sinusoidal"
        self.assertEqual(self.verdicts_24(sine, bvf)[name], "not consistent")
        self.assertEqual(self.verdicts_24(skewed, bvf)[name], "consistent")
        # with 8 phase bins two harmonics (2, 3) are looked at: each held to 3.22 SE (Sidak
        # for Rayleigh amplitudes), so a second harmonic of 3.1 SE (SE 0.005) is not
        # significant, one of 3.5 SE is
        from vibrochute.casedata import amplitude_threshold
        self.assertAlmostEqual(amplitude_threshold(3.0, 1), 3.0, places=9)
        # two looks at z: 1 - (1 - exp(-z^2/2))^2 = exp(-4.5), the rate of one at 3 SE
        z = amplitude_threshold(3.0, 2)
        self.assertAlmostEqual(1 - (1 - math.exp(-z * z / 2)) ** 2, math.exp(-4.5), places=12)
        self.assertAlmostEqual(z, 3.2219, places=3)
        for amplitude, verdict in ((0.0155, "not consistent"), (0.0175, "consistent")):
            weak = lambda p, x=amplitude: 10.0 + 0.1 * math.sin(2 * math.pi * p) + x * math.cos(4 * math.pi * p)  # noqa: E731
            self.assertEqual(self.verdicts_24(weak, bvf)[name], verdict, amplitude)

    def test_a_bed_slower_on_average_with_one_fast_phase_does_not_rise(self):
        # highest phase 1.15 x NV, yet the cycle mean 0.90 x NV: not the study's more mobile bed
        def verdict(u):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
                stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                      lambda p: 10.0, lambda p: 0.57, u)
                return {r["finding"]: r["verdict"] for r in run(scene, "24", "0.1")}[
                    "f = 0.1: surface velocity rises (by up to about 15 %)"]
        self.assertEqual(verdict(lambda p: 4.0 * (0.90 + 0.25 * math.cos(2 * math.pi * (p - 0.5)))), "not consistent")
        self.assertEqual(verdict(lambda p: 4.0 * (1.05 + 0.10 * math.cos(2 * math.pi * (p - 0.5)))), "consistent")

    def test_phase_findings_without_standard_errors_or_phases_are_not_measured(self):
        # a case whose phase bins have one block each (SE nan), one of a single phase bin,
        # and one without network.csv: not measured, never a verdict, never a crash
        late = lambda p: 10.0 * (1 - 0.5 * math.sin(2 * math.pi * (p - 0.2)))  # noqa: E731
        bvf = lambda p: 0.56 + 0.005 * math.cos(2 * math.pi * (p - 0.75))  # noqa: E731
        names = ["f = 0.1: the bed compresses and dilates, phi peaks near 3T/4",
                 "f = 0.1: phi lower than NV except at its peak", "f = 0.1: stress response out of phase with the base",
                 "f = 0.1: stress response periodic but not sinusoidal"]
        for kind in ("nan", "one bin", "no network"):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
                case = os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate")
                stage(case, 1 if kind == "one bin" else NPHASE, late, bvf, lambda p: 4.6)
                if kind == "nan":
                    with open(os.path.join(case, "bulk.csv")) as f:
                        rows = list(csv.DictReader(f))
                    for r in rows:
                        r.update(BNS_se="nan", BVF_se="nan", u_surface_se="nan")
                    write_csv(os.path.join(case, "bulk.csv"), rows)
                if kind == "no network" and os.path.exists(os.path.join(case, "network.csv")):
                    os.remove(os.path.join(case, "network.csv"))
                rows = {r["finding"]: r["verdict"] for r in run(scene, "24", "0.1")}
            expected = {"nan": names + ["f = 0.1: surface velocity rises (by up to about 15 %)"], "one bin": names,
                        "no network": ["f = 0.1: binary collisions dominate"]}[kind]
            for name in expected:
                self.assertEqual(rows.get(name), "not measured", (kind, name))

    def test_a_wave_that_is_not_a_sine_peaks_where_it_is_highest(self):
        # the measured 24 degree f = 0.1 BVF (reference campaign, bulk.csv): highest at
        # 0.75, its fundamental at 0.885, more than 1/8 from 3T/4; the peak is where phi
        # is highest (the parabola through 0.625, 0.75, 0.875: 0.78). Away from it phase 0
        # is the closest to NV: below an NV of 0.57 by 29 SE, of 0.5661 by 1.3 SE
        # (undecided), above an NV of 0.5655
        measured = (0.56592, 0.56299, 0.55692, 0.55026, 0.54964, 0.56181, 0.57129, 0.56761)
        late = lambda p: 10.0 * (1 - 0.5 * math.sin(2 * math.pi * (p - 0.2)))  # noqa: E731
        for nv, lower in ((0.57, "consistent"), (0.5661, "undecided"),
                          (0.5655, "not consistent")):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p, x=nv: x, lambda p: 4.0)
                stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE, late,
                      lambda p: measured[round(p * NPHASE)], lambda p: 4.6)
                rows = {r["finding"]: r for r in run(scene, "24", "0.1")}
            peak = rows["f = 0.1: the bed compresses and dilates, phi peaks near 3T/4"]
            self.assertEqual(peak["verdict"], "consistent", peak["measured"])
            self.assertIn("highest at phase 0.778", peak["measured"])
            self.assertIn("peak 0.885", peak["measured"])
            self.assertEqual(rows["f = 0.1: phi lower than NV except at its peak"]["verdict"], lower, nv)

    def test_a_velocity_highest_at_t2_but_lowest_at_t4_is_not_the_studys(self):
        # 19 degrees, f = 0.1: highest at T/2 as the study says, but lowest at T/4, not 0/T
        table = (1.0, 0.9, 0.5, 1.2, 1.5, 1.3, 1.1, 1.05)
        with tempfile.TemporaryDirectory() as scene:
            stage(os.path.join(scene, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59, lambda p: 0.0)
            stage(os.path.join(scene, "theta19", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                  lambda p: 10.0, lambda p: 0.592, lambda p: table[round(p * NPHASE)])
            row = {r["finding"]: r for r in run(scene, "19", "0.1")}["f = 0.1: velocity peaks near T/2, lowest near 0/T"]
        self.assertEqual(row["verdict"], "not consistent", row["measured"])
        self.assertIn("highest at phase 0.5", row["measured"])
        self.assertIn("lowest at phase 0.2", row["measured"])

    def test_a_case_that_breaks_a_finding_about_every_f_breaks_it_while_others_run(self):
        # f = 1 still running: f = 0.2 faster than f = 0.1 breaks "faster as f falls"
        # whatever f = 1 does; f = 10 at 0.5 against the fastest 3.0 is not "nearly static"
        # yet, and a faster f = 1 could still make it so: not measured
        with tempfile.TemporaryDirectory() as scene:
            stage(os.path.join(scene, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59, lambda p: 0.0)
            for f, speed in ((0.1, 2.0), (0.2, 3.0), (10, 0.5)):
                stage(os.path.join(scene, "theta19", f"f{f}-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                      lambda p: 10.0, lambda p: 0.592, lambda p, s=speed: s * (1 + 0.5 * math.sin(2 * math.pi * (p - 0.25))))
            rows = {r["finding"]: r["verdict"] for r in run(scene, "19", "0.1 0.2 1 10")}
        self.assertEqual(rows["faster as f falls"], "not consistent")
        self.assertEqual(rows["at f = 10 nearly static"], "not measured")
        self.assertEqual(rows["vibrated at f <= 1 the bed flows"], "not measured")

    def test_a_cycle_mean_below_nv_within_its_error_is_undecided(self):
        # cycle means 0.5695 and 0.57, each +/- 0.001 (bulk-cycle.csv): 0.35 SE below
        with tempfile.TemporaryDirectory() as scene:
            stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0,
                  cycle_se=0.001)
            stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                  lambda p: 10.0, lambda p: 0.5695, lambda p: 4.6, cycle_se=0.001)
            rows = {r["finding"]: r["verdict"] for r in run(scene, "24", "0.1")}
        self.assertEqual(rows["f = 0.1: phi lower than NV over the cycle"], "undecided")

    def test_two_peaks_as_high_leave_where_it_peaks_undecided(self):
        from vibrochute.casedata import Value, exceeds, extreme_near
        phases = [k / 8 for k in range(8)]
        # highest at 0.25 (1.00), a second peak at 0.75 (0.99) within 2 SE (0.02 each):
        # the vertex's own SE (0.0013 cycles) would call 3T/4 excluded
        values = [Value(v, 0.02) for v in (0.6, 0.8, 1.0, 0.8, 0.5, 0.7, 0.99, 0.7)]
        ok, text = extreme_near(values, phases, 0.75, 0.125)
        self.assertEqual(ok, "within 2 SE", text)
        # the second peak 0.1 lower (2.5 SE): not near 3T/4
        values[6] = Value(0.9, 0.02)
        self.assertIs(extreme_near(values, phases, 0.75, 0.125)[0], False)
        # every d above 0 by 2 SE; above but not all by 2 SE; one below; an SE unknown
        self.assertIs(exceeds([(3.0, 1.0), (2.5, 1.0)]), True)
        self.assertEqual(exceeds([(3.0, 1.0), (0.5, 1.0)]), "within 2 SE")
        self.assertIs(exceeds([(3.0, 1.0), (-0.5, 1.0)]), False)
        self.assertIsNone(exceeds([(3.0, float("inf"))]))

    def test_the_master_curves_are_chutepost_s(self):
        # findings' curves against the grid chutepost wrote for the 24 degree NV flow
        with open(os.path.join(REPO, "docs", "measured", "paper-24-nv-3000", "flowcurve.json")) as f:
            fc = json.load(f)
        # chutepost scaled with b_used (here the master's b): a decoy master b must not matter
        fc["master"]["b"] = 3 * fc["b_used"]
        with open(os.path.join(REPO, "docs", "measured", "paper-24-nv-3000", "flowcurve_master.csv")) as f:
            grid = list(csv.DictReader(f))
        for r in grid[::10]:
            lo, hi = master_branches(fc, float(r["g_star"]))
            self.assertAlmostEqual(lo / float(r["P_star_below"]), 1.0, places=6)
            self.assertAlmostEqual(hi / float(r["P_star_above"]), 1.0, places=6)

    def between_verdict(self, pstar, dphi=lambda k: 0.05):
        name = "f = 0.1: flow-curve data between the quasi-static and inertial master curves"
        with tempfile.TemporaryDirectory() as scene:
            study_like_19(scene)
            flowcurve(os.path.join(scene, "theta19", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), pstar, dphi)
            return {r["finding"]: r for r in run(scene, "19", "0.1 0.2 10")}[name]

    def test_flow_curve_data_between_the_master_curves_or_on_one(self):
        # the study's Fig. 8 at 19 degrees: between the curves (their geometric middle,
        # g* up to 1e3 where the curves close in); data on a curve (1.2 times the inertial
        # one, or 0.9 times the quasi-static one) or below the inertial are not
        lo = lambda g, k: master_branches(FLOWCURVE, g)[0]  # noqa: E731
        hi = lambda g, k: master_branches(FLOWCURVE, g)[1]  # noqa: E731
        row = self.between_verdict(geometric_middle)
        self.assertEqual(row["verdict"], "consistent", row["measured"])
        for pstar in (lambda g, k: 1.2 * lo(g, k), lambda g, k: 0.9 * hi(g, k), lambda g, k: lo(g, k) / 3):
            row = self.between_verdict(pstar)
            self.assertEqual(row["verdict"], "not consistent", row["measured"])
        # the flagged base bin not counted; bins where the curves converge (g* large) apart
        closed = sum(1 for k in range(40) if math.log(
            (lambda lh: lh[1] / lh[0])(master_branches(FLOWCURVE, 10 ** (-4 + 7 * k / 39)))) <= 0.8)
        self.assertGreater(closed, 0)
        self.assertIn(f"0 of {40 - closed} usable bins (all phases and depths) between, {40 - closed} on or below "
                      f"the inertial curve, 0 on or above the quasi-static one, {closed} more", row["measured"])
        # 3/4 of the bins that can tell: between at their middle, the others on the inertial curve
        n = 40 - closed
        for between, verdict in ((math.ceil(0.75 * n), "consistent"), (math.ceil(0.75 * n) - 1, "not consistent")):
            mixed = lambda g, k, m=between: geometric_middle(g, k) if k < m else lo(g, k)  # noqa: E731
            self.assertEqual(self.between_verdict(mixed)["verdict"], verdict, between)

    def test_a_verdict_that_phi_c_decides_is_undecided(self):
        # the ten bins of lowest g* at half the inertial curve and 0.002 from phi_c, the
        # others between: not 3/4 between at phi_c; at phi_c +/- 0.005 those ten scale by
        # (0.002 / 0.007 or 0.003)^(2/3) in P* and ^(4/3) in g*, where the inertial curve
        # goes as g*^2: they rise above it into the band, and the verdict turns
        lo = lambda g, k: master_branches(FLOWCURVE, g)[0]  # noqa: E731
        pstar = lambda g, k: lo(g, k) / 2 if k < 10 else geometric_middle(g, k)  # noqa: E731
        row = self.between_verdict(pstar, dphi=lambda k: 0.002 if k < 10 else 0.05)
        self.assertIn("undecided", row["verdict"], row["measured"])
        # the same bins far from phi_c: phi_c's uncertainty does not reach them
        self.assertEqual(self.between_verdict(pstar)["verdict"], "not consistent")

    def test_vibrated_flow_curve_data_off_the_master_curve_at_some_phase(self):
        # 24 degrees: NV data at 1.2 times the inertial curve; vibrated data there too but
        # for one phase (k = 3 of 8) at 1.2 x 1.8 (log 1.8 = 0.59 beyond 0.4, a factor 1.5,
        # depth by depth against NV): they deviate; at 1.2 x 1.3 (0.26) they do not, though
        # 1.56 times the curve; at 1.2 x 1.45 (0.37) with a scatter over depth (x 1.1, x 0.9)
        # within 2 SE of 0.4: undecided; at 1.2 x 1.53 with that scatter (0.44 +/- 0.049)
        # beyond 0.4, but not by the 1.42 SE of picking the farthest of 8 phases: undecided;
        # two of the phase's five depths at 1.8 (mean 0.24 +/- 0.14): undecided too
        name = "f = 0.1: flow-curve data deviate from the master curve"
        on = lambda g, k: 1.2 * master_branches(FLOWCURVE, g)[0]  # noqa: E731
        cases = ((1.8, 1.0, 40, "consistent"), (1.3, 1.0, 40, "not consistent"),
                 (1.45, 1.1, 40, "undecided"),
                 (1.53, 1.1, 40, "undecided"),
                 (1.8, 1.0, 16, "undecided"))
        for factor, spread, bins, verdict in cases:
            shifted = (lambda g, k, x=factor, w=spread, n=bins: on(g, k) * (
                x * (w if k % 16 < 8 else 2 - w) if k % NPHASE == 3 and k < n else 1.0))
            with tempfile.TemporaryDirectory() as scene:
                nv = os.path.join(scene, "theta24", "flow")
                stage(nv, 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
                flowcurve(nv, on)  # its rows over eight "phases" at the case's depths: pooled
                d = os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate")
                stage(d, NPHASE, lambda p: 10.0, lambda p: 0.56, lambda p: 4.6)
                flowcurve(d, shifted)
                row = {r["finding"]: r for r in run(scene, "24", "0.1")}[name]
            self.assertEqual(row["verdict"], verdict, (factor, bins, row["measured"]))

    def test_a_claim_at_some_phase_is_not_made_by_picking_the_highest(self):
        from vibrochute.casedata import selection_bias
        self.assertEqual(selection_bias(1), 0.0)
        self.assertAlmostEqual(selection_bias(2), 1 / math.sqrt(math.pi), places=9)
        self.assertAlmostEqual(selection_bias(8), 1.42360, places=4)  # E[max of 8 standard normals]
        # 24 degrees, f = 0.1: a surface velocity 9 % above NV's at every phase but one at
        # 10.05 % (the blocks' SE 0.005 / 4: 0.00125 of the ratio): in the band by the
        # highest as measured, out of it by 0.0013 less its 1.42 SE of picking: undecided;
        # 10.5 %: consistent. The binary fraction 0.4 but at one phase 0.51 (SE 0.01):
        # above 0.5 only before the 0.014 of picking it: undecided; 0.53: consistent.
        def rows(rise, binary):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
                stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                      lambda p: 10.0, lambda p: 0.56, lambda p: 4.0 * (1.09 + (rise - 0.09) * (p == 0.5)),
                      binary=lambda p: binary if p == 0.25 else 0.4)
                return {r["finding"]: r for r in run(scene, "24", "0.1")}
        undecided = "undecided"
        got = rows(0.1005, 0.51)
        self.assertEqual(got["f = 0.1: surface velocity rises (by up to about 15 %)"]["verdict"], undecided,
                         got["f = 0.1: surface velocity rises (by up to about 15 %)"]["measured"])
        self.assertIn("the highest of 8 less 1.42 x its own SE 0.0013",
                      got["f = 0.1: surface velocity rises (by up to about 15 %)"]["measured"])
        self.assertEqual(got["f = 0.1: binary collisions dominate"]["verdict"], undecided)
        got = rows(0.105, 0.53)
        self.assertEqual(got["f = 0.1: surface velocity rises (by up to about 15 %)"]["verdict"], "consistent")
        self.assertEqual(got["f = 0.1: binary collisions dominate"]["verdict"], "consistent")
        self.assertEqual(rows(0.105, 0.45)["f = 0.1: binary collisions dominate"]["verdict"], "not consistent")
        # at the band's upper edge the bias is not taken off: 20.05 % is above the band as
        # measured (19.87 % less the bias, within 2 SE of 20 %): undecided, never consistent;
        # 21 % (20.82 % less the bias, beyond 20 % by more than 2 SE): not consistent
        rise = "f = 0.1: surface velocity rises (by up to about 15 %)"
        self.assertEqual(rows(0.2005, 0.53)[rise]["verdict"], undecided)
        self.assertEqual(rows(0.21, 0.53)[rise]["verdict"], "not consistent")

    def test_a_phase_of_too_few_paired_depths_is_left_out(self):
        from vibrochute.findings import MIN_PAIRED_BINS, paired_offsets
        fc = dict(FLOWCURVE)
        nv = [(0.0, z, 0.55, 1e-4, 1e-6) for z in range(5)]
        case = [(0.5, z, 0.55, 2e-4, 1e-6) for z in range(MIN_PAIRED_BINS)]
        case += [(0.25, z, 0.55, 2e-4, 1e-6) for z in range(MIN_PAIRED_BINS - 1)]
        case += [(0.75, z + 10, 0.55, 2e-4, 1e-6) for z in range(5)]  # no NV bin at these depths
        got = paired_offsets(fc, case, nv, 0.6)
        self.assertEqual(list(got), [0.5])
        self.assertAlmostEqual(got[0.5].v, math.log(2))

    def test_the_peak_is_the_vertex_through_the_highest_bin(self):
        from vibrochute.casedata import Value, peak_of
        phases = [k / 8 for k in range(8)]
        # a parabola about 0.8 near its top (phase distance linear there): its vertex
        top = [Value(1 - min(abs(p - 0.8), 1 - abs(p - 0.8)) ** 2, 0.01) for p in phases]
        peak, se = peak_of(top, phases)
        self.assertAlmostEqual(peak, 0.8, places=12)
        # the SE by propagation equals finite differences of the three bins' errors
        def shifted(k, h):
            vals = [Value(v.v + (h if i == k else 0.0), v.se) for i, v in enumerate(top)]
            return peak_of(vals, phases)[0]
        numeric = math.sqrt(sum(((shifted(k, 1e-7) - shifted(k, -1e-7)) / 2e-7 * 0.01) ** 2 for k in (5, 6, 7)))
        self.assertAlmostEqual(se, numeric, places=6)
        # across the cycle's end: highest at bin 0, the vertex just before it
        wrapped = [Value(1 - min(abs(p - 0.98), 1 - abs(p - 0.98)) ** 2, 0.01) for p in phases]
        self.assertAlmostEqual(peak_of(wrapped, phases)[0], 0.98, places=12)

    def test_a_bed_dilated_at_every_phase_is_lower_than_nv(self):
        late = lambda p: 10.0 * (1 - 0.5 * math.sin(2 * math.pi * (p - 0.2)))  # noqa: E731
        rows = self.verdicts_24(late, lambda p: 0.55)
        self.assertEqual(rows["f = 0.1: phi lower than NV except at its peak"], "consistent")
        self.assertEqual(rows["f = 0.1: phi lower than NV over the cycle"], "consistent")
        # a bed denser than NV's (0.57) at every phase: not lower, over the cycle or at any phase
        rows = self.verdicts_24(late, lambda p: 0.575)
        self.assertEqual(rows["f = 0.1: phi lower than NV over the cycle"], "not consistent")
        self.assertEqual(rows["f = 0.1: phi lower than NV except at its peak"], "not consistent")
        self.assertEqual(rows["f = 0.1: the bed compresses and dilates, phi peaks near 3T/4"], "not consistent")

    def out_of_phase_verdict(self, bns):
        with tempfile.TemporaryDirectory() as scene:
            stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
            stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                  bns, lambda p: 0.57, lambda p: 4.4)
            return {r["finding"]: r["verdict"] for r in run(scene, "24", "0.1")}[
                "f = 0.1: stress response out of phase with the base"]

    def test_stress_response_out_of_phase_needs_a_shifted_fundamental(self):
        rigid = lambda p: 10.0 * (1 - 0.5 * math.sin(2 * math.pi * p))  # noqa: E731  peaks at 0.75
        self.assertEqual(self.out_of_phase_verdict(rigid), "not consistent")
        late = lambda p: 10.0 * (1 - 0.5 * math.sin(2 * math.pi * (p - 0.2)))  # noqa: E731  peaks at 0.95
        self.assertEqual(self.out_of_phase_verdict(late), "consistent")
        # a lag of 0.05 cycle (a bed that follows the base a sound-crossing time late) is
        # "near 3T/4", not out of phase
        near = lambda p: 10.0 * (1 - 0.5 * math.sin(2 * math.pi * (p - 0.05)))  # noqa: E731  peaks at 0.80
        self.assertEqual(self.out_of_phase_verdict(near), "not consistent")
        # a second harmonic of 5 SE with scatter of 1 SE, no fundamental: its largest bin
        # (phase 0) is far from 0.75, yet the stress does not respond to the base at all
        noise = [0.01, -0.01, 0.005, 0.01, -0.01, 0.005, -0.005, -0.01]
        flat = lambda p: 10.0 + 0.05 * math.cos(4 * math.pi * p) + noise[round(p * NPHASE)]  # noqa: E731
        self.assertEqual(self.out_of_phase_verdict(flat), "not consistent")

    def test_faster_as_f_falls_needs_more_than_the_error_bars(self):
        def verdict(speeds, scatter=None):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59, lambda p: 0.0)
                for f, u in speeds.items():
                    stage(os.path.join(scene, "theta19", f"f{f}-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                          lambda p: 10.0, lambda p: 0.59, lambda p, u=u: u)
                extra = ["--window-scatter", scatter_file(scene, *scatter)] if scatter else []
                rows = run(scene, "19", "0.1 0.2", *extra)
                return {r["finding"]: r["verdict"] for r in rows}["faster as f falls"]
        self.assertEqual(verdict({0.1: 3.0, 0.2: 2.0}), "consistent")
        # 0.003 apart with SE 0.005 each (bulk.csv's u_surface_se) over 8 phases
        self.assertEqual(verdict({0.1: 2.003, 0.2: 2.0}), "undecided")
        self.assertEqual(verdict({0.1: 2.0, 0.2: 3.0}), "not consistent")
        # 3 % apart: far beyond the blocks' SEs (0.0018 each), not beyond a 1 % scatter
        # of 200 t0 window means (SE 0.021 and 0.020: 0.06 > 2 x 0.029) ...
        self.assertEqual(verdict({0.1: 2.06, 0.2: 2.0}), "consistent")
        self.assertEqual(verdict({0.1: 2.06, 0.2: 2.0}, (0.01, 200)), "consistent")
        # ... nor within a 2 % one (0.06 < 2 x 0.058); nor a 1 % one measured on 800 t0
        # windows, which scatters twice as much over the stages' 200 t0
        self.assertEqual(verdict({0.1: 2.06, 0.2: 2.0}, (0.02, 200)), "undecided")
        self.assertEqual(verdict({0.1: 2.06, 0.2: 2.0}, (0.01, 800)), "undecided")

    def test_cycle_means_take_their_errors_from_the_cycles(self):
        # 0.003 apart: undecided with the phases' SEs (0.005 each, taken as independent:
        # 0.0018 per cycle mean), consistent with the cycles' own 0.0005 (bulk-cycle.csv)
        def verdict(cycle_se):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59, lambda p: 0.0)
                for f, u in {0.1: 2.003, 0.2: 2.0}.items():
                    stage(os.path.join(scene, "theta19", f"f{f}-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                          lambda p: 10.0, lambda p: 0.59, lambda p, u=u: u, cycle_se=cycle_se)
                rows = run(scene, "19", "0.1 0.2")
                with open(os.path.join(scene, "findings.md")) as f:
                    note = f.read().split("Stages without bulk-cycle.csv")[-1].split("\n")[0]
                return {r["finding"]: r for r in rows}["faster as f falls"], note
        row, note = verdict(None)
        self.assertEqual(row["verdict"], "undecided")
        self.assertIn("theta19/f0.1-G0.5-n8/vibrate", note)  # the report says whose errors
        row, note = verdict(0.0005)
        self.assertEqual(row["verdict"], "consistent")
        self.assertIn("0.0005", row["measured"])
        self.assertIn("theta19/flow", note)  # the NV control has none here
        self.assertNotIn("vibrate", note)

    def measured_with_scatters(self, theta, scatters):
        """The findings' measured texts of an NV flow and an f = 10 case at theta whose
        surface velocity is 4, with window-scatter JSONs (relative, measured at) given."""
        with tempfile.TemporaryDirectory() as scene:
            for d, n in ((os.path.join(scene, f"theta{theta}", "flow"), 1),
                         (os.path.join(scene, f"theta{theta}", f"f10-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE)):
                stage(d, n, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
                with open(os.path.join(d, "meta.json"), "w") as f:
                    json.dump({"dt": 1e-4, "params": {"theta": str(theta)}}, f)
            files = ",".join(scatter_file(scene, rel, 200, at, f"s{k}.json") for k, (rel, at) in enumerate(scatters))
            return {r["finding"]: r["measured"] for r in run(scene, theta, "10", "--window-scatter", files)}

    def test_a_scatter_of_another_angle_leaves_a_lower_bound(self):
        # a 24 degree scatter widens a 24 degree case's surface velocity (plainly) and a
        # 19 degree case's to a lower bound (>=): the 19 degree bed's scatter is unmeasured
        self.assertNotIn(">=", self.measured_with_scatters("24", [(0.01, 24)])["f = 10: surface velocity changes little"])
        self.assertIn(">=", self.measured_with_scatters("19", [(0.01, 24)])["NV: the bed is static"])

    def test_each_angle_takes_its_own_scatter(self):
        # the scene's 24 degree measurement (0.1 %) first, then a 19 degree one (2 %): a 19
        # degree case takes 2 % (4.0 +/- 0.08, no longer a lower bound), a 24 degree one
        # 0.1 % (a ratio to NV of 1 +/- 0.0019; with 2 % it would be 0.028)
        both = [(0.001, 24), (0.02, 19)]
        self.assertIn("u_surface = 4 +/- 0.08", self.measured_with_scatters("19", both)["NV: the bed is static"])
        self.assertIn("1 +/- 0.0019", self.measured_with_scatters("24", both)["f = 10: surface velocity changes little"])

    def test_an_se_without_a_blocking_plateau_is_shown_as_a_lower_bound(self):
        # BNS, BVF, u_surface flagged 0 (no plateau): their SEs are written >=; flagged 1 or
        # absent, plainly; a surface velocity widened by the window scatter (the variation
        # no block within a window sees) is no longer a lower bound
        def rows(plateau, *extra):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57,
                      lambda p: 4.0, plateau=plateau)
                stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                      lambda p: 10.0 + math.sin(2 * math.pi * p), lambda p: 0.57, lambda p: 4.6,
                      plateau=plateau)
                extra = [x if x != "SCATTER" else scatter_file(scene, 0.02, 200) for x in extra]
                found = {r["finding"]: r["measured"] for r in run(scene, "24", "0.1", *extra)}
                with open(os.path.join(scene, "findings.md")) as f:
                    return found, f.read()
        bvf, rise = "NV: bulk volume fraction about 0.57", "f = 0.1: surface velocity rises (by up to about 15 %)"
        out_of_phase = "f = 0.1: stress response out of phase with the base"
        found, md = rows(0)
        self.assertIn("+/- >=", found[bvf])
        self.assertIn("+/- >=", found[rise])
        self.assertIn("+/- >=", found[out_of_phase])
        self.assertIn("An SE written >=x is a lower bound", md)
        for plateau in (1, None):
            found, _ = rows(plateau)
            self.assertNotIn(">=", found[bvf] + found[rise] + found[out_of_phase], plateau)
        found, _ = rows(0, "--window-scatter", "SCATTER")
        self.assertIn("+/- >=", found[bvf])
        self.assertNotIn(">=", found[rise])

    def test_lower_bounds_of_the_cycle_means_stress_ratio_and_balance(self):
        # bulk-cycle.csv's flags (the NV BVF is its cycle mean), bulk.csv's mu_zz and A/B
        def found(plateau):
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59, lambda p: 0.0,
                      cycle_se=1e-4, bulk_mu=lambda p: 0.34, bulk_ab=(1.0, 0.01), plateau=plateau)
                stage(os.path.join(scene, "theta19", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                      lambda p: 10.0 * (1 - GAMMA * math.sin(2 * math.pi * p)), lambda p: 0.592,
                      lambda p: 1 + 0.5 * math.sin(2 * math.pi * (p - 0.25)), cycle_se=1e-3,
                      bulk_mu=lambda p: 0.34, bulk_ab=(1.0, 0.01), plateau=plateau)
                return {r["finding"]: r["measured"] for r in run(scene, "19", "0.1")}
        names = ("f = 0.1: volume fraction stays at the static value", "f = 0.1: stress ratio about the same",
                 "f = 0.1: A/B close to 1")
        flagged, plain = found(0), found(1)
        for name in names:
            self.assertIn(">=", flagged[name], name)
            self.assertNotIn(">=", plain[name], name)

    def test_a_static_beds_velocity_stays_a_lower_bound_beside_the_scatter(self):
        # the window scatter is relative (2 % of 0.001): it does not reach the blocks' SE
        # of a static bed's velocity, which stays a lower bound
        with tempfile.TemporaryDirectory() as scene:
            study_like_19(scene)
            stage(os.path.join(scene, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59, lambda p: 0.001,
                  plateau=0)
            rows = run(scene, "19", "0.1", "--window-scatter", scatter_file(scene, 0.02, 200))
            row = {r["finding"]: r["measured"] for r in rows}["NV: the bed is static"]
            self.assertIn("+/- >=", row)

    def test_surface_velocity_rise_against_the_window_scatter(self):
        # The study's "increased by up to 15 %": the highest phase's rise within 0.05 of
        # 0.15. NV sampled over 50 t0, the vibrated case over 200 t0, a 2 % scatter per
        # 200 t0 window: the NV mean scatters by 4 % (sqrt(200 / 50)), a ratio g's SE is
        # g sqrt(0.02^2 + 0.04^2) = 0.046 at g = 1.02, whose rise (0.02) is 0.13 from 0.15:
        # within 0.05 + 2 SE (undecided); with the vibrated window for both (a mix-up of
        # the stages) the SE would be 0.029 and the rise excluded. Blocks only: excluded.
        def verdict(gain, scatter=None):
            u = gain if callable(gain) else (lambda p: 4.0 * gain)
            with tempfile.TemporaryDirectory() as scene:
                stage(os.path.join(scene, "theta24", "flow"), 1, lambda p: 10.0, lambda p: 0.57,
                      lambda p: 4.0, window=50)
                stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                      lambda p: 10.0, lambda p: 0.57, u)
                extra = ["--window-scatter", scatter_file(scene, *scatter)] if scatter else []
                return {r["finding"]: r["verdict"] for r in run(scene, "24", "0.1", *extra)}[
                    "f = 0.1: surface velocity rises (by up to about 15 %)"]
        self.assertEqual(verdict(1.02), "not consistent")
        self.assertEqual(verdict(1.02, (0.02, 200)), "undecided")
        self.assertEqual(verdict(1.15), "consistent")
        self.assertEqual(verdict(1.15, (0.02, 200)), "consistent")
        # the highest phase counts, not the cycle mean: a mean rise of 5 % peaking at 15 %
        # at T/2 holds; a mean of 15 % peaking at 25 % does not
        self.assertEqual(verdict(lambda p: 4.0 * (1.05 + 0.1 * math.cos(2 * math.pi * (p - 0.5)))), "consistent")
        self.assertEqual(verdict(lambda p: 4.0 * (1.15 + 0.1 * math.cos(2 * math.pi * (p - 0.5)))), "not consistent")
        # a fall, or a rise of 21 % (the blocks' SE 0.002), fails
        self.assertEqual(verdict(0.85, (0.02, 200)), "not consistent")
        self.assertEqual(verdict(1.21), "not consistent")

    def test_a_stage_of_one_frame_has_no_window_to_widen(self):
        with tempfile.TemporaryDirectory() as scene:
            nv = os.path.join(scene, "theta24", "flow")
            stage(nv, 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0, window=0)
            stage(os.path.join(scene, "theta24", f"f0.1-G{GAMMA}-n{NPHASE}", "vibrate"), NPHASE,
                  lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
            res = subprocess.run([sys.executable, FINDINGS, scene, "--thetas", "24", "--freqs", "0.1",
                                  "--window-scatter", scatter_file(scene, 0.01, 200)],
                                 capture_output=True, text=True)
        self.assertEqual(res.returncode, 1)
        self.assertIn(f"findings: {nv}: a sample window of 0 t0 (a single frame)", res.stderr)

    def test_inertial_branch_is_the_branch_not_the_whole_curve(self):
        def verdict(branch):
            with tempfile.TemporaryDirectory() as scene:
                nv = os.path.join(scene, "theta24", "flow")
                stage(nv, 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
                with open(os.path.join(nv, "flowcurve.json"), "w") as f:
                    json.dump({"misfit": 0.01, "phi_c_used": 0.59, "master": {"constants_source": "test"},
                               "inertial_branch": branch}, f)
                return {r["finding"]: r["verdict"] for r in run(scene, "24", "0.1")}[
                    "NV: data on the inertial branch of the flow curve"]
        self.assertEqual(verdict({"rms_log_misfit": 0.1, "points_below_phi_c": 40, "usable_points": 43}),
                         "consistent")
        # the whole master curve fits (misfit 0.01), but most bins lie above phi_c
        self.assertEqual(verdict({"rms_log_misfit": 0.1, "points_below_phi_c": 10, "usable_points": 43}),
                         "not consistent")
        self.assertEqual(verdict({"rms_log_misfit": 0.9, "points_below_phi_c": 43, "usable_points": 43}),
                         "not consistent")

    def test_nv_steadiness_from_flow_check(self):
        def check(drift, steady):
            return {"window": [1800.0, 2000.0], "t_max": 2.0, "steady": steady, "dumps": {"steady": steady},
                    "thermo": {"u_x": {"relative_drift": drift, "slope_over_se": 9.0, "tolerance": 0.005},
                               "ke": {"relative_drift": 2 * drift, "slope_over_se": 9.0, "tolerance": 0.01}}}
        name = "NV control steady over its sample window (precondition)"
        with tempfile.TemporaryDirectory() as scene:
            nv = os.path.join(scene, "theta24", "flow")
            stage(nv, 1, lambda p: 10.0, lambda p: 0.57, lambda p: 4.0)
            self.assertEqual(self.row(scene, name)["verdict"], "not measured")
            for drift, steady, verdict in ((0.011, False, "not consistent"), (0.001, True, "consistent")):
                with open(os.path.join(nv, "flow-check.json"), "w") as f:
                    json.dump(check(drift, steady), f)
                row = self.row(scene, name)
                self.assertEqual(row["verdict"], verdict)
                # an older flow-check.json without relative_drift_se: drift / (slope / SE)
                self.assertIn(f"u_x {drift:+.2%} +/- {drift / 9:.2%}", row["measured"])
            # an older file called a drift of 0.4 % +/- 0.8 % (0.5 SE) steady: the rule stated
            # (the SE at most the tolerance) does not, and the row says whose verdict differs
            fc = check(0.004, True)
            fc["thermo"]["u_x"]["slope_over_se"] = 0.5
            with open(os.path.join(nv, "flow-check.json"), "w") as f:
                json.dump(fc, f)
            row = self.row(scene, name)
            self.assertEqual(row["verdict"], "not consistent")
            self.assertIn("the flow-check file says steady (an earlier rule)", row["measured"])
            # the drift's SE shown, ">=" where its blocking analysis found no plateau
            fc = check(0.001, True)
            fc["thermo"]["u_x"].update(relative_drift_se=0.002, se_plateau=False)
            fc["thermo"]["ke"].update(relative_drift_se=0.003, se_plateau=True)
            with open(os.path.join(nv, "flow-check.json"), "w") as f:
                json.dump(fc, f)
            measured = self.row(scene, name)["measured"]
            self.assertIn("u_x +0.10% +/- >=0.20% (+9.0 SE)", measured)
            self.assertIn("KE +0.20% +/- 0.30% (+9.0 SE)", measured)

    def row(self, scene, name):
        return {r["finding"]: r for r in run(scene, "24", "0.1")}[name]


if __name__ == "__main__":
    unittest.main()
