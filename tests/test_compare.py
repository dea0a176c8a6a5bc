"""h9 compare: the paper's damping beside h9's, the summary over the judged modes, frozen only."""

import csv
import io

import pytest

from h9.cli import main
from h9.compare import JUDGED_MODES, compare_table
from h9.reference.paper import TABLES, TOOLS, paper_table


def test_judged_modes_cover_every_table_within_its_rows():
    assert set(JUDGED_MODES) == set(TABLES)
    for number, (first, last, left_out) in JUDGED_MODES.items():
        assert 1 <= first < last <= len(paper_table(number)) and left_out


@pytest.fixture(scope="module")
def table3():
    return compare_table(3)


def test_summary_of_table3_is_the_readmes(table3):
    """Table 3 within 0.026 % of GYRBLAD (2.T), over its 19 modes with a frequency (1.F, 1.L are 0 Hz)."""
    s = table3.summary("fem")
    assert (s.n_modes, s.max_mode) == (19, "2.T")
    assert s.max_abs_pct == pytest.approx(0.0259, abs=5e-5) and s.rms_pct < s.max_abs_pct
    assert s.max_abs_damping < 1e-6
    lines = table3.summary_lines()
    assert lines[0].startswith("Summary, modes 1-21 of 21, the ones the tests judge") and "19 of them" in lines[0]
    assert len(lines) == 1 + len(TOOLS)
    assert "h9 vs GYRBLAD (FEM): max |diff| 0.0259 % (mode 2.T), rms 0.0060 %" in lines[1]


def test_paper_damping_is_printed_beside_h9s(table3):
    """GYRBLAD prints its two 0 Hz hinge modes with damping +1 and -1, SIMPACK both with +1."""
    rows = table3.rows()
    assert [(r["fem_damping"], r["mbs_damping"]) for r in rows[:2]] == [(1.0, 1.0), (-1.0, 1.0)]
    md = table3.markdown()
    assert "| GYRBLAD damping |" in md and "| 1.L | 1.L | +0.0000 | 0.0000 | 0.0000 | -1.0000 |" in md
    assert md.rstrip().endswith(table3.summary_lines()[-1])


def test_compare_csv_has_the_paper_damping(capsys):
    assert main(["compare", "table5", "--format", "csv"]) == 0
    header = next(csv.reader(io.StringIO(capsys.readouterr().out)))
    assert header[:4] == ["mode", "h9_label", "h9_freq_hz", "h9_damping"]
    expected = []
    for t in TOOLS:
        expected += [f"{t}_freq_hz", f"{t}_damping", f"diff_{t}_pct"]
    assert header[4:] == expected


@pytest.mark.parametrize("analysis", ["mbc", "floquet"])
def test_compare_refuses_exact_analyses(capsys, analysis):
    """The paper's tables are frozen-time results: pairing exact modes with them by index is meaningless."""
    assert main(["compare", "table8", "--analysis", analysis]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"--analysis {analysis}" in err and "frozen" in err


def test_compare_table8_summary(capsys):
    """The README's numbers: Table 8 modes 8-54 within 0.19 % of GYRBLAD (mode 23), rms 0.050 %."""
    assert main(["compare", "table8"]) == 0
    out = capsys.readouterr().out
    assert "Summary, modes 8-54 of 54" in out and "47 of them" in out
    assert "* h9 vs GYRBLAD (FEM): max |diff| 0.1893 % (mode 23), rms 0.0499 %" in out
