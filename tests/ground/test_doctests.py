"""Every numpydoc ``Examples`` block of the package runs and prints what it says (doctest)."""
import doctest
import importlib
import pkgutil

import pytest

import foanalysis

# the package itself and every module below it (walk_packages leaves out the root)
MODULES = ["foanalysis"] + sorted(m.name for m in pkgutil.walk_packages(foanalysis.__path__, "foanalysis."))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} docstring examples of {name} fail"


def test_every_module_file_is_run():
    # a module the walk missed (a folder without __init__.py, a failed import) would go untested
    import os

    root = os.path.dirname(foanalysis.__file__)
    files = {os.path.relpath(os.path.join(d, f), os.path.dirname(root))[:-3].replace(os.sep, ".").removesuffix(".__init__")
             for d, _, fs in os.walk(root) for f in fs if f.endswith(".py")}
    assert files == set(MODULES)
