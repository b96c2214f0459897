"""Open the built HTML book in headless Chromium and check what a reader sees.

Every page is opened from disk (file:// URLs); every request that is not a
file:// (or data:/blob:) URL is aborted by a route handler and recorded, so the
check also proves the book needs nothing from the network. For each page:

* MathJax typeset every equation: each Sphinx math node (``div.math``,
  ``span.math``) holds an ``mjx-container``, there are at least as many
  containers as math nodes, no MathJax error node (``mjx-merror``) and no raw
  TeX (``\\(``, ``\\[``, ``$$``, ``\\begin{``, ``$\\frac``, ``\\sqrt{`` ...)
  is left in the visible text outside code blocks;
* every ``<img>`` loaded (``naturalWidth > 0``);
* no console error and no uncaught page error;
* no request left the book, and no local file it asked for was missing;

and what a reader should see (``reader_problems``, at each width of
:data:`WIDTHS`):

* no raw Python repr in the visible text outside code (``[0.1, ...]``,
  ``{'a': ...}``, ``<... object at ...>``, 16-digit floats, ``nan``,
  e-notation) and no SymPy name in the visible text or in the TeX of the math
  (``psi_dot``, ``\\delta_{a X}``, ``\\Delta_{\\omega X}``, ``t_{out}``: the notation
  page writes δa_X, Δω_X, t_out);
* no table captioned as a figure ("Fig. N"; a table is "Table N");
* no element wider than its column: nothing sticks out of the article on
  either side (under the sidebar, off the page), except to the right inside
  a scrolling box, and the page itself never scrolls sideways.

Uses Debian's /usr/bin/chromium through Playwright for Python; it never
downloads a browser (no ``playwright install``).

Command line (prints one line per page, exit status 1 on any problem)::

    .venv/bin/python tools/browser_check.py [_build/html] [--screenshots DIR]
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
# how long one page may take to load and typeset its math (ms)
PAGE_TIMEOUT_MS = 30_000
SPEC_PAGE = "notebooks/07_specification.html"
# viewport widths of the layout checks: a small laptop/tablet, the common
# 1280 px desktop (sidebar shown), a wide screen
WIDTHS = (800, 1280, 1600)

ROOT = Path(__file__).resolve().parents[1]

# Console errors that are known, understood and harmless; each must say why.
# Keep this list short: every other console error fails the page.
KNOWN_CONSOLE_ERRORS: list[re.Pattern] = [
    # (none: the doubled sphinx-thebe script that every page used to log is
    # fixed in derivations.book.sphinx_ext)
]


@dataclass
class PageResult:
    """What the browser saw on one page; ``problems`` empty means it passed."""

    page: str
    math_nodes: int = 0
    mjx_containers: int = 0
    images: int = 0
    problems: list[str] = field(default_factory=list)
    blocked_requests: list[str] = field(default_factory=list)
    #: reprs, SymPy names, overflow (what a reader should never see)
    reader_problems: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.problems

    @property
    def clean(self) -> bool:
        return not self.reader_problems

    def summary(self) -> str:
        state = "ok  " if self.ok and self.clean else "FAIL"
        line = (f"{state} {self.page}: {self.math_nodes} math nodes, "
                f"{self.mjx_containers} mjx-container, {self.images} img")
        return "\n    ".join([line, *self.problems, *self.reader_problems])


def pages_from_toc(html_root: Path, toc: Path = ROOT / "_toc.yml") -> list[str]:
    """HTML pages (relative to ``html_root``) of the files listed in _toc.yml,
    in order; falls back to every .html file when there is no toc."""
    if not toc.exists():
        return all_pages(html_root)
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from check_html import toc_pages
    return [f"{page}.html" for page in toc_pages(toc)]


def all_pages(html_root: Path) -> list[str]:
    """Every HTML page of the build except Sphinx's own search/genindex."""
    skip = {"search.html", "genindex.html"}
    return sorted(
        str(p.relative_to(html_root)) for p in html_root.rglob("*.html")
        if not p.relative_to(html_root).parts[0].startswith("_")
        and p.name not in skip
    )


# In-page checks, run after MathJax's startup promise settled.
_CHECK_JS = r"""
async () => {
  const out = {problems: []};
  // Sphinx loads MathJax only on pages with math: require it only there
  const hasMath = document.querySelector('div.math, span.math') !== null;
  if (!hasMath) {
    // nothing to typeset
  } else if (!window.MathJax) {
    out.problems.push('MathJax is not loaded (no window.MathJax)');
  } else if (!window.MathJax.startup || !window.MathJax.startup.promise) {
    out.problems.push('MathJax did not start (no MathJax.startup.promise): '
                      + 'script missing or failed to load');
  } else {
    try { await window.MathJax.startup.promise; }
    catch (e) { out.problems.push('MathJax typesetting failed: ' + e); }
  }
  const nodes = Array.from(document.querySelectorAll('div.math, span.math'));
  out.mathNodes = nodes.length;
  out.mjx = document.querySelectorAll('mjx-container').length;
  const untypeset = nodes.filter(n => !n.querySelector('mjx-container'));
  for (const n of untypeset.slice(0, 5)) {
    out.problems.push('math node not typeset: '
                      + n.textContent.trim().slice(0, 80));
  }
  if (untypeset.length > 5) {
    out.problems.push(`... ${untypeset.length - 5} more math nodes not typeset`);
  }
  if (out.mjx < out.mathNodes) {
    out.problems.push(`${out.mjx} mjx-container for ${out.mathNodes} math nodes`);
  }
  for (const e of Array.from(document.querySelectorAll('mjx-merror')).slice(0, 5)) {
    out.problems.push('MathJax error: ' + (e.getAttribute('data-mjx-error')
                      || e.textContent).slice(0, 120));
  }
  // raw TeX left in the visible text (code blocks may legitimately show TeX)
  const skip = 'pre, code, script, style, textarea, mjx-container, .highlight, '
             + 'mjx-assistive-mml';
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  // \( \) \[ \] $$ \begin{, a $ right before a TeX command ($\frac),
  // a TeX command taking an argument (\frac{, \sqrt{), a bare TeX word
  // (\times, \texttt) or a $ right before a number ($1.6 \times 10^{-10}$)
  const raw = /\\\(|\\\)|\\\[|\\\]|\$\$|\\begin\{|\$\s*\\[A-Za-z]|\\[A-Za-z]+\{|\\[A-Za-z]{2,}\b|\$-?\d/;
  let n, rawCount = 0;
  while ((n = walker.nextNode())) {
    const parent = n.parentElement;
    if (!parent || parent.closest(skip)) continue;
    if (raw.test(n.nodeValue)) {
      if (rawCount < 5) {
        out.problems.push('raw TeX left in the page: '
                          + n.nodeValue.trim().slice(0, 80));
      }
      rawCount++;
    }
  }
  // images: make lazy ones load, wait for each, then look at naturalWidth
  const imgs = Array.from(document.images);
  out.images = imgs.length;
  for (const img of imgs) img.loading = 'eager';
  await Promise.all(imgs.map(img => img.complete ? null :
    new Promise(r => { img.addEventListener('load', r, {once: true});
                       img.addEventListener('error', r, {once: true});
                       setTimeout(r, 10000); })));
  for (const img of imgs) {
    if (!(img.naturalWidth > 0)) {
      out.problems.push('image did not load: '
                        + (img.getAttribute('src') || '').slice(0, 100));
    }
  }
  return out;
}
"""


# What a reader must never see. Run after _CHECK_JS (MathJax has typeset).
_READER_JS = r"""
() => {
  const out = [];
  // (a link's text may be its address: not prose)
  const skip = 'pre, code, script, style, textarea, mjx-container, .highlight, '
             + 'mjx-assistive-mml, .cell_input, .headerlink, a.reference.external';
  const repr = [
    [/\[\s*-?\d[\d.]*(e[+-]?\d+)?\s*,\s*-?\d/, 'a Python list'],
    [/\{\s*'[^']*'\s*:/, 'a Python dict'],
    [/\(\s*\[|\]\s*,\s*\[/, 'a Python tuple/list of lists'],
    [/<[\w.]+ object( at 0x[0-9a-f]+)?>/, 'an object repr'],
    [/\d\.\d{9,}/, 'a float printed with all its digits'],
    [/(^|[^\w])nan([^\w]|$)/i, 'nan'],
    [/\d(\.\d+)?e[+-]?\d+/i, 'e-notation'],
    // (a parameter file's field, section.delta_r, is a name the reader types)
    [/\b[A-Za-z]+_dot\b|(?<![.\w])(delta|Delta)_[A-Za-z]/, 'a SymPy name'],
  ];
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  const seen = {};
  let n;
  while ((n = walker.nextNode())) {
    const parent = n.parentElement;
    if (!parent || parent.closest(skip) || !parent.offsetParent) continue;
    for (const [re, what] of repr) {
      if (re.test(n.nodeValue)) {
        seen[what] = (seen[what] || 0) + 1;
        if (seen[what] <= 3) out.push(`${what} in the text: ` + n.nodeValue.trim().slice(0, 80));
        break;
      }
    }
  }
  for (const [what, k] of Object.entries(seen)) {
    if (k > 3) out.push(`... ${k - 3} more text nodes with ${what}`);
  }
  // a table is captioned "Table N", not "Fig. N" (glue:figure around a table)
  for (const f of document.querySelectorAll('figure')) {
    if (f.querySelector('table')) {
      const cap = f.querySelector('figcaption');
      out.push('a table captioned as a figure: '
               + (cap ? cap.textContent.trim().slice(0, 60) : '(no caption)'));
    }
  }
  // the TeX of every typeset equation: SymPy names where the notation page
  // has δ/Δ as a prefix, or a word as a subscript
  // (\operatorname{Var} is the variance operator, written on purpose)
  const sympyTex = /\\(delta|Delta)_\{?|_\{dot\}|_\{(out|max|min)\}|\\operatorname\{(?!Var\})/;
  if (window.MathJax && MathJax.startup && MathJax.startup.document) {
    for (const m of MathJax.startup.document.math) {
      const tex = String(m.math);
      const hit = tex.match(sympyTex);
      if (hit) out.push(`SymPy name in the math (${hit[0]}): ` + tex.slice(0, 80));
    }
  }
  return out;
}
"""

# Nothing wider than its column. Returns problems at the current viewport.
_LAYOUT_JS = r"""
() => {
  const out = [];
  const doc = document.documentElement;
  if (doc.scrollWidth > doc.clientWidth + 1) {
    out.push(`the page scrolls sideways (${doc.scrollWidth} px for ${doc.clientWidth} px)`);
  }
  const art = document.querySelector('article') || document.querySelector('main');
  if (!art) return out;
  const A = art.getBoundingClientRect();
  const scrolls = el => {
    const o = getComputedStyle(el).overflowX;
    return o === 'auto' || o === 'scroll' || o === 'hidden' || o === 'clip';
  };
  const box = el => {
    for (let p = el.parentElement; p && p !== art; p = p.parentElement) {
      if (scrolls(p)) return p;
    }
    return null;
  };
  const flagged = [];
  for (const el of art.querySelectorAll('*')) {
    // inside an equation only the typeset formula itself is measured
    const inMath = el.closest('mjx-container');
    if (inMath && el.tagName !== 'MJX-MATH' && el !== inMath) continue;
    if (flagged.some(f => f.contains(el))) continue;
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.height === 0) continue;
    const sc = box(el);
    const B = sc ? sc.getBoundingClientRect() : A;
    // the left edge is never reachable by scrolling; the right edge is,
    // inside a scrolling box
    const left = r.left < B.left - 2;
    const right = r.right > B.right + 2 && !(sc && getComputedStyle(sc).overflowX !== 'hidden'
                                                && getComputedStyle(sc).overflowX !== 'clip');
    if (left || right) {
      flagged.push(el);
      if (flagged.length > 5) continue;
      const what = el.tagName.toLowerCase() + (el.className && typeof el.className === 'string'
                   ? '.' + el.className.trim().split(/\s+/).slice(0, 2).join('.') : '');
      out.push(`${what} sticks out of its column by `
               + `${Math.round(Math.max(B.left - r.left, r.right - B.right))} px: `
               + (el.textContent || '').trim().replace(/\s+/g, ' ').slice(0, 60));
    }
  }
  if (flagged.length > 5) out.push(`... ${flagged.length - 5} more elements stick out`);
  return out;
}
"""


#: resolves after two animation frames: a resize (or a theme change) has been
#: laid out and painted by then (the layout check asks the sizes it measures)
_NEXT_FRAMES_JS = """
() => new Promise(done => requestAnimationFrame(() => requestAnimationFrame(() => done(true))))
"""


def _is_local(url: str) -> bool:
    return url.startswith(("file://", "data:", "blob:", "about:"))


class BookBrowser:
    """A headless Chromium whose context lets only local URLs through."""

    def __init__(self, executable: str = CHROMIUM):
        from playwright.sync_api import sync_playwright

        self._pw = sync_playwright().start()
        try:
            self.browser = self._pw.chromium.launch(
                executable_path=executable, args=CHROMIUM_ARGS, headless=True)
        except Exception:
            self._pw.stop()
            raise
        self.context = self.browser.new_context(
            viewport={"width": 1280, "height": 900}, device_scale_factor=1)
        self.context.set_default_timeout(PAGE_TIMEOUT_MS)
        self.blocked: list[str] = []
        self.context.route("**/*", self._route)

    def _route(self, route):
        url = route.request.url
        if _is_local(url):
            route.continue_()
        else:
            self.blocked.append(url)
            route.abort("blockedbyclient")

    def close(self) -> None:
        try:
            self.context.close()
            self.browser.close()
        finally:
            self._pw.stop()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def check_page(self, html_root: Path, rel: str,
                   screenshot_dir: Path | None = None,
                   full_page: bool = True,
                   widths: tuple[int, ...] = WIDTHS) -> PageResult:
        result = PageResult(rel)
        path = (Path(html_root) / rel).resolve()
        if not path.exists():
            result.problems.append(f"page missing: {path}")
            return result
        console: list[str] = []
        missing: list[str] = []
        page = self.context.new_page()
        page.on("console", lambda m: console.append(m.text)
                if m.type == "error" else None)
        page.on("pageerror", lambda e: console.append(f"uncaught: {e}"))
        page.on("requestfailed", lambda r: missing.append(
            f"{r.url} ({r.failure})") if _is_local(r.url) else None)
        start = len(self.blocked)
        try:
            page.goto(path.as_uri(), wait_until="load")
            info = page.evaluate(_CHECK_JS)
            result.math_nodes = info["mathNodes"]
            result.mjx_containers = info["mjx"]
            result.images = info["images"]
            result.problems += info["problems"]
            result.reader_problems += page.evaluate(_READER_JS)
            for width in widths:
                page.set_viewport_size({"width": width, "height": 900})
                page.evaluate(_NEXT_FRAMES_JS)     # the page laid out at the new width
                result.reader_problems += [f"at {width} px: {p}"
                                           for p in page.evaluate(_LAYOUT_JS)]
            page.set_viewport_size({"width": 1280, "height": 900})
            if screenshot_dir is not None:
                self._screenshots(page, Path(screenshot_dir), path.stem,
                                  full_page)
        except Exception as exc:  # a timeout or a crash is a failure too
            result.problems.append(f"browser error: {exc}")
        finally:
            page.close()
        result.blocked_requests = self.blocked[start:]
        result.problems += [f"console error: {c[:200]}" for c in console
                            if not any(k.search(c) for k in KNOWN_CONSOLE_ERRORS)]
        result.problems += [f"local file failed to load: {m}" for m in missing]
        result.problems += [f"request left the book (blocked): {u}"
                            for u in result.blocked_requests]
        return result

    @staticmethod
    def _screenshots(page, outdir: Path, stem: str, full_page: bool) -> None:
        """Screenshots in the light and the dark theme: the full page (when
        ``full_page``) and one per image (the matplotlib figures)."""
        figs = page.locator("article img")
        if not full_page and figs.count() == 0:
            return                  # nothing to capture in either theme
        outdir.mkdir(parents=True, exist_ok=True)
        for mode in ("light", "dark"):
            page.evaluate(
                """mode => {
                    try { localStorage.setItem('theme', mode);
                          localStorage.setItem('mode', mode); } catch (e) {}
                    document.documentElement.dataset.theme = mode;
                    document.documentElement.dataset.mode = mode;
                }""", mode)
            page.wait_for_timeout(300)
            if full_page:
                page.screenshot(path=str(outdir / f"{stem}-{mode}.png"),
                                full_page=True)
            for i in range(figs.count()):
                # the image with a margin of the page around it, so the
                # screenshot shows how it sits on the theme's background.
                # Scroll it into the viewport and clip in viewport
                # coordinates: a full-page capture resizes the viewport and
                # can reflow the page between measuring and capturing.
                fig = figs.nth(i)
                fig.scroll_into_view_if_needed()
                page.evaluate(_NEXT_FRAMES_JS)
                box = fig.bounding_box()
                if not box or box["width"] < 1:
                    continue
                m = 40
                page.screenshot(
                    path=str(outdir / f"{stem}-{mode}-fig{i + 1}.png"),
                    clip={"x": max(box["x"] - m, 0), "y": max(box["y"] - m, 0),
                          "width": box["width"] + 2 * m,
                          "height": box["height"] + 2 * m})


def check_book(html_root: Path, pages: list[str] | None = None,
               screenshot_dir: Path | None = None,
               screenshot_pages: tuple[str, ...] = (SPEC_PAGE,)
               ) -> list[PageResult]:
    html_root = Path(html_root)
    if pages is None:
        pages = pages_from_toc(html_root)
    with BookBrowser() as bb:
        return [bb.check_page(html_root, rel, screenshot_dir,
                              full_page=rel in screenshot_pages)
                for rel in pages]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("html_root", nargs="?", default=str(ROOT / "_build/html"))
    ap.add_argument("--screenshots", default=str(ROOT / "_build/screenshots"))
    ap.add_argument("--all", action="store_true",
                    help="every .html file instead of the pages of _toc.yml")
    args = ap.parse_args(argv)
    root = Path(args.html_root)
    pages = all_pages(root) if args.all else pages_from_toc(root)
    results = check_book(root, pages, Path(args.screenshots))
    for r in results:
        print(r.summary())
    bad = [r for r in results if not (r.ok and r.clean)]
    print(f"{len(results) - len(bad)} passed, {len(bad)} failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
