#!/usr/bin/env bash
# Re-vendor MathJax into _vendor/mathjax from the npm registry (run by hand; the
# build never fetches anything). Checks the tarball against the recorded sha256.
set -euo pipefail
version=3.2.2
sha=1b9c0a1c44df864e915690558e72adb9cc5203360daefd385084ced3b6c64c09
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && npm pack "mathjax@$version" >/dev/null)
echo "$sha  $tmp/mathjax-$version.tgz" | sha256sum -c -
tar -xzf "$tmp/mathjax-$version.tgz" -C "$tmp"
dst="$here/_vendor/mathjax"
rm -rf "$dst/tex-chtml.js" "$dst/input" "$dst/output"
mkdir -p "$dst/input/tex" "$dst/output/chtml/fonts"
cp "$tmp/package/es5/tex-chtml.js" "$tmp/package/LICENSE" "$dst/"
cp -r "$tmp/package/es5/input/tex/extensions" "$dst/input/tex/"
cp -r "$tmp/package/es5/output/chtml/fonts/woff-v2" "$dst/output/chtml/fonts/"
