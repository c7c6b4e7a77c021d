"""Issue 29: surviving mutants of foanalysis/studies/store.py (``_array``, ``check_chunks``).

Oracles: the documented one-line damaged-file error naming the real file, and the exception that
zarr itself raises when the damaged chunk is read directly (not through the code under test).
"""
import os
import re

import numpy as np
import pytest

from foanalysis.studies import Study, StudyError, run_study, store, summarize

# 5 x 4 = 20 points in chunks of 4: a tiny study, several chunks
TINY = {"analysis": "stability", "chunk_points": 4, "seed": 3,
        "grid": {"alpha": {"linspace": [1.1, 1.9, 5]}, "sigma": {"logspace": [1e-3, 1.0, 4]}}}


@pytest.fixture
def folder(tmp_path):
    f = str(tmp_path / "s")
    run_study(TINY, f, scheduler="serial", progress=False)
    return f


def test_damaged_array_metadata_names_its_zarr_json(folder):
    # mutant 11: the damaged-store error names <store>/<output>/zarr.json
    path = os.path.join(folder, store.STORE_NAME, "stable", "zarr.json")
    assert os.path.isfile(path)
    with open(path, "w") as f:
        f.write("{")
    with pytest.raises(StudyError) as exc:
        summarize(folder)
    msg = str(exc.value)
    assert msg.startswith(f"{path} is damaged (JSONDecodeError: "), msg


def test_damaged_chunk_names_the_real_exception_type(folder):
    # mutant 95: type(exc).__name__ -> type(None).__name__ in the damaged chunk's message
    import zarr

    st = Study.from_dict(TINY)
    rec = store.read_record(folder)
    cshape = rec["chunk_shape"]
    grid = [-(-n // c) for n, c in zip(st.shape, cshape)]
    cid = 2
    idx = np.unravel_index(cid, grid)
    p = os.path.join(folder, store.STORE_NAME, "stable", "c", *map(str, idx))
    with open(p, "rb") as f:
        data = f.read()
    with open(p, "wb") as f:
        f.write(data[: len(data) // 2])
    # the oracle: what zarr raises reading that chunk directly
    arr = zarr.open_array(os.path.join(folder, store.STORE_NAME, "stable"), mode="r")
    block = tuple(slice(i * c, (i + 1) * c) for i, c in zip(idx, cshape))
    with pytest.raises(Exception) as raised:
        arr[block]
    expected = type(raised.value).__name__
    assert expected != "NoneType"
    s = summarize(folder)
    assert list(s["damaged_chunks"]) == [str(cid)]
    m = re.search(r" is damaged \((\w+): ", s["damaged_chunks"][str(cid)])
    assert m is not None, s["damaged_chunks"]
    assert m.group(1) == expected
