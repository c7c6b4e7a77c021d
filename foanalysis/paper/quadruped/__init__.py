"""Quadruped walking experiment of the paper's Sec. 4.2 (Fig. 10-11) on MuJoCo.

Modules: :mod:`.model` (MJCF loading, dimensions and masses, name lookups, leg kinematics),
:mod:`.gait` (drop, settle, trot with a Bezier swing, load shares), :mod:`.cartesian` (the foot
impedance form of both controllers and their shared feed-forward), :mod:`.controllers` (PD and
FO impedance laws, the other realisations), :mod:`.contacts` (foot contact forces, falls),
:mod:`.metrics` (peaks, force balance, bounces, tracking, landing, torques), :mod:`.run` (one run,
:func:`~.run.run_quadruped`), :mod:`.result` (its :class:`~.result.QuadrupedResult`),
:mod:`.study` (the sensitivity study and its verdict) and :mod:`.render` (off-screen frames of
recorded poses).  Nothing heavy is imported here.
"""
__all__ = []
