#!/usr/bin/env bash
# Build the specification edition (derivations/book/spec_edition.py): the
# document a programme signs, from the JSON of `python -m derivations table
# --format json` (computed in-process; the derivation cache makes it cheap
# after the book's build), compiled with xelatex:
#
#   _build/spec_edition/specification.pdf
#
# Fails on a LaTeX error, a glyph missing from the fonts, or any overfull box.
# Needs TeX Live and the fonts: tools/install_system_deps.sh --pdf-only
# Usage: tools/build_spec_edition.sh [--json FILE]   (a saved JSON instead)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
out=$root/_build/spec_edition
start=$(date +%s)
"$root/.venv/bin/python" -m derivations.book.spec_edition --out "$out" "$@"
cd "$out"
rm -f specification.pdf
# two passes: the page count of the footer ("page N of M") and the longtables
for pass in 1 2; do
  xelatex -interaction=nonstopmode -halt-on-error specification.tex > xelatex.out 2>&1 || {
    echo "build_spec_edition: xelatex failed; the end of $out/specification.log:" >&2
    tail -30 specification.log >&2
    exit 1
  }
done
if grep -q "Missing character" specification.log; then
  echo "build_spec_edition: glyphs missing from the fonts:" >&2
  grep "Missing character" specification.log | sort | uniq -c >&2
  exit 1
fi
overfull=$(grep -c "^Overfull" specification.log || true)
if [ "$overfull" -gt 0 ]; then
  echo "build_spec_edition: $overfull overfull box(es) in $out/specification.log:" >&2
  grep -A2 "^Overfull" specification.log >&2
  exit 1
fi
pages=$(pdfinfo specification.pdf 2>/dev/null | awk '/^Pages:/ {print $2}' || true)
echo "build_spec_edition: $out/specification.pdf (${pages:-?} pages) in $(( $(date +%s) - start )) s"
# beside the HTML book, as the book's own PDF is: the landing page and Part I link it
if [ -d "$root/_build/html/_static" ]; then
  cp specification.pdf "$root/_build/html/_static/specification.pdf"
  echo "build_spec_edition: copied to $root/_build/html/_static/specification.pdf"
fi
