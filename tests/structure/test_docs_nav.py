"""The documentation site lists every page (``mkdocs build --strict`` fails on a page left out
of ``nav``, which only the CI builds): the check here, where the tests run."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
#: Pages the site's hooks generate at build time (docs/_site/hooks.py), not files in docs/.
GENERATED = {"examples.md", "reference/api.md", "reference/cli.md"}


def _nav() -> set[str]:
    text = (ROOT / "mkdocs.yml").read_text()
    nav = text[text.index("\nnav:"):]
    return set(re.findall(r":\s*([\w./-]+\.md)\s*$", nav, flags=re.M))


def test_every_page_is_in_the_nav():
    pages = {str(p.relative_to(ROOT / "docs")) for p in (ROOT / "docs").rglob("*.md")
             if "_site" not in p.parts}
    missing = sorted(pages - _nav())
    assert not missing, f"add to nav in mkdocs.yml: {missing}"


def test_every_nav_entry_exists():
    stale = sorted(p for p in _nav() - GENERATED if not (ROOT / "docs" / p).exists())
    assert not stale, stale
