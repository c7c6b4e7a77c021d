"""The paper as one application of the toolbox (layer 7: may import every layer below, not report,
plotting or cli).

Everything specific to the paper lives here: its parameters and scenario (:mod:`.params`), the
impedance models of eq. 6-10 (:mod:`.impedance`) and their frequency comparison
(:mod:`.comparison`), the symbolic derivation of eq. 1-20 (:mod:`.derivation`), the sampled-data
bounds and stability regions (:mod:`.bounds`, :mod:`.sampled_data`, :mod:`.regions`), the contact
simulator (:mod:`.simulation`), the quadruped (:mod:`.quadruped`), the study analyses it registers
with the generic engine (:mod:`.studies`), and the equation index (:mod:`.index`).

Its claims are in one place: its printed numbers, the tolerance each is judged with and why,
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
