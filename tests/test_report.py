"""Seeing a run: `hpct diagram` on every shipped config, `run --report` pages opened in a
real headless Chromium (no console errors, no request leaving the file, the diagram, every
claim and the video there), `hpct report` / `hpct plot` on existing folders, and the
sweep page of `hpct results --report`.

Screenshots of the pages are kept in .artifacts/ (or $HPCT_ARTIFACTS)."""

from __future__ import annotations

import json
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import hpct
from hpct.cli import app
from hpct.config.loader import load_config
from hpct.viz import diagram
from tests.conftest import CONFIGS, ROOT

runner = CliRunner()
HAS_DOT = shutil.which("dot") is not None
CHROMIUM = os.environ.get("HPCT_CHROMIUM", "/usr/bin/chromium")
ARTIFACTS = Path(os.environ.get("HPCT_ARTIFACTS", ROOT / ".artifacts"))
BROWSER_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run"]
needs_dot = pytest.mark.skipif(not HAS_DOT and not os.environ.get("CI"),
                               reason="graphviz's dot is not installed (apt-get install "
                               "graphviz); CI installs it")


# ----------------------------------------------------------------------------- diagrams


def _resolved(name: str) -> object:
    return load_config(CONFIGS / f"{name}.yaml")[1]


@needs_dot
@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.yaml")), ids=lambda p: p.stem)
def test_every_config_draws(path: Path, tmp_path: Path) -> None:
    target = tmp_path / f"{path.stem}.svg"
    result = runner.invoke(app, ["diagram", str(path), "-o", str(target)])
    assert result.exit_code == 0, result.output
    svg = target.read_text()
    resolved = load_config(path)[1]
    assert svg.lstrip().startswith("<?xml") and "</svg>" in svg
    for level in resolved.levels:  # every controller has its box
        for c in level.controllers:
            assert f">{c.name}</text>" in svg, c.name


def test_pendulum_is_the_papers_chain() -> None:
    src = diagram.dot_source(_resolved("pendulum"))
    clusters = re.findall(r"subgraph cluster_(\d+) \{", src)
    assert clusters == ["0", "1", "2", "3"]  # four levels, top first
    boxes = re.findall(r"^\s+(c\d+_\d+) \[label=", src, flags=re.M)
    assert boxes == ["c0_0", "c1_0", "c2_0", "c3_0"]  # one controller each
    # bob position -> bob velocity -> lean -> cart velocity -> force, with the weights
    for perceived in ("perceives bob.x<", "perceives bob.vx<", "perceives bob.x - cart.x<",
                      "perceives cart.vx<"):
        assert perceived in src
    assert re.search(r'c0_0 -> c1_0 \[label=" 1"\]', src)
    assert re.search(r'c1_0 -> c2_0 \[label=" 1"\]', src)
    assert re.search(r'c2_0 -> c3_0 \[label=" -1"', src)
    assert re.search(r"c3_0 -> a\d+;", src) and "label=<cart.force>" in src


def test_quadruped_shows_its_6_by_12_linkage_as_a_readable_heat_map() -> None:
    resolved = _resolved("quadruped")
    matrix = resolved.levels[1].matrix
    assert matrix.shape == (6, 12)
    src = diagram.dot_source(resolved)
    cells = dict(re.findall(r'PORT="e(\d+_\d+)" BGCOLOR="#[0-9a-f]{6}"><FONT POINT-SIZE="9" '
                            r'COLOR="#[0-9a-f]{6}">([^<]+)</FONT>', src))
    assert len(cells) == 72
    for (i, j), w in np.ndenumerate(matrix):
        assert float(cells[f"{i}_{j}"]) == w  # each entry written in its cell: 1, 0, -1
    assert {cells[k] for k in cells} == {"1", "0", "-1"}
    assert " -> c1_" not in src.split("heat1")[0]  # no arrow per entry: the table instead


@needs_dot
def test_diagram_png_and_dot_source(tmp_path: Path) -> None:
    png, dot = tmp_path / "q.png", tmp_path / "q.dot"
    assert runner.invoke(app, ["diagram", "quadruped", "-o", str(png)]).exit_code == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert runner.invoke(app, ["diagram", "quadruped", "-o", str(dot)]).exit_code == 0
    assert dot.read_text().startswith("digraph hierarchy {")


def test_diagram_without_dot_says_how_to_install_it(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(diagram.shutil, "which", lambda _: None)
    result = runner.invoke(app, ["diagram", "pendulum", "-o", str(tmp_path / "p.svg")])
    assert result.exit_code == 1 and "apt-get install graphviz" in result.output
    assert not (tmp_path / "p.svg").exists()
    result = runner.invoke(app, ["diagram", "pendulum", "-o", str(tmp_path / "p.dot")])
    assert result.exit_code == 0  # the DOT source needs no program
    result = runner.invoke(app, ["diagram", "pendulum", "-o", str(tmp_path / "p.jpg")])
    assert result.exit_code == 2 and "unknown diagram format" in result.output


# ----------------------------------------------------------------------------- reports

# the pendulum as shipped (every claim); the quadruped's first 3 s (its claims hold by then),
# the video at 10 frames per second to keep the test short
REPORTS = {"pendulum": [], "quadruped": ["--set", "timing.duration=3", "--fps", "10"]}


def _make_report(name: str, folder: Path) -> Path:
    result = runner.invoke(app, ["run", name, "--report", str(folder), "--json",
                                 *REPORTS[name]])
    assert result.exit_code == 0, result.output
    return folder


def _check_folder(folder: Path, name: str) -> None:
    assert {p.name for p in folder.iterdir()} >= {"report.html", "run.json", "metrics.json",
                                                  "trace.npz"}
    info = json.loads((folder / "run.json").read_text())
    assert info["command"].startswith(f"hpct run {name} --seed 0")
    page = (folder / "report.html").read_text()
    metrics = json.loads((folder / "metrics.json").read_text())
    assert page.count('class="claim pass"') == len(metrics["expectations"]) > 0
    assert hpct.load(CONFIGS / f"{name}.yaml").model.description.split()[0] in page
    assert "http://" not in page.replace("http://www.w3.org/", "") and "https://" not in page


def _browser() -> object:
    """A headless Chromium through playwright, or a skip saying why (a failure on CI,
    which installs both)."""
    why = None
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        why = "the playwright package is not installed (pip install -e '.[test]')"
    if why is None and not Path(CHROMIUM).exists():
        why = f"no Chromium at {CHROMIUM} (Debian: apt-get install chromium)"
    if why is not None:
        if os.environ.get("CI"):
            pytest.fail(f"CI installs the browser test's needs, yet {why}")
        pytest.skip(why)
    return sync_playwright


@pytest.mark.parametrize("name", list(REPORTS))
def test_report_opens_in_chromium(tmp_path: Path, name: str) -> None:
    """One run's report (made once here: it is the slow part), its folder, then the page
    in the browser."""
    folder = _make_report(name, tmp_path / "report")
    _check_folder(folder, name)
    sync_playwright = _browser()
    page_file = folder / "report.html"
    metrics = json.loads((folder / "metrics.json").read_text())
    errors: list[str] = []
    requests: list[str] = []
    with sync_playwright() as pw:  # type: ignore[operator]
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=BROWSER_FLAGS[1:],
                                     headless=True)
        try:
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("request", lambda r: requests.append(r.url))
            page.goto(page_file.as_uri(), wait_until="load")
            page.wait_for_function("document.getElementById('video') !== null && "
                                   "(document.getElementById('video').tagName !== 'VIDEO' || "
                                   "document.getElementById('video').readyState >= 2)",
                                   timeout=20_000)
            ARTIFACTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(ARTIFACTS / f"report-{name}.png"), full_page=True)
            page.hover("#traces .panel svg rect")  # the hover readout of the first panel
            readout = page.text_content("#traces .panel svg text.readout") or ""
            page.click("#zoom")  # the diagram at full size, then fitted again
            full = page.evaluate("!document.getElementById('diagram').classList"
                                 ".contains('fit')")
            found = page.evaluate("""() => ({
                diagram: document.querySelectorAll('#diagram svg g.node').length,
                claims: [...document.querySelectorAll('#claims tr.claim')].map(
                    r => r.children[1].textContent),
                video: document.getElementById('video').tagName,
                width: document.getElementById('video').videoWidth || 0,
                duration: document.getElementById('video').duration || 0,
                panels: document.querySelectorAll('#traces .panel svg path').length,
                command: document.getElementById('command').textContent,
            })""")
        finally:
            browser.close()
    assert errors == []
    outside = [u for u in requests if not u.startswith(("file://", "data:"))]
    assert outside == [] and requests[0] == page_file.as_uri()
    assert found["diagram"] >= 5  # controllers and actuators drawn by dot
    assert found["claims"] == [e["claim"] for e in metrics["expectations"]]
    assert found["video"] == "VIDEO" and found["width"] == 640  # decoded by the browser
    assert found["duration"] == pytest.approx(metrics["sim_time"], abs=0.2)  # real time
    assert found["panels"] > 0 and found["command"].startswith(f"hpct run {name}")
    assert readout.startswith("t ") and "perception" in readout and full
    again = runner.invoke(app, ["report", str(folder)])  # from the folder alone
    assert again.exit_code == 0, again.output
    assert (folder / "report.html").read_text().count('class="claim pass"') == \
        len(metrics["expectations"])


@needs_dot
def test_report_again_from_an_out_folder_and_plot(tmp_path: Path) -> None:
    out = tmp_path / "out"
    short = ["--set", "timing.duration=2", "--set", "disturbances=[]"]
    assert runner.invoke(app, ["run", "pendulum", "--out", str(out), "--json", *short]) \
        .exit_code in (0, 1)
    result = runner.invoke(app, ["report", str(out)])
    assert result.exit_code == 2 and "--config" in result.output  # which config: say it
    result = runner.invoke(app, ["report", str(out), "--config", "pendulum", *short])
    assert result.exit_code == 0, result.output
    page = (out / "report.html").read_text()
    assert "<svg" in page and "No video" in page and "timing.duration=2" in page
    plot = tmp_path / "bob.png"
    result = runner.invoke(app, ["plot", str(out), "--controllers", "bob_x,lean", "--signals",
                                 "perception,reference,output", "--from", "0.5", "--to", "1.5",
                                 "-o", str(plot)])
    assert result.exit_code == 0, result.output
    assert plot.read_bytes()[:4] == b"\x89PNG"
    result = runner.invoke(app, ["plot", str(out), "--controllers", "nope"])
    assert result.exit_code == 2 and "bob_x" in result.output


def test_report_of_a_sweep(tmp_path: Path) -> None:
    store = tmp_path / "s.sqlite"
    result = runner.invoke(app, ["sweep", str(CONFIGS / "two_level.yaml"), "--grid",
                                 "levels.velocity.defaults.kp=2,4,8", "--set",
                                 "timing.duration=6", "--workers", "1", "--store", str(store),
                                 "-q", "-m", "controllers.x.rms_error"])
    assert result.exit_code == 0, result.output
    result = runner.invoke(app, ["results", str(store), "--report"])
    assert result.exit_code == 0, result.output
    page = (tmp_path / "s-report.html").read_text()
    assert page.count("<tr>") >= 4 and "data:image/png;base64," in page
    assert "best" in page and "worst" in page and "hpct run " in page
