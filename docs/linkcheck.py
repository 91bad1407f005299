#!/usr/bin/env python3
"""Checks the internal links of the built book and the README's links into docs/.

    python3 docs/linkcheck.py [--book docs/book] [--readme README.md]

Why this script rather than a renderer plugin: mdbook-linkcheck (0.7.7, the last release)
cannot read mdBook 0.5's render context, and neither it nor its fork mdbook-linkcheck2
checks `#anchor` fragments; both would also add a long build to a fresh machine's setup.
Checking the built HTML checks exactly what a reader clicks: the heading ids are the ones
mdBook generated, and a link to a missing page is a missing `.html` file.

Rules:
- In every HTML page of the book, each `<a href>` and `<img src>` that is not external
  (no scheme, not `//host`) must name a file inside the book, and its `#fragment`, if any,
  an `id` (or `name`) in that file. Links out of the book (`../../scripts/…`) are broken
  on the published book, so they fail too: write repository paths as code, not links.
- In the README, each relative Markdown link or image must name an existing file; a link
  to a book page (`docs/src/<page>.md`, with an optional `#fragment`) must name a page the
  book built, and its fragment a heading id of that page. (docs/book.toml turns off mdBook's
  index preprocessor, so every `<page>.md` becomes `<page>.html`, README.md included.)

Exit status 0 when every link resolves, 1 otherwise (each broken link is printed).
"""

from __future__ import annotations

import argparse
import re
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit


class _Page(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.links: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        values = dict(attrs)
        for key in ("id", "name") if tag == "a" else ("id",):
            if values.get(key):
                self.ids.add(values[key])
        target = values.get("href") if tag == "a" else values.get("src") if tag == "img" else None
        if target:
            self.links.append(target)


def _is_external(target: str) -> bool:
    parts = urlsplit(target)
    return bool(parts.scheme) or target.startswith("//")


class Book:
    """The ids and links of every HTML page under `root`."""

    def __init__(self, root: Path) -> None:
        self.root = root.resolve()
        self.pages: dict[Path, _Page] = {}
        for path in sorted(self.root.rglob("*.html")):
            page = _Page()
            page.feed(path.read_text(encoding="utf-8"))
            self.pages[path.resolve()] = page

    def resolve(self, base: Path, target: str) -> tuple[Path | None, str]:
        """The file and fragment `target` names from the page `base`; None when it leaves the book."""
        parts = urlsplit(target)
        path = (base.parent / unquote(parts.path)).resolve() if parts.path else base
        if path.is_dir():
            path = path / "index.html"
        if not path.is_relative_to(self.root):
            return None, parts.fragment
        return path, unquote(parts.fragment)

    def problem(self, path: Path | None, fragment: str) -> str | None:
        if path is None:
            return "points outside the book"
        if not path.is_file():
            return "no such file"
        if fragment and path.suffix == ".html":
            page = self.pages.get(path)
            if page is None or fragment not in page.ids:
                return f"no anchor #{fragment} in {path.relative_to(self.root)}"
        return None

    def broken_links(self) -> list[str]:
        broken = []
        for path, page in self.pages.items():
            for target in page.links:
                if _is_external(target):
                    continue
                problem = self.problem(*self.resolve(path, target))
                if problem:
                    broken.append(f"{path.relative_to(self.root)}: {target}: {problem}")
        return broken


_FENCE = re.compile(r"^(```|~~~)")
_LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")


def markdown_links(text: str) -> list[tuple[int, str]]:
    """(line, target) of every inline link and image outside code fences and code spans."""
    links, fenced = [], False
    for number, line in enumerate(text.splitlines(), 1):
        if _FENCE.match(line.lstrip()):
            fenced = not fenced
            continue
        if fenced:
            continue
        line = re.sub(r"`[^`]*`", "", line)
        links.extend((number, m.group(1)) for m in _LINK.finditer(line))
    return links


def readme_broken_links(readme: Path, book: Book, book_src: Path) -> list[str]:
    broken = []
    for number, target in markdown_links(readme.read_text(encoding="utf-8")):
        if _is_external(target) or target.startswith("#"):
            continue
        parts = urlsplit(target)
        path = (readme.parent / unquote(parts.path)).resolve()
        where = f"{readme.name}:{number}: {target}"
        if not path.exists():
            broken.append(f"{where}: no such file")
            continue
        src = book_src.resolve()
        if path.suffix == ".md" and path.is_relative_to(src):
            relative = path.relative_to(src)
            html = book.root / relative.with_suffix(".html")
            problem = book.problem(html, unquote(parts.fragment))
            if problem:
                broken.append(f"{where}: {problem} (is the page in SUMMARY.md?)")
    return broken


def main(argv: list[str] | None = None) -> int:
    docs = Path(__file__).resolve().parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--book", type=Path, default=docs / "book", help="the built book")
    parser.add_argument("--src", type=Path, default=docs / "src", help="the book's sources")
    parser.add_argument("--readme", type=Path, default=docs.parent / "README.md")
    args = parser.parse_args(argv)
    if not (args.book / "index.html").is_file():
        print(f"linkcheck: no built book at {args.book} (run mdbook build docs)", file=sys.stderr)
        return 1
    book = Book(args.book)
    broken = book.broken_links() + readme_broken_links(args.readme, book, args.src)
    for line in broken:
        print(f"linkcheck: broken link: {line}", file=sys.stderr)
    checked = sum(len(page.links) for page in book.pages.values())
    print(
        f"linkcheck: {len(book.pages)} pages, {checked} links and the README checked: "
        f"{len(broken)} broken"
    )
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
