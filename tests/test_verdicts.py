"""The verdict machinery and every cell's verdicts, fed synthetic numbers on
both sides of each threshold: the verdict must flip with the numbers."""

from __future__ import annotations

import math

import pytest

from sphref.study import lamb_oseen, rigid_rotation, spin_down, static, verdicts, vortex_pair
from sphref.study.verdicts import (
    ACCURATE_PERCENT,
    AGREES,
    DIFFERS,
    FACTOR,
    NOT_REPRODUCED,
    SAME_CURVE_PP,
    TREND,
)

#: a step inside / outside a threshold
IN, OUT = 0.9, 1.1


# ---------------------------------------------------------------------------
# the elementary judgements
# ---------------------------------------------------------------------------


def test_same_size_flips_at_the_factor() -> None:
    assert verdicts.same_size(FACTOR * IN, 1.0) and verdicts.same_size(1.0, FACTOR * IN)
    assert not verdicts.same_size(FACTOR * OUT, 1.0) and not verdicts.same_size(1.0, FACTOR * OUT)
    assert not verdicts.same_size(0.0, 1.0) and not verdicts.same_size(math.nan, 1.0)


def test_trend_flips_at_the_margin() -> None:
    assert verdicts.trend(1.0, 1.0 - TREND * OUT) == "falls"
    assert verdicts.trend(1.0, 1.0 - TREND * IN) == "flat"
    assert verdicts.trend(1.0, 1.0 + TREND * OUT) == "grows"
    with pytest.raises(ValueError, match="positive finite first value"):
        verdicts.trend(0.0, 1.0)


def test_curve_distance_uses_common_times_only() -> None:
    a = ([0.0, 1.0, 2.0], [0.0, 1.0, 2.0])
    b = ([1.0, 2.0, 3.0], [1.5, 2.0, 9.0])
    assert verdicts.curve_distance_pp(a, b) == pytest.approx(0.5)
    assert math.isnan(verdicts.curve_distance_pp(a, ([5.0], [0.0])))


def test_printed_values_and_accuracy_flip() -> None:
    assert verdicts.printed_values("c", [("x", FACTOR * IN, 1.0)]).verdict == AGREES
    assert verdicts.printed_values("c", [("x", FACTOR * OUT, 1.0)]).verdict == DIFFERS
    assert verdicts.accuracy("c", {"x": ACCURATE_PERCENT * IN}).verdict == AGREES
    assert verdicts.accuracy("c", {"x": -ACCURATE_PERCENT * OUT}).verdict == DIFFERS
    with pytest.raises(ValueError, match="at least one cell"):
        verdicts.printed_values("c", [("x", None, 1.0)])


def test_verdict_words_are_checked_and_a_line_says_word_claim_and_evidence() -> None:
    with pytest.raises(ValueError, match="verdict must be one of"):
        verdicts.Verdict("claim", "fine", "why")
    with pytest.raises(ValueError, match="must not contain"):
        verdicts.Verdict("a — b", AGREES, "why")
    found = verdicts.Verdict("Fig. 3: L is constant", NOT_REPRODUCED, "L moved by 2 %.")
    assert found.line() == "**Verdict: not reproduced** — Fig. 3: L is constant — L moved by 2 %."
    preamble = verdicts.preamble()
    for word in verdicts.VOCABULARY:
        assert f"**{word}**" in preamble
    assert f"{FACTOR:g}" in preamble and f"{SAME_CURVE_PP:g} percentage points" in preamble


# ---------------------------------------------------------------------------
# each cell's verdicts
# ---------------------------------------------------------------------------


def _words(found: list[verdicts.Verdict]) -> list[str]:
    return [v.verdict for v in found]


def test_constant_velocity_verdict_flips_at_roundoff() -> None:
    assert _words(static.constant_velocity_verdicts([0.0, verdicts.ROUNDOFF * IN])) == [AGREES]
    assert _words(static.constant_velocity_verdicts([verdicts.ROUNDOFF * OUT])) == [NOT_REPRODUCED]


def test_table_i_verdicts_flip() -> None:
    near = [(10, "monaghan", 0.0, None), (10, "morris", 0.366 * IN, 0.366)]
    far = [(10, "monaghan", 1e-3, None), (10, "morris", 0.366 * FACTOR * OUT, 0.366)]
    assert _words(static.table_i_verdicts(near, {"morris": (5.5 / FACTOR * OUT, 5.5)})) == [AGREES] * 3
    assert _words(static.table_i_verdicts(far, {"morris": (5.5 / FACTOR * IN, 5.5)})) == [
        NOT_REPRODUCED,
        DIFFERS,
        NOT_REPRODUCED,
    ]


def _rotation_row(
    model: str, re: float, paper_re: float, l_drift: float, k_drift: float
) -> dict[str, object]:
    return {
        "key": model,
        "model": {"monaghan": "MCGVT", "morris": "MVT", "takeda": "TVT"}[model],
        "nr": 22,
        "bc": "fb",
        "status": "ok",
        "re": re,
        "re_paper": paper_re,
        "l_drift": l_drift,
        "k_drift": k_drift,
        "profile_err": 1.0,
    }


@pytest.mark.parametrize("table", ["II", "III"])
def test_rigid_rotation_table_verdicts_flip(table: str) -> None:
    constant = [
        _rotation_row("monaghan", 1.0 * IN, 1.0, 1e-3, 1e-3),
        _rotation_row("morris", 1.0, 1.0, 1e-3 * FACTOR * OUT, 1e-3 * FACTOR * OUT),
    ]
    drifting = [
        _rotation_row("monaghan", FACTOR * OUT, 1.0, 1e-3, 1e-3),
        _rotation_row("morris", 1.0, 1.0, 1e-3 * FACTOR * IN, 1e-3 * FACTOR * OUT),
    ]
    words_a = _words(rigid_rotation.table_verdicts(table, constant))
    words_b = _words(rigid_rotation.table_verdicts(table, drifting))
    assert words_a[0] == AGREES and words_b[0] == DIFFERS  # printed max RE
    assert (len(words_a) == 2) == (table == "II")  # Fig. 2's profile: Table II's setting only
    # Figs 3 and 5 are judged in their own setting (rigid_rotation.figs_verdicts), not here
    assert not any("Figs 3" in v.claim for v in rigid_rotation.table_verdicts(table, constant))


def test_angular_momentum_level_verdict_flips_at_the_papers_axis() -> None:
    low, high = rigid_rotation.paper.FIG3_ANGULAR_MOMENTUM_AXIS
    readings = rigid_rotation.readings_verdicts([{"nr": 44, "ours": high + 0.01, "centre_ring": low + 0.01}])
    assert _words(readings) == [DIFFERS, AGREES]
    below = rigid_rotation.readings_verdicts([{"nr": 44, "ours": high - 0.01, "centre_ring": low - 0.01}])
    assert _words(below) == [AGREES, DIFFERS]


def test_layout_readings_bracket_the_continuum() -> None:
    (row,) = rigid_rotation.initial_angular_momentum_readings((44,))
    # rings 1..nr reach half a spacing beyond R, rings 1..nr-1 half a spacing inside it
    assert row["centre_ring"] < math.pi / 2 < row["ours"]


def test_viscosity_sentence_follows_the_exponent() -> None:
    def rows(ratio: float) -> list[dict[str, object]]:
        return [{"term": "morris", "nu": 0.005, "re": 0.1}, {"term": "morris", "nu": 0.02, "re": 0.1 * ratio}]

    assert "falls as nu rises" in rigid_rotation.viscosity_sentence(rows(0.5))
    assert "grows with nu" in rigid_rotation.viscosity_sentence(rows(2.0))
    assert "hardly depends" in rigid_rotation.viscosity_sentence(rows(1.0))


def test_spin_down_verdicts_flip() -> None:
    def rows(mcgvt: tuple[float, float], tvt: float) -> list[dict[str, object]]:
        return [
            {"model": "MCGVT", "nr": 22, "rms": mcgvt[0]},
            {"model": "MVT", "nr": 22, "rms": 0.01},
            {"model": "TVT", "nr": 22, "rms": tvt},
            {"model": "MCGVT", "nr": 44, "rms": mcgvt[1]},
            {"model": "MVT", "nr": 44, "rms": 0.005},
            {"model": "TVT", "nr": 44, "rms": tvt / 2},
        ]

    paper_like = _words(
        spin_down.comparison_verdicts(rows((0.01, 0.01 * (1 + TREND * OUT)), 0.01 * FACTOR * OUT))
    )
    unlike = _words(spin_down.comparison_verdicts(rows((0.03, 0.01), 0.01 * FACTOR * IN)))
    assert paper_like == [AGREES, AGREES, AGREES, AGREES, AGREES]
    assert unlike == [DIFFERS, NOT_REPRODUCED, NOT_REPRODUCED, AGREES, AGREES]


def _curve(offset: float) -> tuple[list[float], list[float]]:
    t = [0.0, 5.0, 10.0]
    return t, [0.0, 0.5 + offset, 0.5 + offset]


def test_lamb_oseen_table_v_verdicts_flip() -> None:
    rows = [
        {"case": 4, "D": 24.8, "n": 13038, "n_paper": 13038, "status": "ok", "term": "morris (MVT)",
         "err_max": ACCURATE_PERCENT * IN},
        {"case": 4, "D": 24.8, "n": 13038, "n_paper": 13038, "status": "ok", "term": "monaghan (MCGVT)",
         "err_max": ACCURATE_PERCENT * IN},
    ]  # fmt: skip
    same = {
        (4, "circle", 24.8, 0.2, "morris"): _curve(0.0),
        (4, "circle", 24.8, 0.2, "monaghan"): _curve(0.1),
    }
    apart = {
        (4, "circle", 24.8, 0.2, "morris"): _curve(0.0),
        (4, "circle", 24.8, 0.2, "monaghan"): _curve(1.0),
    }
    assert _words(lamb_oseen.table_v_verdicts(rows, same)) == [AGREES, AGREES, AGREES]
    rows[1] = {**rows[1], "err_max": ACCURATE_PERCENT * OUT, "n": 13000}
    assert _words(lamb_oseen.table_v_verdicts(rows, apart)) == [DIFFERS, DIFFERS, NOT_REPRODUCED]


def test_lamb_oseen_domain_verdicts_flip() -> None:
    def curves(
        small: float, big: float
    ) -> dict[tuple[int, str, float, float, str], tuple[list[float], list[float]]]:
        return {
            (1, "circle", 12.4, 0.2, "morris"): _curve(small),
            (4, "circle", 24.8, 0.2, "morris"): _curve(0.0),
            (6, "circle", 49.6, 0.2, "morris"): _curve(big),
        }

    assert _words(lamb_oseen.domain_verdicts(curves(SAME_CURVE_PP * OUT, SAME_CURVE_PP * IN))) == [
        AGREES,
        AGREES,
    ]
    assert _words(lamb_oseen.domain_verdicts(curves(SAME_CURVE_PP * IN, SAME_CURVE_PP * OUT))) == [
        NOT_REPRODUCED,
        NOT_REPRODUCED,
    ]


def test_reynolds_verdicts_flip() -> None:
    def rows(err: float, decay: float) -> list[dict[str, object]]:
        return [{"re": 1000.0, "err": err, "decay_ours": decay, "decay_exact": 1.0}]

    assert _words(lamb_oseen.reynolds_verdicts(rows(ACCURATE_PERCENT * IN, 1 / FACTOR * OUT))) == [
        AGREES,
        AGREES,
    ]
    assert _words(lamb_oseen.reynolds_verdicts(rows(ACCURATE_PERCENT * OUT, 1 / FACTOR * IN))) == [
        DIFFERS,
        DIFFERS,
    ]


def test_vortex_pair_terms_verdicts_flip() -> None:
    def rows(err: float, tvt: float) -> list[dict[str, object]]:
        return [
            {"term": "morris (MVT)", "err_max": err, "status": "ok", "t_err_max": 6.0},
            {"term": "monaghan (MCGVT)", "err_max": err, "status": "ok", "t_err_max": 6.0},
            {"term": "takeda (TVT)", "err_max": tvt, "status": "ok", "t_err_max": 6.0},
        ]

    assert _words(vortex_pair.terms_verdicts(rows(1.0, FACTOR * OUT))) == [AGREES, AGREES]
    assert _words(vortex_pair.terms_verdicts(rows(ACCURATE_PERCENT * OUT, ACCURATE_PERCENT * OUT))) == [
        DIFFERS,
        NOT_REPRODUCED,
    ]


def test_vortex_pair_variants_verdicts_flip() -> None:
    def rows(moved: float, linear_ratio: float, gain: float) -> list[dict[str, object]]:
        base = {"variant": "baseline: Tait gamma 7", "err_max": 5.0, "err_3_5": 2.0, "diff_base": 0.0}
        return [
            base,
            {"variant": "Tait gamma 1", "err_max": 5.0, "err_3_5": 2.0, "diff_base": moved},
            {
                "variant": "linear EOS (eq. 22)",
                "err_max": 6.0,
                "err_3_5": 2.0 * linear_ratio,
                "diff_base": 1.0,
            },
            {
                "variant": "initial relaxation (K < K0/10)",
                "err_max": 5.0 - gain,
                "err_3_5": 2.0,
                "diff_base": 1.0,
            },
            {"variant": "MLS density re-initialisation every 10 steps", "err_max": 5.0, "diff_base": moved},
        ]

    like = _words(
        vortex_pair.variants_verdicts(rows(SAME_CURVE_PP * IN, (1 + FACTOR) / 2, SAME_CURVE_PP * IN))
    )
    assert like == [AGREES, AGREES, AGREES, AGREES]
    unlike = _words(
        vortex_pair.variants_verdicts(rows(SAME_CURVE_PP * OUT, FACTOR * OUT, SAME_CURVE_PP * OUT))
    )
    assert unlike == [NOT_REPRODUCED, DIFFERS, NOT_REPRODUCED, NOT_REPRODUCED]
    better = _words(vortex_pair.variants_verdicts(rows(0.0, IN, 0.0)))
    assert better[1] == NOT_REPRODUCED  # the linear EOS not worse at all


def test_vortex_pair_reading_verdict_flips_with_the_merger_time() -> None:
    assert _words(vortex_pair.reading_verdicts([{"reading": "nu = 0.01 (x)", "merger": 120.0}])) == [AGREES]
    assert _words(vortex_pair.reading_verdicts([{"reading": "nu = 0.01 (x)", "merger": 90.0}])) == [
        NOT_REPRODUCED
    ]


def test_variant_run_folders_are_named_after_the_variant() -> None:
    assert vortex_pair.run_slug("linear EOS (eq. 22)") == "linear-eos"
    assert vortex_pair.run_slug("baseline: Tait gamma 7") == "baseline"
    assert vortex_pair.run_slug("Delta rho = 0 (no background pressure)") == "delta-rho-0"
    with pytest.raises(ValueError, match="label must contain"):
        vortex_pair.run_slug("(only a parenthesis)")


def test_nr526_verdict_flips_and_skips_tvt() -> None:
    def row(err: float) -> dict[str, object]:
        return {"err_max": err, "status": "ok"}

    from sphref.study.result import Text, Verdicts

    def words(term: str, judged: dict[str, object]) -> list[str]:
        (block,) = vortex_pair.nr526_verdict_blocks(term, judged)
        assert isinstance(block, Verdicts)
        return _words(list(block.items))

    assert words("morris", row(ACCURATE_PERCENT * IN)) == [AGREES]
    assert words("monaghan", row(ACCURATE_PERCENT * OUT)) == [DIFFERS]
    (tvt,) = vortex_pair.nr526_verdict_blocks("takeda", row(1.0))
    assert isinstance(tvt, Text) and "No verdict" in tvt.markdown
    (unfinished,) = vortex_pair.nr526_verdict_blocks("morris", {"err_max": None, "status": "blew-up"})
    assert isinstance(unfinished, Text) and "did not finish" in unfinished.markdown
