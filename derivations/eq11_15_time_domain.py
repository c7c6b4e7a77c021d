"""Eq. 11-15: the adaptive law and the time-domain chain to the delay-differential equation in c.

Run: python derivations/eq11_15_time_domain.py
"""
from _show import show

if __name__ == "__main__":
    show("11", "12", "13", "14", "15")
