"""The FO system object as a python-control citizen: a ``control.TransferFunction`` subclass, lazily.

Why a subclass of ``TransferFunction`` (and not of ``LTI``, nor a duck-typed protocol): python-control
0.10.2 decides by ``isinstance(sys, (StateSpace, TransferFunction))`` whether ``bode_plot``,
``nichols_plot``, ``nyquist_plot`` and ``singular_values_plot`` compute a response or read one, so a
plain ``LTI`` is taken for response data (``AttributeError: plot_phase``).  And ``tf / G`` reaches
``G.__rtruediv__`` only through Python's reflected-operator rule, which tries the right operand first
when its type is a subclass of the left operand's type; ``TransferFunction.__truediv__`` converts
its operand and raises before Python would fall back.

Why lazily: ``import control`` costs about 1.7 s (it imports matplotlib and scipy), and ``import
foanalysis``, the CLI and the exact FO computations (margins, steps, stability) need none of it.
So :class:`ControlCitizen`, the base of :class:`~foanalysis.systems.fotf.FOTF`, starts on a plain
class and is re-based on ``control.TransferFunction`` the moment python-control is imported (a
one-shot ``sys.meta_path`` hook, or at once if it already is).  Nothing can tell the difference:
asking ``isinstance(G, control.TransferFunction)`` or handing ``G`` to python-control needs
python-control imported.

What a subclass inherits must not compute anything wrong on an FO system.  Every member of
``TransferFunction`` is either FO-correct here or in ``FOTF`` (evaluation, ``horner``, poles, zeros,
``dcgain``, ``bandwidth``, ``feedback``, arithmetic, ``frequency_response``, ``G[0, 0]``, names,
``to_tf``/``to_ss`` of an integer-order system), or refuses with a :class:`NotRationalError` that
names what to use instead (``num_array``/``den_array``/``num_list``/``den_list``, ``minreal``,
``sample``, ``append``, ``returnScipySignalLTI``, signal renaming).  Two python-control paths stay
closed, by python-control's code and not by choice (no monkeypatching):

* ``control.feedback(sys1, G)`` with a python-control ``sys1`` (or a number) runs
  ``TransferFunction.feedback``, which reads ``G.num_array`` and multiplies coefficient arrays into
  a new ``TransferFunction``: no hook dispatches on ``G``.  It raises the :class:`NotRationalError`
  pointing to ``foanalysis.feedback(sys1, G)`` (``control.feedback(G, sys1)`` works).
* ``ss * G``, ``ss + G``, ``ss - G`` with a python-control ``StateSpace`` on the left convert every
  ``TransferFunction`` operand with ``_convert_to_statespace``, which reads the coefficient lists
  ``G.num``; an FOTF's ``num`` is its quasi-polynomial, which refuses to be read as one
  (:func:`coefficients_refused`; ``G * ss``, ``G + ss``, ``ss / G`` work).
"""
import sys
import types

from ..errors import ParameterError

__all__ = ["ControlCitizen", "NotRationalError", "RootsUnavailable", "install", "roots_or_not_implemented"]


class NotRationalError(ParameterError):
    """An FO system asked for what only a rational (polynomial) transfer function has."""


class RootsUnavailable(ParameterError, NotImplementedError):
    """Poles or zeros that cannot be listed (a delayed denominator has infinitely many).

    Also a ``NotImplementedError`` because python-control's default frequency range skips, by
    catching exactly that, a system whose poles it cannot read: ``control.bode_plot(G)`` of a loop
    closed around a delay still draws.
    """


def roots_or_not_implemented(find, *args):
    """``find(*args)``, its ``ParameterError`` re-raised as :class:`RootsUnavailable` (same message).

    Parameters
    ----------
    find : callable
        The root finder (``foanalysis.systems.roots.system_roots``).
    *args
        Its arguments.
    """
    try:
        return find(*args)
    except RootsUnavailable:
        raise
    except ParameterError as e:
        raise RootsUnavailable(str(e)) from None


def refuse(what, instead):
    """A :class:`NotRationalError` for ``what`` of an FO system, naming what to use ``instead``."""
    return NotRationalError(f"{what}: an FO system (FOTF) has no polynomial coefficients; {instead}")


_APPROXIMATE = "for a python-control system use G.approximate() (integer orders: G.to_control())"


def coefficients_refused():
    """The error when python-control reads an FOTF's ``num``/``den`` (quasi-polynomials) as coefficients."""
    return refuse("python-control read the num/den of an FO system as coefficient lists",
                  "it does so in ss * G, ss + G, ss - G, control.feedback(ss, G), "
                  "control.ss(G), control.step_response(G), control.stability_margins(G), root locus and "
                  "interconnect. Write G * ss, G + ss, foanalysis.feedback(ss, G), G.step_response(t), "
                  "foanalysis.stability_margins(G); " + _APPROXIMATE)


class _WithoutControl:
    """The base of :class:`ControlCitizen` until python-control is imported (see the module note)."""


class ControlCitizen(_WithoutControl):
    """What python-control calls on a system, FO-correct or refused; re-based on ``TransferFunction``.

    Mixed into :class:`~foanalysis.systems.fotf.FOTF`; needs its ``__call__``, ``dcgain``,
    ``relative_degree``, ``num``/``den`` and ``to_control``.

    Parameters
    ----------
    *args, **kwargs
        The signature of ``control.TransferFunction``'s constructor once re-based; never called
        (an FOTF is built by its own ``__init__`` or ``from_quasipolys``).
    """

    # an FOTF is SISO, continuous-time, without states; python-control reads these names
    dt = 0
    ninputs = 1
    noutputs = 1
    nstates = None
    _repr_format = None
    input_index = types.MappingProxyType({"u[0]": 0})
    output_index = types.MappingProxyType({"y[0]": 0})
    state_index = types.MappingProxyType({})

    def issiso(self):
        """True: an FOTF is single-input single-output."""
        return True

    def isctime(self, strict=False):
        """True: an FOTF is continuous-time.

        Parameters
        ----------
        strict : bool
            python-control's flag (an FOTF's timebase is always set: ``dt = 0``).
        """
        return True

    def isdtime(self, strict=False):
        """False: an FOTF is continuous-time.

        Parameters
        ----------
        strict : bool
            python-control's flag (an FOTF's timebase is always set: ``dt = 0``).
        """
        return False

    def update_names(self, **kwargs):
        """Rename the system as ``control.series(..., name=...)`` does; signal names do not apply.

        Parameters
        ----------
        **kwargs
            ``name`` only (``inputs``/``outputs``/``states`` name signals an FOTF does not carry).
        """
        name = kwargs.pop("name", None)
        if kwargs:
            raise ParameterError(f"an FOTF has no named signals: {', '.join(sorted(kwargs))} cannot be set")
        if name is not None:
            self.name = str(name)

    def set_inputs(self, inputs, prefix="u"):
        """Refused: an FOTF has one unnamed input (python-control's setter would change ``ninputs``).

        Parameters
        ----------
        inputs : int or list of str
            What python-control would set.
        prefix : str
            Its signal-name prefix.
        """
        raise ParameterError(f"an FOTF has one input and no signal names: inputs cannot be set to {inputs!r}")

    def set_outputs(self, outputs, prefix="y"):
        """Refused: an FOTF has one unnamed output.

        Parameters
        ----------
        outputs : int or list of str
            What python-control would set.
        prefix : str
            Its signal-name prefix.
        """
        raise ParameterError(f"an FOTF has one output and no signal names: outputs cannot be set to {outputs!r}")

    def set_states(self, states, prefix="x"):
        """Refused: an FOTF has no states.

        Parameters
        ----------
        states : int or list of str
            What python-control would set.
        prefix : str
            Its signal-name prefix.
        """
        raise ParameterError(f"an FOTF has no states: states cannot be set to {states!r}")

    # --- evaluation in python-control's shapes -------------------------------------------------
    def horner(self, x, warn_infinite=True):
        """``G(x)`` in python-control's ``(noutputs, ninputs, len(x))`` shape (exact, not Horner's rule).

        Parameters
        ----------
        x : complex or 1-D array_like of complex
            Points on the principal sheet.
        warn_infinite : bool
            Accepted for python-control; a pole evaluates to ``inf`` without a warning.
        """
        import numpy as np

        s = np.atleast_1d(np.asarray(x, dtype=complex))
        if s.ndim > 1:
            raise ParameterError(f"x must be a 1-D array of points, got shape {s.shape}")
        return self(s).reshape(1, 1, -1)

    def __getitem__(self, key):
        """``G[0, 0]`` (or any index/slice selecting the one input and output) is ``G`` itself."""
        k = key if isinstance(key, tuple) else (key,)
        try:
            picked = [range(1)[i] for i in k] if len(k) <= 2 else None
        except (IndexError, TypeError):
            picked = None
        if picked is None or any(isinstance(p, range) and len(p) != 1 for p in picked):
            raise ParameterError(f"an FOTF is SISO: only [0, 0] (or slices of it) index it, got [{key!r}]")
        return self

    def _isstatic(self):
        """True for a constant gain (python-control's memoryless test)."""
        return all(a == 0 and L == 0 for p in (self.num, self.den) for a, L, _ in p.terms)

    def bandwidth(self, dbdrop=-3):
        """First frequency where ``|G(jw)|`` falls ``dbdrop`` dB below ``|G(0)|`` (python-control's rule).

        python-control's ``LTI.bandwidth`` searches the range its poles and zeros suggest; an FO
        system's corners are not its poles (``1/(0.01 s^0.5 + 1)`` has none), so the search runs
        over every corner, widened by 3 decades, and on along the high-frequency asymptote.

        Parameters
        ----------
        dbdrop : float
            Drop in dB, < 0.

        Returns
        -------
        float
            rad/s; ``nan`` for an infinite DC gain, ``inf`` when the gain never drops that far.
        """
        import math

        import numpy as np
        from scipy.optimize import brentq

        from .frequency import OMEGA_RANGE, default_range

        if not isinstance(dbdrop, (int, float)) or isinstance(dbdrop, bool) or not dbdrop < 0:
            raise ParameterError(f"dbdrop must be a negative number of dB, got {dbdrop!r}")
        dc = abs(self.dcgain())
        if math.isinf(dc):
            return math.nan
        target = dc * 10.0 ** (dbdrop / 20.0)
        lo, hi = default_range(self)
        while True:
            w = np.logspace(math.log10(lo), math.log10(hi), 400)
            below = np.nonzero(np.abs(self.freqresp(w)) < target)[0]
            if below.size:
                i = below[0]
                if i == 0:
                    return float(w[0])
                f = lambda x: abs(self.freqresp(np.array([x]))[0]) - target  # noqa: E731
                return float(brentq(f, w[i - 1], w[i], xtol=1e-14 * w[i], rtol=4 * np.finfo(float).eps))
            if self.relative_degree <= 0 or hi >= OMEGA_RANGE[1] / 10:
                return math.inf
            lo, hi = hi, min(hi * 1e3, OMEGA_RANGE[1] / 10)

    # --- conversions -------------------------------------------------------------------------
    def to_tf(self, *args, **kwargs):
        """``control.TransferFunction`` of an integer-order, delay-free system (else refused).

        Parameters
        ----------
        *args, **kwargs
            python-control's ``tf()`` options; none apply (refused if given).
        """
        if args or kwargs:
            raise ParameterError("to_tf of an FOTF takes no arguments")
        if not self.is_integer_order or self.num.has_delay or self.den.has_delay:
            raise refuse("a python-control TransferFunction", _APPROXIMATE)
        return self.to_control()

    def to_ss(self, *args, **kwargs):
        """``control.StateSpace`` of an integer-order, delay-free system (else refused).

        Parameters
        ----------
        *args, **kwargs
            As :meth:`to_tf`.
        """
        import control

        return control.ss(self.to_tf(*args, **kwargs))

    # --- refused: what only a polynomial transfer function has -------------------------------
    @property
    def num_array(self):
        """Refused: an FO numerator is a quasi-polynomial (:attr:`num`), not a coefficient array."""
        raise refuse("num_array", "python-control's feedback(sys1, G) with sys1 a python-control system or a "
                                  "number reads it: use foanalysis.feedback(sys1, G) (same sign convention), "
                                  "or control.feedback(G, sys1) with G first; " + _APPROXIMATE)

    @property
    def den_array(self):
        """Refused: an FO denominator is a quasi-polynomial (:attr:`den`), not a coefficient array."""
        raise refuse("den_array", _APPROXIMATE)

    @property
    def num_list(self):
        """Refused, as :attr:`num_array`."""
        raise refuse("num_list", _APPROXIMATE)

    @property
    def den_list(self):
        """Refused, as :attr:`den_array`."""
        raise refuse("den_list", _APPROXIMATE)

    def _common_den(self, *args, **kwargs):
        raise refuse("a common-denominator coefficient form", _APPROXIMATE)

    def _truncatecoeff(self):
        raise refuse("coefficient truncation", _APPROXIMATE)

    def minreal(self, tol=None):
        """Refused: there is no FO ``minreal`` (the normal form cancels only powers of s and delays).

        Parameters
        ----------
        tol : float, optional
            python-control's tolerance (unused).
        """
        raise refuse("minreal", "an FOTF cancels common powers of s and common delays itself, nothing else")

    def sample(self, Ts, method="zoh", alpha=None, prewarp_frequency=None, name=None, copy_names=True, **kwargs):
        """Refused: python-control's discretisations are polynomial; use ``G.discretise(dt)``.

        Parameters
        ----------
        Ts, method, alpha, prewarp_frequency, name, copy_names, **kwargs
            python-control's ``sample`` arguments (unused).
        """
        raise refuse("sample", "use G.discretise(dt) (FO discretisation with its error over the band)")

    def returnScipySignalLTI(self, strict=True):
        """Refused: scipy.signal systems are rational.

        Parameters
        ----------
        strict : bool
            python-control's flag (unused).
        """
        raise refuse("returnScipySignalLTI", _APPROXIMATE)

    def append(self, other):
        """Refused: an FOTF is SISO (python-control's ``append`` builds a MIMO coefficient array).

        Parameters
        ----------
        other : system
            What would be appended.
        """
        raise refuse("append (a MIMO coefficient array)", _APPROXIMATE)

    def initial_response(self, *args, **kwargs):
        """Refused: python-control's initial response needs a state space; see ``G.forced_response``.

        Parameters
        ----------
        *args, **kwargs
            python-control's ``initial_response`` arguments (unused).
        """
        raise refuse("initial_response (a state-space simulation)",
                     "use G.forced_response(t, 0 * t, ic=...) for the free response from initial conditions")

    def ispassive(self):
        """Refused: python-control's passivity test needs a state space."""
        raise refuse("ispassive (a state-space LMI)", _APPROXIMATE)

    # --- notebook display --------------------------------------------------------------------
    def _repr_eval_(self):
        return repr(self)

    def _repr_html_(self):
        # None: notebooks then show _repr_latex_ (python-control's HTML reads the coefficient arrays)
        return None


def _enable():
    """Re-base :class:`ControlCitizen` on ``control.TransferFunction`` if python-control is loaded."""
    control = sys.modules.get("control")
    tf = getattr(control, "TransferFunction", None)
    if not isinstance(tf, type):
        return False
    if ControlCitizen.__bases__ != (tf,):
        ControlCitizen.__bases__ = (tf,)
    if _ControlWatcher in sys.meta_path:
        sys.meta_path.remove(_ControlWatcher)
    return True


class _RunThenEnable:
    """The loader of ``control``, wrapped: runs the module, then :func:`_enable`."""

    def __init__(self, loader):
        self._loader = loader

    def __getattr__(self, name):
        return getattr(self._loader, name)

    def create_module(self, spec):
        return self._loader.create_module(spec)

    def exec_module(self, module):
        self._loader.exec_module(module)
        _enable()


class _ControlWatcher:
    """A one-shot ``sys.meta_path`` finder: ``control``'s own spec, its loader wrapped."""

    @classmethod
    def find_spec(cls, name, path=None, target=None):
        if name != "control":
            return None
        for finder in sys.meta_path:
            if finder is cls or not hasattr(finder, "find_spec"):
                continue
            spec = finder.find_spec(name, path, target)
            if spec is not None:
                if spec.loader is not None and hasattr(spec.loader, "exec_module"):
                    spec.loader = _RunThenEnable(spec.loader)
                return spec
        return None


def install():
    """Make FOTF a ``TransferFunction`` now (python-control loaded) or when python-control is imported."""
    if not _enable() and _ControlWatcher not in sys.meta_path:
        sys.meta_path.insert(0, _ControlWatcher)
