"""The HTML reports read in a real browser: Debian's chromium, driven headless by Playwright.

At a phone's width (390 px) and a laptop's (1280 px) no page is wider than
the viewport and no table cell is taller than one 800 px screen: what a
reader sees, measured where the reader sees it.  ``make test`` installs
chromium (as root); without it these tests skip, except under ``CI=true``,
where a missing browser is a failure rather than a silent pass.
"""

import os
import shutil

import pytest

CHROMIUM = shutil.which("chromium")
SCREEN_HEIGHT = 800

if CHROMIUM is None:
    if os.environ.get("CI") == "true":
        pytest.fail("chromium is not installed: 'make test' installs it (apt-get, as root)",
                    pytrace=False)
    pytest.skip("chromium is not installed (apt-get install chromium)", allow_module_level=True)

playwright = pytest.importorskip("playwright.sync_api")

MEASURE = """() => {
  let tallest = 0, tallText = '';
  for (const c of document.querySelectorAll('td, th')) {
    const h = c.getBoundingClientRect().height;
    if (h > tallest) { tallest = h; tallText = c.textContent.trim().slice(0, 60); }
  }
  return {width: document.documentElement.scrollWidth, viewport: window.innerWidth,
          tallest: Math.round(tallest), tallText, maths: document.querySelectorAll('math').length};
}"""



@pytest.fixture(scope="module")
def browser():
    with playwright.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        yield b
        b.close()


def measure(browser, path, width):
    page = browser.new_page(viewport={"width": width, "height": SCREEN_HEIGHT})
    try:
        page.goto(path.as_uri())
        return page.evaluate(MEASURE)
    finally:
        page.close()


PAGES = ["rp-model.html", "h-extrema.html", "collision-episodes.html", "index.html"]


@pytest.mark.parametrize("width", [390, 1280])
@pytest.mark.parametrize("page", PAGES)
def test_no_page_wider_than_the_screen_and_no_cell_taller(reports, browser, page, width):
    m = measure(browser, reports / page, width)
    assert m["width"] <= m["viewport"], f"{page} is {m['width']} px wide at {width} px"
    assert m["tallest"] <= SCREEN_HEIGHT, f"a cell of {page} is {m['tallest']} px tall: {m['tallText']!r}"


def test_the_derivations_are_mathml(reports, browser):
    assert measure(browser, reports / "rp-model.html", 1280)["maths"] >= 10
    # Exercise 2's residual, laws (11)-(13), projector and conditions: 13 formulas
    assert measure(browser, reports / "collision-episodes.html", 1280)["maths"] >= 13


def test_the_measure_sees_a_wide_page(browser, tmp_path):
    # the test can fail: a page with a 2000 px table and a tall cell
    page = tmp_path / "wide.html"
    page.write_text('<table><tr><td style="min-width:2000px;height:900px">x</td></tr></table>')
    m = measure(browser, page, 390)
    assert m["width"] > m["viewport"] and m["tallest"] > SCREEN_HEIGHT
