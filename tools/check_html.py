"""Check a built HTML book: every page of _toc.yml exists, nothing loads from outside.

Usage: python tools/check_html.py [_build/html]   (exit 1 and one line per problem)

A script, stylesheet, font, image or iframe whose address is not inside the
book (an http(s):// or protocol-relative URL, in HTML attributes or in CSS
url()/@import) is a problem: the book must work offline. Plain hyperlinks
(<a href>) to the outside are allowed; they are references, not resources.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

import yaml
from bs4 import BeautifulSoup

EXTERNAL = re.compile(r"^(https?:)?//", re.I)
CSS_URL = re.compile(r"""(?:url\(\s*['"]?|@import\s+['"])((?:https?:)?//[^'")\s]+)""", re.I)
RESOURCE_ATTRS = {"script": "src", "link": "href", "img": "src", "iframe": "src",
                  "source": "src", "video": "src", "audio": "src", "embed": "src", "object": "data"}


def toc_pages(toc_file: Path) -> list[str]:
    """Every document named in a jb-book _toc.yml, without suffix."""
    toc = yaml.safe_load(toc_file.read_text(encoding="utf-8"))
    pages = [toc["root"]]

    def walk(node):
        if isinstance(node, dict):
            if "file" in node:
                pages.append(node["file"])
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(toc.get("parts", toc.get("chapters", [])))
    return [str(Path(p).with_suffix("")) for p in pages]


def external_resources_in_html(text: str) -> list[str]:
    soup = BeautifulSoup(text, "html.parser")
    bad = []
    for tag, attr in RESOURCE_ATTRS.items():
        for el in soup.find_all(tag):
            if tag == "link" and not set(el.get("rel") or []) & {"stylesheet", "preload", "icon", "modulepreload", "prefetch"}:
                continue
            url = el.get(attr)
            if url and EXTERNAL.match(url.strip()):
                bad.append(f"<{tag} {attr}={url}>")
    for style in soup.find_all("style"):
        bad += [f"<style> {u}" for u in CSS_URL.findall(style.get_text())]
    for el in soup.find_all(style=True):
        bad += [f"style= {u}" for u in CSS_URL.findall(el["style"])]
    return bad


def external_resources_in_css(text: str) -> list[str]:
    return CSS_URL.findall(text)


def check(html_dir: Path, toc_file: Path) -> list[str]:
    problems = []
    for page in toc_pages(toc_file):
        if not (html_dir / f"{page}.html").is_file():
            problems.append(f"{page}.html: missing from the build")
    if not (html_dir / "index.html").is_file():
        problems.append("index.html: missing")
    for f in sorted(html_dir.rglob("*.html")):
        for b in external_resources_in_html(f.read_text(encoding="utf-8", errors="replace")):
            problems.append(f"{f.relative_to(html_dir)}: external resource {b}")
    for f in sorted(html_dir.rglob("*.css")):
        for b in external_resources_in_css(f.read_text(encoding="utf-8", errors="replace")):
            problems.append(f"{f.relative_to(html_dir)}: external resource {b}")
    mj = html_dir / "_static" / "mathjax" / "tex-chtml.js"
    if not mj.is_file():
        problems.append("_static/mathjax/tex-chtml.js: the bundled MathJax is missing")
    return problems


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    html_dir = Path(argv[0]) if argv else Path("_build/html")
    root = Path(__file__).resolve().parent.parent
    problems = check(html_dir, root / "_toc.yml")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
