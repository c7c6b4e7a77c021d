"""Eq. 16: Laplace transform of eq. 15 (the sigma term belongs in the denominator).

Run: python derivations/eq16_laplace.py
"""
from _show import show

if __name__ == "__main__":
    show("16")
