"""Eq. 17: characteristic polynomial with the paper's approximation S ~ (1 - Ts)/(Ts).

Run: python derivations/eq17_characteristic.py
"""
from _show import show

if __name__ == "__main__":
    show("17")
