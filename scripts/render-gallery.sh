#!/usr/bin/env bash
# Runs every notebook of examples/notebooks/ and renders it to HTML with its outputs (nbconvert)
# in docs/gallery/, with an index page; the repository keeps the notebooks' outputs stripped.
# Needs a Release build (scripts/build.sh) and the test packages (scripts/install-deps.sh --tests).
set -euo pipefail
cd "$(dirname "$0")/.."
gallery=docs/gallery
mkdir -p "$gallery"
export PYTHONPATH=$PWD/build/python PYDEVD_DISABLE_FILE_VALIDATION=1
executed=$(mktemp -d)
trap 'rm -rf "$executed"' EXIT
items=""
for notebook in examples/notebooks/*.ipynb; do
  name=$(basename "$notebook" .ipynb)
  /usr/bin/python3 tests/notebooks/run_notebook.py "$notebook" 900 --save "$executed/$name.ipynb"
  /usr/bin/python3 -m nbconvert --to html --log-level WARN --output-dir "$gallery" "$executed/$name.ipynb"
  title=$(/usr/bin/python3 -c "import nbformat,sys; print(nbformat.read(sys.argv[1], 4).cells[0].source.splitlines()[0].lstrip('# '))" "$notebook")
  items+="<li><a href=\"$name.html\">$title</a> (<code>$notebook</code>)</li>"
done
cat > "$gallery/index.html" <<HTML
<!doctype html><html><head><meta charset="utf-8"><title>rockdem notebook gallery</title>
<style>body{font-family:sans-serif;max-width:50em;margin:2em auto;line-height:1.5}</style></head><body>
<h1>rockdem notebook gallery</h1>
<p>Each notebook of <code>examples/notebooks/</code>, run top to bottom by <code>scripts/render-gallery.sh</code>
(rockdem $(git rev-parse --short=12 HEAD)); the test suite runs the same notebooks (<code>ctest -L notebook</code>).</p>
<ul>$items</ul></body></html>
HTML
echo "gallery: $gallery/index.html"
