"""Plain JSON values from results: numpy arrays and scalars become lists and numbers, NaN/inf ``None``.

Low in the layers (it imports no other foanalysis module) so that the report and the CLI both
write their JSON with it; ``foanalysis.cli.common.to_jsonable`` is the same function.
"""
import math

__all__ = ["to_jsonable"]


def to_jsonable(obj):
    """Convert numpy arrays/scalars (and NaN/inf -> None) into plain JSON values.

    Parameters
    ----------
    obj : object
        Nested dicts, lists and tuples of numbers, numpy arrays and numpy scalars; other
        values pass through.

    Returns
    -------
    object
        The same structure made of dicts (string keys), lists, bools, ints, floats and None.

    Examples
    --------
    >>> to_jsonable({"x": (1.5, float("nan")), 2: [True]})
    {'x': [1.5, None], '2': [True]}
    """
    try:
        import numpy as np
    except ImportError:  # pragma: no cover
        np = None
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if np is not None:
        if isinstance(obj, np.ndarray):
            return to_jsonable(obj.tolist())
        if isinstance(obj, np.bool_):
            return bool(obj)
        if isinstance(obj, np.integer):
            return int(obj)
        if isinstance(obj, np.floating):
            obj = float(obj)
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    return obj
