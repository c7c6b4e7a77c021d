"""Eq. 1-2: Grunwald-Letnikov definition and the recursion for its weights (signed binomials).

Run: python derivations/eq01_02_gl_weights.py
"""
from _show import show

if __name__ == "__main__":
    show("1", "2")
