"""The user guide builds: ``mkdocs build --strict`` (broken links, references and failing
code blocks are errors), and every page of the nav exists."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _nav_pages() -> list[str]:
    text = (ROOT / "mkdocs.yml").read_text()
    nav = text.split("\nnav:\n", 1)[1].split("\n\n", 1)[0]
    return re.findall(r":\s*([\w./-]+\.md)\s*$", nav, flags=re.M)


def test_every_nav_page_exists_and_every_guide_page_is_in_the_nav():
    pages = _nav_pages()
    assert "index.md" in pages and "reference/cli.md" in pages and "reference/api.md" in pages
    for page in pages:
        assert (ROOT / "docs" / page).is_file(), page
    for page in (ROOT / "docs").rglob("*.md"):
        assert page.relative_to(ROOT / "docs").as_posix() in pages, page


def _cli_page_sections() -> dict[str, str]:
    """Run the code block of docs/reference/cli.md as the site build does and split what
    it prints into ``{command: help text}`` ("" for the top-level ``porepack``)."""
    import contextlib
    import io

    page = (ROOT / "docs" / "reference" / "cli.md").read_text()
    blocks = re.findall(r'^```python exec="on"[^\n]*\n(.*?)^```$', page, flags=re.M | re.S)
    assert len(blocks) == 1, "docs/reference/cli.md should generate the help in one block"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        exec(compile(blocks[0], "docs/reference/cli.md", "exec"), {})
    sections = re.findall(
        r"^## porepack ?(\S*)\n\n```text\n(.*?)```$", printed.getvalue(), flags=re.M | re.S
    )
    return dict(sections)


def test_cli_reference_is_the_help_of_every_subcommand(capsys, monkeypatch):
    from porepack.cli.app import main

    monkeypatch.setenv("COLUMNS", "100")  # one line width for the page and the command
    sections = _cli_page_sections()
    assert main(["--help"]) == 0
    # the commands the top-level help lists, one per line under "commands:"
    listed = capsys.readouterr().out.split("\ncommands:\n", 1)[1]
    names = re.findall(r"^    ([a-z]+)  ", listed, flags=re.M)
    assert {"simulate", "sweep", "fit", "validate", "export"} <= set(names)
    assert sorted(sections) == sorted(["", *names])
    for name in names:
        assert main([name, "--help"]) == 0
        assert sections[name] == capsys.readouterr().out, f"porepack {name} --help"


@pytest.mark.slow
def test_site_builds_in_strict_mode(tmp_path):
    pytest.importorskip("mkdocs")
    pytest.importorskip("markdown_exec")
    pytest.importorskip("mkdocstrings")
    result = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-4000:]
    html = {p: (tmp_path / p / "index.html").read_text() for p in
            ("guide/rules", "guide/export", "guide/spheres", "reference/cli",
             "reference/api")}  # fmt: skip
    assert html["guide/rules"].count("data:image/png") == 7  # one figure per rule
    assert html["guide/spheres"].count("data:image/png") == 4  # the four pictures of a pack
    assert "snow2 regions" in html["guide/export"]
    assert 'id="porepack-export"' in html["reference/cli"]
    assert "simulate_psd" in html["reference/api"] and "SievePSD" in html["reference/api"]
