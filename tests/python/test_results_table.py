"""The main job's results table fits 120 columns and keeps every word of every cell."""

from ims_cosim.metrics import Claim
from ims_cosim.reproduce import TABLE_WIDTH, fit_table


def test_a_wide_table_is_wrapped_into_120_columns_without_losing_words():
    header = ["case", "claim", "runs", "target", "gauss-seidel", "jacobi"]
    c = Claim(
        2,
        "TV(P1) over [1.8, 2.5] s after the velocity jump with the dither",
        "C3/C1",
        17.3,
        ">= p_min + 0.1 MPa = 0.12 MPa or more",
        True,
        "",
        detail="0.1234 / 2.345 MPa and more",
    )
    rows = [[c.case, c.name, c.runs, c.target, f"{c.fmt_value()} {c.verdict}", f"{c.fmt_value()} {c.verdict}"]] * 3
    lines = fit_table(header, rows)
    assert max(len(line) for line in lines) <= TABLE_WIDTH
    words = " ".join(lines).split()
    for cell in rows[0]:
        for w in str(cell).split():
            assert w in words, w


def test_a_narrow_table_is_left_alone():
    lines = fit_table(["a", "b"], [["1", "x y"]])
    assert lines == ["a  b", "------", "1  x y"]
