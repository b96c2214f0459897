#!/usr/bin/env bash
# Install the Debian packages the PDF build and the browser test need:
#   * TeX Live for `jupyter-book build . --builder pdflatex` (xelatex engine,
#     latexmk, the LaTeX packages sphinx and sphinx-jupyterbook-latex load,
#     Cyrillic and Greek language support; the book uses Sphinx's own LaTeX
#     class (use_jupyterbook_latex: false), so texlive-fonts-extra is not needed);
#   * OpenType fonts with Latin, Greek and Cyrillic glyphs (FreeSerif/FreeSans/
#     FreeMono from fonts-freefont-otf; DejaVu as a fallback);
#   * poppler-utils (pdftoppm, pdffonts) to look at the PDF;
#   * chromium, driven by Playwright (pip) for tests/browser;
#   * nodejs, which runs the in-browser calculator's envelope search, random rows,
#     joint model and aided filter for their drift checks against Python
#     (tests/test_envelope_js.py, tests/test_joint_js.py);
#   * graphviz (dot), which draws the traceability page's needflow diagram
#     (sphinx-needs' graphviz engine) for the HTML and the PDF: `make book`
#     runs this script with --book-only.
#
# Idempotent: installs only the packages that are missing, and does nothing
# (no apt-get update either) when everything is already there. Safe to run
# twice at once (a lock: the second waits for the first).
# Usage: tools/install_system_deps.sh [--pdf-only|--browser-only|--book-only]
set -euo pipefail

# One install at a time: `make test` starts the whole install in the background
# from its first second, and the build's own calls (--book-only before the HTML,
# the PDF's) wait here until it is done, then find everything installed.
exec 9>"${TMPDIR:-/tmp}/install_system_deps.lock"
flock 9

pdf_pkgs=(
  texlive-xetex
  texlive-latex-recommended
  texlive-latex-extra
  texlive-fonts-recommended
  texlive-lang-cyrillic
  texlive-lang-greek
  latexmk
  xindy
  fonts-freefont-otf
  fonts-dejavu-core
  poppler-utils
)
browser_pkgs=(
  chromium
  nodejs
)
book_pkgs=(
  graphviz
)

case "${1:-}" in
  --pdf-only) wanted=("${pdf_pkgs[@]}") ;;
  --browser-only) wanted=("${browser_pkgs[@]}") ;;
  --book-only) wanted=("${book_pkgs[@]}") ;;
  "") wanted=("${pdf_pkgs[@]}" "${browser_pkgs[@]}" "${book_pkgs[@]}") ;;
  *) echo "usage: $0 [--pdf-only|--browser-only|--book-only]" >&2; exit 2 ;;
esac

missing=()
for p in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_system_deps: all ${#wanted[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

echo "install_system_deps: installing ${missing[*]}"
start=$(date +%s)
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# --no-install-recommends keeps TeX Live's documentation and the many
# optional packages out (several minutes and >1 GB less).
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_system_deps: done in $(( $(date +%s) - start )) s"
