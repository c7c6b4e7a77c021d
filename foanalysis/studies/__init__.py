"""Design studies: any analysis over a parameter grid and/or a Monte-Carlo sample, run chunk by
chunk on Dask, stored as a labelled, resumable xarray/zarr dataset.

    >>> import os, tempfile
    >>> from foanalysis.studies import Study, run_study, summarize
    >>> st = Study.from_dict({"analysis": "stability", "grid": {"alpha": [1.3], "sigma": [0.05, 0.5]}})
    >>> out = os.path.join(tempfile.mkdtemp(), "stab")
    >>> run_study(st, out, scheduler="serial", progress=False).complete
    True
    >>> summarize(out)["stable_fraction"]   # sigma = 0.05 is below the exact bound 0.19, 0.5 above
    0.5

The description format is in :mod:`.spec`, the analyses in :mod:`.analyses`, execution (chunks,
estimates, schedulers, retries, resume) in :mod:`.execute`, the file format in :mod:`.store`.
"""
from .analyses import (
    ANALYSES,
    Analysis,
    Output,
    Param,
    get_analysis,
    register_analysis,
    system_analysis,
    system_parameters,
)
from .execute import RunResult, StudyError, compute_chunk, estimate, local_cluster, plan_chunks, run_study
from .spec import DISTRIBUTIONS, GRID_KINDS, Study, load_study
from .store import open_results
from .summary import StudyHistogram, StudyMap, completed_mask, histogram, stability_map, summarize

__all__ = ["ANALYSES", "Analysis", "Output", "Param", "get_analysis", "register_analysis", "system_analysis",
           "system_parameters", "RunResult",
           "StudyError", "compute_chunk", "estimate", "local_cluster", "plan_chunks", "run_study", "DISTRIBUTIONS",
           "GRID_KINDS", "Study", "load_study", "open_results", "StudyHistogram", "StudyMap",
           "completed_mask", "histogram", "stability_map", "summarize"]
