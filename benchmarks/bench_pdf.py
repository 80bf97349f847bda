"""Speed of the PDF report: Typst source and compilation of a representative Result.

The Result is the one the PDF tests use (tests/test_pdf.py: every element,
a 2x2 matrix with long entries, a rank-3 array, a figure); it is built once,
outside the timing.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1] / "tests"


def _sample_result():
    if str(TESTS) not in sys.path:
        sys.path.insert(0, str(TESTS))  # test_pdf imports conftest
    spec = importlib.util.spec_from_file_location("robocheck_test_pdf", TESTS / "test_pdf.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.sample_result()


_RESULT = None


def _result():
    global _RESULT
    if _RESULT is None:
        _RESULT = _sample_result()
    return _RESULT


def render_pdf():
    from robocheck.reports.pdf import PdfExporter

    pdf = PdfExporter().render(_result())
    return {"kB": len(pdf) / 1000}


def typst_source_only():
    from robocheck.reports.pdf import typst_source

    doc = typst_source(_result())
    return {"source chars": len(doc.source)}


BENCHMARKS = [
    ("pdf: render representative Result", 0.5, render_pdf),
    ("pdf: Typst source only (printing)", None, typst_source_only),
]
