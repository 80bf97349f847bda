"""The docstring examples of every robocheck module, run as tests so they cannot drift."""

import doctest
import importlib
import pkgutil

import pytest

#: the card's folders, installed under the one import root (``robocheck`` itself is a
#: namespace, which pkgutil cannot walk through an editable install's finder)
TOP = ("robocheck.cli", "robocheck.analyses", "robocheck.reports", "robocheck.templates")


def _modules():
    names = list(TOP)
    for top in TOP:
        pkg = importlib.import_module(top)
        names += [info.name for info in pkgutil.walk_packages(pkg.__path__, top + ".")]
    return sorted(names)


MODULES = _modules()


def test_every_package_is_found():
    # the walk must see the packages of the card's folders, or this file tests nothing
    for pkg in ("robocheck.cli", "robocheck.analyses.core", "robocheck.analyses.rp",
                "robocheck.analyses.arm6r", "robocheck.reports"):
        assert pkg in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(module, name):
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} doctest examples of {name} failed"
