"""Tests of docs/linkcheck.py on a small book made here (run by scripts/test.sh)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import linkcheck  # noqa: E402


def _book(tmp_path: Path, page_b: str) -> Path:
    book = tmp_path / "book"
    (book / "records").mkdir(parents=True)
    (book / "index.html").write_text('<a href="a.html">A</a><a href="records/">records</a>')
    (book / "records" / "index.html").write_text('<a href="../a.html#top">up</a>')
    (book / "records" / "README.html").write_text('<a href="../index.html">home</a>')
    (book / "a.html").write_text(
        '<h2 id="top">Top</h2><a href="b.html#part">B</a><a href="https://example.org/x">x</a>'
        '<img src="picture.png"><a href="#top">self</a><a href="mailto:someone@example.org">m</a>'
    )
    (book / "picture.png").write_bytes(b"png")
    (book / "b.html").write_text(page_b)
    return book


def test_a_book_whose_links_all_resolve_passes(tmp_path):
    book = _book(tmp_path, '<h2 id="part">Part</h2><a href="a.html">A</a>')
    assert linkcheck.Book(book).broken_links() == []


def test_a_missing_anchor_is_reported(tmp_path):
    book = _book(tmp_path, '<h2 id="other">Other</h2>')
    assert linkcheck.Book(book).broken_links() == ["a.html: b.html#part: no anchor #part in b.html"]


def test_a_missing_page_and_a_link_out_of_the_book_are_reported(tmp_path):
    book = _book(tmp_path, '<h2 id="part">P</h2><a href="gone.html">g</a><a href="../../x.sh">x</a>')
    assert linkcheck.Book(book).broken_links() == [
        "b.html: gone.html: no such file",
        "b.html: ../../x.sh: points outside the book",
    ]


def test_markdown_links_skip_code(tmp_path):
    text = "see [a](a.md#x) and `[b](b.md)`\n```\n[c](c.md)\n```\n![pic](p.png \"title\")\n"
    assert linkcheck.markdown_links(text) == [(1, "a.md#x"), (5, "p.png")]


def test_readme_links_into_the_book_are_checked_against_the_built_pages(tmp_path):
    book = _book(tmp_path, '<h2 id="part">Part</h2>')
    src = tmp_path / "docs" / "src"
    (src / "records").mkdir(parents=True)
    for name in ("a.md", "b.md", "records/README.md"):
        (src / name).write_text("# page\n")
    (tmp_path / "docs" / "shot.png").write_bytes(b"png")
    readme = tmp_path / "README.md"
    readme.write_text(
        "![shot](docs/shot.png)\n[b](docs/src/b.md#part) [r](docs/src/records/README.md)\n"
        "[gone](docs/src/b.md#nowhere)\n[missing](docs/src/c.md)\n[web](https://example.org)\n"
    )
    assert linkcheck.readme_broken_links(readme, linkcheck.Book(book), src) == [
        "README.md:3: docs/src/b.md#nowhere: no anchor #nowhere in b.html (is the page in SUMMARY.md?)",
        "README.md:4: docs/src/c.md: no such file",
    ]


def test_main_fails_on_a_broken_link_and_passes_without(tmp_path, capsys):
    src = tmp_path / "src"
    src.mkdir()
    readme = tmp_path / "README.md"
    readme.write_text("no links\n")
    good = _book(tmp_path, '<h2 id="part">Part</h2>')
    assert linkcheck.main(["--book", str(good), "--src", str(src), "--readme", str(readme)]) == 0
    (good / "b.html").write_text("<p>no anchor</p>")
    assert linkcheck.main(["--book", str(good), "--src", str(src), "--readme", str(readme)]) == 1
    assert "no anchor #part" in capsys.readouterr().err
