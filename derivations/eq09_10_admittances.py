"""Eq. 9 vs eq. 10: parallel (eq. 9) and series (eq. 10) connection of the same two branches.

Run: python derivations/eq09_10_admittances.py
"""
from _show import show

if __name__ == "__main__":
    show("9", "10")
