"""The paper's claims in one place: its printed numbers, the tolerance each is judged with and why,
and the functions that turn a measurement into a verdict (:mod:`.claims`); the few measurements
on analytic models that the verdicts need (:mod:`.measures`); its errata that are not equations of
the derivation chain (:data:`.claims.TEXT_ERRATA`).

Report sections only render what these functions return.
"""
from .claims import (
    KINDS,
    PRINTED,
    VERDICTS,
    PrintedValue,
    count_verdicts,
    make_claim,
    verdict_all,
    verdict_fraction,
    verdict_over_conditions,
    verdict_monotonic,
    verdict_param_interval,
    verdict_ranking,
    verdict_value,
)

__all__ = ["KINDS", "PRINTED", "VERDICTS", "PrintedValue", "count_verdicts", "make_claim", "verdict_all",
           "verdict_fraction", "verdict_monotonic", "verdict_over_conditions", "verdict_param_interval", "verdict_ranking", "verdict_value"]
