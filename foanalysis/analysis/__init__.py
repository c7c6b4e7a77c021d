"""Analyses of FO systems on their exact responses: margins, norms, Routh-Hurwitz (layer 4: may import
the ground, systems, approx and time)."""
from .margins import MarginsResult, stability_margins
from .norms import NormResult, h2_norm, hinf_norm, system_norms

__all__ = ["stability_margins", "MarginsResult", "hinf_norm", "h2_norm", "system_norms", "NormResult"]
