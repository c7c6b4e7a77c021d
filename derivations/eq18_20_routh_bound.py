"""Eq. 18-20: Routh table, stability conditions and the bound on sigma.

Run: python derivations/eq18_20_routh_bound.py
"""
from _show import show

if __name__ == "__main__":
    show("18", "19", "20")
