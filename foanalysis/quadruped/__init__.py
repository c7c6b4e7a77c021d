"""Quadruped walking experiment of the paper's Sec. 4.2 (Fig. 10-11) on MuJoCo.

Modules: :mod:`.model` (MJCF loading, dimensions, masses, leg kinematics), :mod:`.controllers`
(joint PD and FO impedance at the feet), :mod:`.gait` (drop, settle, trot reference),
:mod:`.metrics` (peaks, landing oscillation, torque smoothness) and :mod:`.run` (the experiment,
:func:`run_quadruped`).  Nothing heavy is imported here.
"""
__all__ = []
