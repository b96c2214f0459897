"""Re-execute notebooks in place so their stored outputs match the code.

Usage: python tools/execute_notebooks.py notebooks/*.ipynb

Each notebook runs from the notebooks/ folder with the kernel named in it;
the stored outputs are what nbval later compares against.
"""
import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

for name in sys.argv[1:]:
    path = Path(name)
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=900, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    nbformat.write(nb, path)
    print(f"executed {path}")
