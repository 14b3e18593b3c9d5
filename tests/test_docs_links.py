"""The Gymnasium pages' links resolve (issue 27): every relative link and figure in
docs/gymnasium.md and docs/gym/*.md names a file that exists, and an anchor a heading of
it; so does every link to those pages from the README and the other docs."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
GYM_PAGES = [DOCS / "gymnasium.md", *sorted((DOCS / "gym").glob("*.md"))]
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
ENVS = ("cartpole", "mountaincar", "lunarlander", "lunarlander_discrete", "bipedalwalker",
        "ant")


def _slug(heading: str) -> str:
    """The anchor a heading gets: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)
    return {_slug(m) for m in re.findall(r"^#+ (.+)$", text, flags=re.M)}


def _broken(page: Path) -> list[str]:
    bad = []
    for target in LINK.findall(page.read_text()):
        if re.match(r"[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            bad.append(f"{page.relative_to(ROOT)}: {target} (no such file)")
        elif anchor and dest.suffix == ".md" and anchor not in _anchors(dest):
            bad.append(f"{page.relative_to(ROOT)}: {target} (no such heading)")
    return bad


def test_every_env_has_a_page_with_its_figure_linked_from_the_comparison() -> None:
    index = (DOCS / "gymnasium.md").read_text()
    for env in ENVS:
        page = DOCS / "gym" / f"{env}.md"
        text = page.read_text()
        assert f"](gym/{env}.md)" in index, env
        assert f"](../figures/gym_{env}_diagram.svg)" in text, env
        assert (DOCS / "figures" / f"gym_{env}_diagram.svg").exists(), env
        assert "## Numbers" in text and "hpct sweep gym_" in text, env
        assert "**Numbers in the hierarchy:" in text, env


def test_the_gymnasium_pages_links_resolve() -> None:
    assert [b for page in GYM_PAGES for b in _broken(page)] == []


def test_links_into_the_gymnasium_pages_resolve() -> None:
    pages = [ROOT / "README.md", *DOCS.rglob("*.md")]
    into = [p for p in pages if re.search(r"\]\([^)]*(gymnasium\.md|gym/)", p.read_text())]
    assert ROOT / "README.md" in into
    assert [b for page in into for b in _broken(page)
            if "gymnasium.md" in b or "gym/" in b] == []
