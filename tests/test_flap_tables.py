"""NASA TN D-7856 Appendix C, Tables 2-25 (gamma = 5), cell by cell, with h9's own FE blade modes.

Criteria of issue 6: the P = inf rows within +-0.0001 in every readable cell; every readable cell with
mu <= 0.5 within 1 % or +-0.0005, whichever is larger. Cells that miss the second criterion are listed
in KNOWN_GAPS, with their causes in results/flap/tables.md ("Remaining differences and their causes").
h9 uses the exact rotating FE modes where the report used the approximation of its ref. 23. The gaps at
P = 1.02 ... 1.12 (Tables 2-12) and at P = 1.15 with theta_q >= 0 (Tables 15, 18) follow the mode
shapes, not the second mode's frequency: shifting nu_2 alone by -0.3 ... +0.3 per rev leaves them, while the
exact shapes of a blade 0.005 higher in P remove most. The theta_q = -inf cells of the alpha_c tables are
printed as 0, but the exact limit is not 0: the alpha_c forcing ~ U_T cannot be cancelled by a pitch
change ~ U_T^2 (the theta forcings can, and give 0).
The test fails if a listed cell starts to agree or an unlisted one stops agreeing.

Tables 26-49 (gamma = 10) are withheld: only their grid is tested, with checks of h9's predictions
there that need no reference values (gamma drops out at P = inf; the rigid blade's Lock-number scaling).
"""

from functools import cache

import numpy as np
import pytest

from h9.flap import DERIVATIVES, Aerodynamics, derivatives, reproduce_all, solve, tables
from h9.flap.blade import rigid_blade
from h9.flap.blade_modes import uniform_cantilever

KNOWN_GAPS = {
    (2, 1.04, 0.5), (2, 1.08, 0.5), (3, 1.08, 0.4), (3, 1.08, 0.5), (3, 1.12, 0.5), (5, 1.04, 0.4), (5, 1.04, 0.5),
    (5, 1.08, 0.3), (5, 1.08, 0.4), (5, 1.08, 0.5), (6, 1.12, 0.5), (8, 1.08, 0.5), (11, 1.02, 0.5),
    (11, 1.04, 0.5), (11, 1.08, 0.4), (11, 1.08, 0.5), (11, 1.12, 0.5), (12, 1.08, 0.5),
    (15, 0.8, 0.3), (15, 0.8, 0.4), (15, 0.8, 0.5), (15, 0.7, 0.3), (15, 0.7, 0.4), (15, 0.7, 0.5), (15, 0.6, 0.4),
    (15, 0.6, 0.5), (15, 0.5, 0.5), (15, 0.4, 0.5), (15, 0.3, 0.5), (15, 0.2, 0.5), (15, 0.1, 0.5), (15, 0.0, 0.5),
    (15, -0.1, 0.5), (18, 0.8, 0.5), (18, 0.7, 0.5), (18, 0.6, 0.5), (18, 0.5, 0.5), (18, 0.4, 0.5),
    (18, 0.3, 0.5), (23, -np.inf, 0.2), (23, -np.inf, 0.3), (23, -np.inf, 0.4), (23, -np.inf, 0.5),
    (24, -np.inf, 0.3), (24, -np.inf, 0.4), (24, -np.inf, 0.5),
}


NO_FLAPPING_GAPS = {(2, 1.0), (3, 0.6)}
"""P = inf cells off by more than 0.0001 (2 of 128 readable). The report truncates its last digit
(126 of 128 cells lie 0 ... 0.0001 beyond the print, only 96 within rounding). Table 2, mu = 1.0:
printed 0.3235, h9 0.32388, the closed form without flapping (likely an OCR 8 -> 5 of 0.3238). Table 3,
mu = 0.6: printed -0.0930, h9 -0.0931008, 8e-7 beyond the truncation: below the quadrature uncertainty
of the report (an unsplit radial rule moves it by 1e-6 ... 2e-6), not an azimuth or tip-loss matter."""


@cache
def h9_grid(row_name: str) -> dict[tuple[float, float], dict[str, float]]:
    """All derivatives on the grid of the P tables (theta_q = 0) or the theta_q tables (P = 1.15)."""
    t = tables.table(2 if row_name == "P" else 14)
    mu = list(t.mu)
    if row_name == "P":
        res = derivatives(list(t.rows), [5.0], mu, [0.0])
        return {(r["P"], r["mu"]): r for r in res.records}
    res = derivatives([1.15], [5.0], mu, list(t.rows))
    return {(r["theta_q"], r["mu"]): r for r in res.records}


def h9_values(t: tables.Table) -> np.ndarray:
    grid = h9_grid(t.row_name)
    return np.array([[grid[(row, mu)][t.quantity] for mu in t.mu] for row in t.rows])


def test_tables_shipped_with_the_package():
    assert tables.numbers() == list(range(2, 26))
    t = tables.table(2)
    assert t.quantity == "CT_theta0" and t.gamma == 5.0 and t.row_name == "P"
    assert t.values.shape == (23, 11) and np.isinf(t.rows[-1])
    assert t.repaired[0, 7] and np.isnan(t.values[0, 10])  # doubtful.csv: 0.2R81 -> 0.2881; missing cell
    assert tables.table(14).fixed == {"P": 1.15}


@pytest.mark.parametrize("number", range(2, 14))
def test_no_flapping_rows(number):
    """P = inf: every readable cell to +-0.0001 (tip loss B = 0.97, full reversed flow, the report's alpha_c)."""
    t = tables.table(number)
    assert np.isinf(t.rows[-1])
    ref = t.values[-1]
    ok = ~np.isnan(ref)
    assert ok.sum() >= 9
    off = {(number, float(mu)) for mu, d, good in zip(t.mu, np.abs(h9_values(t)[-1] - ref), ok) if good and d > 1e-4}
    assert off == {g for g in NO_FLAPPING_GAPS if g[0] == number}


def test_no_flapping_gaps_are_converged_in_azimuth():
    """The two P = inf misses are no azimuth-quadrature effect: IN = 32 and 256 agree to 2e-6 (the radial
    integrals are exact), far below their distance from the printed values (3.8e-4 and 1.0e-4)."""
    for number, mu in NO_FLAPPING_GAPS:
        t = tables.table(number)
        h32, h256 = (solve(None, t.gamma, mu, n_points=n).derivatives()[t.quantity] for n in (32, 256))
        printed = t.values[-1, list(t.mu).index(mu)]
        assert abs(h256 - h32) < 2e-6 and abs(h32 - printed) > 50 * abs(h256 - h32)


@pytest.mark.parametrize("number", range(2, 26))
def test_cells_up_to_mu_half(number):
    t = tables.table(number)
    h = h9_values(t)
    tol = np.maximum(0.01 * np.abs(t.values), 0.0005)
    readable = ~np.isnan(t.values) & (t.mu[None, :] <= 0.5)
    bad = readable & (np.abs(h - t.values) > tol)
    failing = {(number, float(t.rows[i]), float(t.mu[k])) for i, k in zip(*np.nonzero(bad))}
    known = {g for g in KNOWN_GAPS if g[0] == number}
    assert failing == known, f"unexpected: {sorted(failing - known)}; now agreeing: {sorted(known - failing)}"
    assert readable.sum() - len(known) >= 0.85 * readable.sum()


def test_alpha_c_reading_decided_by_the_tables():
    """The tables' alpha_c cells fit the report reading (mu sin psi U_T / 2), not the uniform inflow one."""
    t = tables.table(11)  # CT_alpha_c
    mu = [0.1, 0.5, 1.0]
    cols = [list(t.mu).index(m) for m in mu]
    printed = t.values[-1, cols]
    for form, close in (("report", True), ("uniform", False)):
        res = derivatives([np.inf], [5.0], mu, aero=Aerodynamics(alpha_c=form))
        h = np.array([r["CT_alpha_c"] for r in res.records])
        assert (np.abs(h - printed).max() <= 1e-4) == close, (form, h, printed)


def test_layout_constants_are_those_of_the_shipped_tables():
    """QUANTITIES, MU and P_ROWS (written from the report's Appendix C) match Tables 2-13 and 14-25."""
    for start in (2, 14):
        assert tuple(tables.table(n).quantity for n in range(start, start + 12)) == tables.QUANTITIES
    assert sorted(tables.QUANTITIES) == sorted(DERIVATIVES)
    assert all(np.array_equal(tables.table(n).mu, tables.MU) for n in tables.numbers())
    assert np.array_equal(tables.table(2).rows, tables.P_ROWS)


def test_grid_of_the_withheld_tables():
    """Tables 26-49: gamma = 10, the 12 quantities twice in the report's order, rows P then theta_q, no values."""
    grids = [tables.grid(n) for n in range(26, 50)]
    assert [g.number for g in grids] == list(tables.WITHHELD)
    assert all(g.gamma == 10.0 and g.shape == (23, 11) and not isinstance(g, tables.Table) for g in grids)
    assert [g.quantity for g in grids] == 2 * list(tables.QUANTITIES)
    assert [g.row_name for g in grids] == 12 * ["P"] + 12 * ["theta_q"]
    assert grids[0].fixed == {"theta_q": 0.0} and grids[12].fixed == {"P": 1.15}
    assert all(np.array_equal(g.rows, tables.P_ROWS) for g in grids[:12])
    q = grids[12].rows
    assert all(np.array_equal(g.rows, q) for g in grids[12:])
    assert np.allclose(q[:18], np.linspace(0.5, -1.2, 18), atol=1e-15) and q[5] == 0.0
    assert list(q[18:]) == [-1.4, -2.0, -3.0, -10.0, -np.inf]
    assert tables.grid(14) is tables.table(14)
    for bad in (1, 50):
        with pytest.raises(ValueError):
            tables.grid(bad)


def test_gamma_drops_out_without_flapping():
    """P = inf (no flapping): the loads follow from the prescribed pitch and inflow alone, so the last rows of
    Tables 26-37 (gamma = 10) equal those of Tables 2-13 (gamma = 5) to 1e-12. In hover CT_theta0 = B^3 / 6
    at every P (theta_q = 0: steady coning changes no blade velocity), for gamma = 10 as for 5."""
    h10 = reproduce_all([tables.grid(n) for n in range(26, 38)])
    h5 = reproduce_all([tables.table(n) for n in range(2, 14)])
    for a, b in zip(h10, h5):
        assert np.abs(a[-1] - b[-1]).max() <= 1e-12
    assert np.abs(h10[0][:, 0] - 0.97**3 / 6).max() < 1e-12


@pytest.mark.parametrize("P,grows", [(1.15, False), (1.4, True)])
def test_hover_cyclic_moments_follow_the_rigid_lock_number_scaling(P, grows):
    """Hover, theta_q = 0, cyclic theta_c. Table 1's rigid spring-restrained blade: a1 = C / D, b1 = 1 / D with
    C = 8 (P^2 - 1) / gamma, D = 1 + C^2, hub moments CL = -(C/16) b1, CM = -(C/16) a1. So CM / CL = C, halved
    from gamma = 5 to 10, and |CL| ~ C / (1 + C^2) falls with gamma where C < 1 (P = 1.15: C = 0.58 -> 0.29 with
    the tip loss, gamma B^4 for gamma) but rises where C > 1 at gamma = 5 (P = 1.4: C = 1.74 -> 0.87).

    h9's rigid blade (B = 0.97) gives CM / CL = 8 (P^2 - 1) / (gamma B^4) to 1e-12. The elastic Appendix C blade
    (the tables' model) must follow in sign and trend: CL, CM < 0, |CL| falling at P = 1.15 and rising at 1.4,
    and CM / CL halving within 10 %. Not exactly: the bent mode's hub moment is not the spring moment times
    flapping alone (its root inertia integral differs from its generalised mass); h9 gives 0.533 at P = 1.15
    with J = 1 and J = 2 alike, so it is not the second mode."""
    def lag(d: dict[str, float]) -> float:
        return d["CM_theta_c"] / d["CL_theta_c"]

    for g in (5.0, 10.0):
        assert lag(solve(rigid_blade(P), g, 0.0).derivatives()) == pytest.approx(
            8 * (P**2 - 1) / (g * 0.97**4), abs=1e-12)
    d5, d10 = (solve(uniform_cantilever(P), g, 0.0).derivatives() for g in (5.0, 10.0))
    assert max(d5["CL_theta_c"], d5["CM_theta_c"], d10["CL_theta_c"], d10["CM_theta_c"]) < 0
    assert (abs(d10["CL_theta_c"]) > abs(d5["CL_theta_c"])) == grows
    assert abs(d10["CM_theta_c"]) < abs(d5["CM_theta_c"])
    assert lag(d10) / lag(d5) == pytest.approx(0.5, rel=0.1)
