"""Eq. 3-4: IO impedance and its steady-state force error in an elastic environment.

Run: python derivations/eq03_04_steady_state.py
"""
from _show import show

if __name__ == "__main__":
    show("3", "4")
