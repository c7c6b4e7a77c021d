"""Integer-order realisations of FO operators and systems (layer 2: may import the ground and systems).

* :mod:`.oustaloup`: Oustaloup's and the refined (Xue) Oustaloup approximations of ``s^alpha`` as
  zero-pole-gain data, their frequency responses and the default band and order
  (:mod:`.defaults`);
* :mod:`.realise`: a whole :class:`~foanalysis.systems.FOTF` as a python-control state-space or
  transfer-function model (``G.approximate()``).
"""
