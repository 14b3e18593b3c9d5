"""The paper's analytic cases on the linear plants: two-level rho and the two-leg alpha."""

from __future__ import annotations

import cmath
from pathlib import Path

import numpy as np
import pytest

import hpct
from hpct.analysis import analyse, root_locus
from tests.conftest import CONFIGS

TWO_LEVEL = CONFIGS / "two_level.yaml"
TWO_LEG = CONFIGS / "two_leg.yaml"
RHO = "levels.velocity.defaults.kp"  # k' with m = k = 1, so rho = k'
ALPHA = "levels.legs.linkage.matrix.height.x_rate"


def _sorted(zs: list[complex]) -> list[complex]:
    return sorted(zs, key=lambda z: (round(z.real, 9), z.imag))


@pytest.mark.parametrize("rho", [0.5, 1, 2, 4, 8, 16])
def test_two_level_eigenvalues_match_the_paper(rho: float) -> None:
    k = 1.0
    root = cmath.sqrt((rho - 2) ** 2 - 4)
    expected = _sorted([0.5 * k * (-rho + root), 0.5 * k * (-rho - root)])
    got = _sorted(analyse(TWO_LEVEL, [f"{RHO}={rho}"]).eigenvalues)
    for g, e in zip(got, expected, strict=True):
        assert abs(g - e) <= 1e-9 * abs(e)


def test_two_level_eigenvalues_scale_with_k() -> None:
    k, rho = 2.5, 3.0
    result = analyse(TWO_LEVEL, [f"levels.position.controllers.x.kp={k}", f"{RHO}={rho * k}"])
    root = cmath.sqrt((rho - 2) ** 2 - 4)
    expected = _sorted([0.5 * k * (-rho + root), 0.5 * k * (-rho - root)])
    for g, e in zip(_sorted(result.eigenvalues), expected, strict=True):
        assert abs(g - e) <= 1e-9 * abs(e)


def test_a_perception_filter_is_one_more_state() -> None:
    """``p_filter`` T adds the filter's state: as T shrinks, the loop's eigenvalues return to
    the unfiltered ones and the new one goes to -1/T; a slow filter moves them."""
    plain = _sorted(analyse(TWO_LEVEL, [f"{RHO}=3.0"]).eigenvalues)
    quick = analyse(TWO_LEVEL, [f"{RHO}=3.0", "levels.position.controllers.x.p_filter=1e-4"])
    assert "x.perception" in quick.state and len(quick.eigenvalues) == len(plain) + 1
    fast_pole = min(quick.eigenvalues, key=lambda z: z.real)
    assert fast_pole.real == pytest.approx(-1e4, rel=0.01)
    rest = _sorted([z for z in quick.eigenvalues if z != fast_pole])
    for g, e in zip(rest, plain, strict=True):
        assert abs(g - e) <= 1e-3 * abs(e)
    slow = analyse(TWO_LEVEL, [f"{RHO}=3.0", "levels.position.controllers.x.p_filter=0.5"])
    assert max(z.real for z in slow.eigenvalues) > max(z.real for z in plain) + 0.05


BLEND = "levels.velocity.controllers.vx.rate_of"


def test_a_rate_blended_with_its_own_position_is_the_rate_itself() -> None:
    """``vx`` perceiving ``mass.vx`` blended with ``mass.x``'s rate: the analysis keeps the
    unblended eigenvalues (no state added), and a noise-free run settles as without the
    blend (the run differences ``mass.x`` once a 1 ms tick)."""
    blend = [f"{RHO}=3.0", f"{BLEND}=mass.x", "levels.velocity.defaults.rate_blend=0.2"]
    plain = analyse(TWO_LEVEL, [f"{RHO}=3.0"])
    blended = analyse(TWO_LEVEL, blend)
    assert blended.state == plain.state
    assert np.array_equal(blended.matrix, plain.matrix)
    runs = [hpct.load(TWO_LEVEL, o).run().metrics["controllers"]["x"]["settling_time"]
            for o in ([f"{RHO}=3.0"], blend)]
    assert runs[1] == pytest.approx(runs[0], abs=0.002)


def test_a_blend_with_another_signal_is_refused() -> None:
    """A blend whose signal's rate is not the perception (``mass.vx`` blended with its own
    rate, an acceleration) would be a filter the analysis does not model: refused."""
    from hpct.analysis import AnalysisError

    with pytest.raises(AnalysisError, match=r"rate_of 'mass\.vx' is not the signal whose rate"):
        analyse(TWO_LEVEL, [f"{BLEND}=mass.vx", "levels.velocity.defaults.rate_blend=0.2"])


def test_root_locus_shape() -> None:
    """Circle of centre -k and radius k for rho < 4, double root at -2k at rho = 4, then
    one branch towards -k and one towards -infinity."""
    rhos = [0.25, 1.0, 2.0, 3.0, 3.9]
    for locus in root_locus(TWO_LEVEL, [], RHO, rhos):
        for z in locus.eigenvalues:
            assert abs(z.imag) > 0
            assert abs(abs(z + 1.0) - 1.0) < 1e-9
    (at4,) = root_locus(TWO_LEVEL, [], RHO, [4.0])
    assert all(abs(z + 2.0) < 1e-6 for z in at4.eigenvalues)
    (big,) = root_locus(TWO_LEVEL, [], RHO, [400.0])
    slow, fast = sorted(big.eigenvalues, key=lambda z: -z.real)
    assert abs(slow.real + 1.0) < 0.01 and fast.real < -300


def test_dominant_time_constant_is_fastest_at_rho_4() -> None:
    rhos = np.round(np.arange(1.0, 10.01, 0.25), 2).tolist()
    loci = root_locus(TWO_LEVEL, [], RHO, rhos)
    taus = [x.dominant_time_constant for x in loci]
    assert rhos[int(np.argmin(taus))] == 4.0


def _settling(rho: float) -> float:
    result = hpct.load(TWO_LEVEL, [f"{RHO}={rho}"]).run()
    value = result.metrics["controllers"]["x"]["settling_time"]
    assert value is not None
    return float(value)


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured: the 2 % settling time of a unit step is smallest at rho = 2.5 "
    "(2.33 s; 2.92 s at rho = 4, 3.26 s at 5.5): a slightly underdamped loop "
    "(zeta = 0.79) enters the 2 % band sooner. The rho = 4 optimum holds for the "
    "dominant time constant (see test above), not for 2 % settling.",
)
def test_two_percent_settling_is_fastest_for_rho_between_4_and_5_5() -> None:
    rhos = [1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 8.0]
    times = [_settling(r) for r in rhos]
    best = rhos[int(np.argmin(times))]
    assert 4.0 <= best <= 5.5


def test_simulated_settling_matches_the_linear_model() -> None:
    # critically damped at rho = 4: x(t) = 1 - (1 + 2t) exp(-2t); 2 % band at t = 2.917 s
    assert _settling(4.0) == pytest.approx(2.917, abs=0.002)


# ----------------------------------------------------------------------------- two-leg


def _two_leg(alpha: float, duration: float = 30.0) -> dict:
    return hpct.load(TWO_LEG, [f"{ALPHA}={alpha}", f"timing.duration={duration}"]).run().metrics


@pytest.mark.slow
def test_alpha_1_and_0_return_to_reference() -> None:
    for alpha in (1.0, 0.0):
        m = _two_leg(alpha)
        assert m["status"] == "ok"
        for name in ("height", "pitch"):
            assert m["controllers"][name]["final_error"] < 1e-3


@pytest.mark.slow
def test_alpha_minus_0_9_settles_slower_than_0() -> None:
    window = ["controllers.height.settling_time"]
    settle = {}
    for alpha in (0.0, -0.9):
        # a long run at a 5 ms step (exact discretisation; the claim is a ratio)
        result = hpct.load(TWO_LEG, [f"{ALPHA}={alpha}", "timing.duration=200",
                                     "timing.physics_dt=0.005", "timing.control_dt=0.005",
                                     f"expect=[{{metric: {window[0]}, lt: 1000, "
                                     "window: [1.0, null]}]"]).run()
        settle[alpha] = result.metrics["expectations"][0]["value"]
    assert settle[0.0] is not None and settle[-0.9] is not None
    assert settle[-0.9] > 5 * settle[0.0]


@pytest.mark.slow
def test_alpha_minus_1_leaves_height_uncorrected() -> None:
    m = _two_leg(-1.0)
    assert m["status"] == "ok"
    assert m["plant"]["final_height"] == pytest.approx(0.1, abs=1e-6)  # the push, untouched


def test_alpha_minus_1_5_diverges() -> None:
    m = _two_leg(-1.5)
    assert m["status"] == "diverged"
    assert 1.0 < m["diverged_at"] < 30.0


@pytest.mark.parametrize("alpha", [1.0, 0.0, -0.5, -0.9, -1.0, -1.5])
def test_two_leg_eigenvalues_match_the_derived_polynomials(alpha: float) -> None:
    """m = l = I = 1, k_h = k_p = 1, leg gain k = 2. From the stated model:
    height  h'' + 2k h' + k(alpha + 1) h = 0
    pitch   p'' +  k p' + 2k p = k(alpha - 1) h   (the paper prints 2k for the damping)."""
    k = 2.0
    expected = np.concatenate([np.roots([1, 2 * k, k * (alpha + 1)]),
                               np.roots([1, k, 2 * k])])
    got = np.array(analyse(TWO_LEG, [f"{ALPHA}={alpha}"]).eigenvalues)
    assert _sorted(list(got)) == pytest.approx(_sorted(list(expected)), rel=1e-9, abs=1e-12)


def test_printed_pitch_damping_does_not_hold() -> None:
    """The paper's p'' + 2k p' + 2k p would put a double root at -2 for k = 2; the model
    gives -1 +/- 1.732j instead."""
    got = analyse(TWO_LEG, []).eigenvalues
    assert sum(abs(z + 2.0) < 1e-6 for z in got) == 2  # the height pair only
    assert any(abs(z - complex(-1, 3**0.5)) < 1e-9 for z in got)


# --------------------------------------------------------------------------- batched analysis


def _one_by_one(config: Path, point: dict[str, float]) -> list[complex]:
    return analyse(config, [f"{p}={v!r}" for p, v in point.items()]).eigenvalues


@pytest.mark.parametrize(("config", "axes"), [
    (TWO_LEVEL, [(RHO, [0.5 + 0.37 * i for i in range(30)]),
                 ("levels.position.controllers.x.kp", [0.1, 0.7, 1.3, 2.0])]),
    (TWO_LEG, [(ALPHA, [-1.5 + 0.25 * i for i in range(12)]),
               ("levels.body.controllers.height.kp", [0.5, 1.0, 3.0])]),
])
def test_a_grid_of_gains_is_built_from_its_corners_and_equals_each_point(
        config: Path, axes: list[tuple[str, list[float]]]) -> None:
    """Gains and linkage weights enter the closed loop multi-affinely: the grid's corners
    give every point, checked here against a full analysis of each point."""
    from hpct.analysis import analyse_grid

    result = analyse_grid(config, [], axes)
    assert result.family.multilinear
    points = list(result.family.points())
    assert len(points) == len(result.eigenvalues) == np.prod([len(v) for _, v in axes])
    for i in range(0, len(points), 7):
        expected = _one_by_one(config, points[i])
        assert np.max(np.abs(np.array(expected) - result.eigenvalues[i])) < 1e-12


def test_a_plant_parameter_grid_is_built_point_by_point() -> None:
    """1/mass is not affine in mass: the corner model fails its interior check."""
    from hpct.analysis import analyse_grid

    result = analyse_grid(TWO_LEVEL, [], [("plant.params.mass", [0.5, 0.8, 1.0, 2.0, 3.0])])
    assert not result.family.multilinear
    for point, row in zip(result.family.points(), result.eigenvalues, strict=True):
        assert np.max(np.abs(np.array(_one_by_one(TWO_LEVEL, point)) - row)) < 1e-12


def test_root_locus_is_the_analysis_of_each_value() -> None:
    values = [0.5 + 0.123 * i for i in range(60)]
    for locus in root_locus(TWO_LEVEL, [], RHO, values):
        assert locus.value is not None
        expected = _one_by_one(TWO_LEVEL, {RHO: locus.value})
        assert np.max(np.abs(np.array(expected) - np.array(locus.eigenvalues))) < 1e-12


def test_analyze_grid_command(tmp_path: Path) -> None:
    import json

    from typer.testing import CliRunner

    from hpct.cli import app

    csv = tmp_path / "g.csv"
    res = CliRunner().invoke(app, ["analyze", str(TWO_LEVEL), "--grid", f"{RHO}=0.5:10:200",
                                   "--grid", "levels.position.controllers.x.kp=0.1:2:50",
                                   "--csv", str(csv), "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["points"] == 10_000 and summary["stable"] == 10_000
    assert summary["multilinear"]
    fastest = summary["fastest"]
    tau = analyse(TWO_LEVEL, [f"{p}={v!r}" for p, v in fastest["point"].items()])
    assert tau.dominant_time_constant == pytest.approx(fastest["dominant_time_constant"],
                                                       rel=1e-12)
    lines = csv.read_text().splitlines()
    assert len(lines) == 10_001 and lines[0].startswith(f"{RHO},levels.position")
    bad = CliRunner().invoke(app, ["analyze", str(TWO_LEVEL), "--grid", f"{RHO}=1:2:3",
                                   "--grid", "levels.velocity.defaults.kpp=1:2:3"])
    assert bad.exit_code == 2 and bad.stderr.startswith("--grid:2:1: levels.velocity"), \
        bad.stderr
    many = CliRunner().invoke(app, ["analyze", str(TWO_LEVEL), "--grid",
                                    "plant.params.mass=0.5:2:20000"])
    assert many.exit_code == 2 and "not multi-affine" in many.stderr, many.stderr


def test_root_locus_takes_a_packaged_config_name() -> None:
    """The batched locus read the file itself and lost `load`'s packaged-name lookup."""
    by_name = root_locus("two_level", [], RHO, [1.0, 4.0])
    by_path = root_locus(TWO_LEVEL, [], RHO, [1.0, 4.0])
    assert [x.eigenvalues for x in by_name] == [x.eigenvalues for x in by_path]
