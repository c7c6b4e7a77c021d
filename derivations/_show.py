"""Printing helper shared by the derivation scripts (not part of the package)."""
import textwrap

from foanalysis.paper.derivation import derivation_step

__all__ = ["show"]


def show(*equations):
    """Print each printed equation beside our derivation, with the verdict and the note."""
    for eq in equations:
        st = derivation_step(eq)
        print(f"=== eq. {st.equation}: {st.title} [{st.kind}] -> {'AGREES' if st.agrees else 'DIFFERS'}")
        print("printed :", st.as_dict()["printed"])
        print("derived :", st.as_dict()["derived"])
        print(textwrap.fill(st.note, 110, initial_indent="note    : ", subsequent_indent="          "))
        if st.erratum:
            print(textwrap.fill("correct : " + st.erratum["correct"], 110, subsequent_indent="          "))
        print()
