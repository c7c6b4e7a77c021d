"""results.py: the deprecated dict access of result objects answers like the old dict, and warns."""
import warnings
from dataclasses import dataclass

import pytest

from foanalysis.results import DictAccess


@dataclass(frozen=True)
class _Result(DictAccess):
    a: int
    b: object

    def as_dict(self):
        return {"a": self.a, "b": self.b}


def test_dict_access_answers_like_the_dict_and_warns_each_way():
    r, old = _Result(1, [2]), {"a": 1, "b": [2]}
    with pytest.warns(DeprecationWarning, match=r"_Result is a result object, not a dict: result\['a'\] is "
                                                r"deprecated; use result.a"):
        assert r["a"] == old["a"]
    with pytest.warns(DeprecationWarning, match=r"result.get\('c'\)"):
        assert r.get("c", 5) == old.get("c", 5)
    with pytest.warns(DeprecationWarning, match="in result"):
        assert ("b" in r) and ("c" not in r)
    with pytest.warns(DeprecationWarning):
        assert dict(r.items()) == old and list(r.keys()) == list(old)
    with pytest.raises(KeyError), pytest.warns(DeprecationWarning):
        r["c"]


def test_attribute_access_does_not_warn():
    r = _Result(1, 2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert (r.a, r.b, r.as_dict()) == (1, 2, {"a": 1, "b": 2})
