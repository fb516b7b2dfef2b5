"""SPEC.md 7's master curve and scaling, the one Python statement of them (chutepost's is
postproc/src/cg/flowcurve.cpp): the same expressions serve floats (the findings) and
numpy arrays (the fit in master_fit), so they use only arithmetic and abs.

    P* = P^ / |phi - phi_c|^(2/3),   g* = g^ / |phi - phi_c|^(4/3)
    quasi-static branch (phi > phi_c):  P* = a_QS + a_int g*^(1/2)
    inertial branch (phi < phi_c):      1 / P* = 1 / (b^2 g*^2) + 1 / (a_int g*^(1/2))
"""


def scaled(phi, p_hat, g_hat, phi_c):
    """(P*, g*) of a point, or of arrays of points; divides by zero at phi = phi_c (the
    caller decides what such a point means)."""
    dphi = abs(phi - phi_c)
    return p_hat / dphi ** (2 / 3), g_hat / dphi ** (4 / 3)


def inertial(g_star, a_int, b):
    """P* on the branch below phi_c."""
    return 1.0 / (1.0 / (b * b * g_star ** 2) + 1.0 / (a_int * g_star ** 0.5))


def quasi_static(g_star, a_qs, a_int):
    """P* on the branch above phi_c."""
    return a_qs + a_int * g_star ** 0.5
