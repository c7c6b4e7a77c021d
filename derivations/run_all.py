"""Run the whole chain eq. 1-20 and the bounds (same content as `foanalysis derive`).

Run: python derivations/run_all.py
"""
import runpy
from pathlib import Path

if __name__ == "__main__":
    here = Path(__file__).parent
    for script in sorted(here.glob("eq*.py")) + [here / "sigma_bounds.py"]:
        runpy.run_path(str(script), run_name="__main__")
