"""Integer-order realisations of FO operators and systems (layer 2: may import the ground and systems).

* :mod:`.oustaloup`: Oustaloup's and the refined (Xue) Oustaloup approximations of ``s^alpha`` as
  zero-pole-gain data, their frequency responses and the default band and order
  (:mod:`.defaults`);
* :mod:`.methods`: CFE, Matsuda and Carlson filters of ``s^alpha`` and Charef's fractional pole,
  in zero-pole-gain form;
* :mod:`.realise`: a whole :class:`~foanalysis.systems.FOTF` (improper ones with a stated
  roll-off) as a python-control state-space or transfer-function model (``G.approximate()``);
* :mod:`.discretise`: discrete-time realisations at a sample time (indirect bilinear/matched/ZOH
  Oustaloup, direct Tustin/Al-Alaoui CFE and power series, Grunwald-Letnikov and Lubich FIR), with
  their error against the exact response;
* :mod:`.zmaps`: the generating functions and root maps behind :mod:`.discretise`;
* :mod:`.fir`: the short-memory FIR weights of ``s^a`` (Grunwald-Letnikov, Lubich's BDF2);
* :mod:`.precision`: the sections run in float32 and fixed point against float64, and the split
  sections (real poles in first-order rows) that hold in float32;
* :mod:`.export`: the second-order sections of a discrete realisation as C, Python or JSON text.

The sampled loop (the discrete controller with the continuous plant through a ZOH) needs the time
and analysis layers: :mod:`foanalysis.design.sampled_loop` (``DiscreteApproximation.verify``).
"""
