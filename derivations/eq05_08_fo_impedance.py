"""Eq. 5-8: adaptive IO/FO impedance, the adaptive law, the frequency form and effective mass/damping.

Run: python derivations/eq05_08_fo_impedance.py
"""
from _show import show

if __name__ == "__main__":
    show("5", "6", "7", "8")
