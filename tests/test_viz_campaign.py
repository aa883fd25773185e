"""The figures of an engine cross-check campaign (`benchmarks.campaign_figures`)."""

from __future__ import annotations

import pytest

from benchmarks.campaign_figures import plot_campaign


def _block(name: str, s: float, mean: float, ci: float | None) -> dict[str, object]:
    low = None if ci is None else mean - ci
    high = None if ci is None else mean + ci
    return {"block": name, "s": s, "difference_mean": mean, "ci_low": low, "ci_high": high}


def test_campaign_figures_draw_the_blocks_with_a_ci_and_every_default_seed(tmp_path):
    summary = {
        "blocks": [
            _block("default", 0.0, 0.01, 0.002),
            _block("default", 0.2, 0.02, None),
            _block("damping=1", 0.2, 0.03, 0.004),
            _block("friction=1", 0.2, 0.01, None),
        ]
    }
    rows = [
        {"block": "default", "s": 0.0, "phi_native": 0.18, "phi_engine_union": 0.19},
        {"block": "default", "s": 0.2, "phi_native": 0.16, "phi_engine_union": 0.18},
        {"block": "damping=1", "s": 0.2, "phi_native": 0.10, "phi_engine_union": 0.30},
    ]
    others = [b for b in summary["blocks"] if b["block"] != "default"]
    difference, porosity = plot_campaign(
        tmp_path, summary, rows, engine="pymunk",
        sensitivity=[(0.01, b) for b in others],
        native_label="native", engine_label="engine", legend_columns=2,
    )  # fmt: skip
    assert (tmp_path / "difference.png").stat().st_size > 0
    assert (tmp_path / "porosity.png").stat().st_size > 0
    ax = difference.axes[0]
    # the default line and the one sensitivity block with a CI; friction=1 has none
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "default parameters",
        "damping=1",
    ]
    assert ax.get_ylabel() == "porosity pymunk - native (95% CI)"
    ax = porosity.axes[0]
    # only the default block's seeds: limits 0.005 beyond their extremes
    assert ax.get_xlim() == pytest.approx((0.155, 0.195))
    assert ax.get_ylim() == pytest.approx((0.155, 0.195))
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("native", "engine")
    assert len(ax.collections[0].get_offsets()) == 2
