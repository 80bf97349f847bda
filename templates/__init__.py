"""What the reports look like: jinja2 templates, CSS, the Typst preamble.

One folder per format (``html/``, ``typst/``, ``markdown/``).
"""

from pathlib import Path

#: the folder holding the template folders
ROOT = Path(__file__).resolve().parent
