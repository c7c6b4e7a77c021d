"""Off-screen MuJoCo renders of recorded quadruped poses (no simulation: the poses are replayed).

Rendering needs the model it draws, so it lives here beside :mod:`.model`, not in
:mod:`foanalysis.plotting` (which draws result objects and never loads a model).  The caller passes
the model; :func:`render_result_frames` builds it from a result's own settings.
"""
import numpy as np

__all__ = ["render_frames", "render_result_frames", "gl_available", "render_quadruped_frames"]


def gl_available():
    """Whether an off-screen OpenGL context can be created in this process.

    Returns
    -------
    (bool, str)
        ``(True, "")`` or ``(False, reason)``.  ``MUJOCO_GL`` must be chosen before MuJoCo is
        first imported (``egl`` is the default set here).
    """
    import os

    os.environ.setdefault("MUJOCO_GL", "egl")
    import mujoco

    try:
        ctx = mujoco.GLContext(16, 16)
        ctx.make_current()
        ctx.free()
    except Exception as exc:  # no EGL/OSMesa platform here: a fact about the machine, not a bug
        return False, f"{type(exc).__name__}: {exc}"
    return True, ""


def render_frames(model, qpos, control_period, times=(0.0, 0.15, 1.0, 2.0, 3.0), width=480, height=320):
    """Render the recorded poses nearest to ``times``.

    Parameters
    ----------
    model : mujoco.MjModel
        The model the poses belong to.
    qpos : ndarray, shape (n, nq)
        ``qpos`` at the end of each control period (``QuadrupedResult.qpos``).
    control_period : float
        Time between two rows of ``qpos`` (s), > 0.
    times : sequence of float
        Requested times (s); times outside the recording are skipped.
    width, height : int
        Image size in pixels.

    Returns
    -------
    list of (float, ndarray)
        ``(t, rgb image of shape (height, width, 3))`` per requested time inside the run.

    Raises
    ------
    RuntimeError
        If no OpenGL context can be created (check :func:`gl_available` first to skip cleanly).
    """
    import mujoco

    from .model import leg_index

    if qpos is None or len(qpos) == 0:
        return []
    data = mujoco.MjData(model)
    trunk = leg_index(model).trunk_body
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as exc:  # no GL platform: report it as one clear error
        raise RuntimeError(f"off-screen rendering unavailable ({type(exc).__name__}: {exc})") from None
    frames = []
    cam = mujoco.MjvCamera()
    cam.distance, cam.elevation, cam.azimuth = 1.6, -15.0, 90.0
    for t in times:
        k = max(int(round(t / control_period)) - 1, 0)
        if not 0 <= k < len(qpos):
            continue
        data.qpos[:] = qpos[k]
        mujoco.mj_forward(model, data)
        cam.lookat[:] = data.xpos[trunk]  # follow the trunk
        renderer.update_scene(data, camera=cam)
        frames.append((float((k + 1) * control_period), np.array(renderer.render())))
    renderer.close()
    return frames


def render_result_frames(result, times=(0.0, 0.15, 1.0, 2.0, 3.0), width=480, height=320):
    """Render a :class:`~foanalysis.paper.quadruped.run.QuadrupedResult` with the model it ran on.

    Parameters
    ----------
    result : QuadrupedResult
        A recorded run (its ``qpos`` and ``settings``).
    times : sequence of float
        Requested times (s).
    width, height : int
        Image size in pixels.

    Returns
    -------
    list of (float, ndarray)
        See :func:`render_frames`.

    Raises
    ------
    RuntimeError
        If no OpenGL context can be created.
    """
    import os

    os.environ.setdefault("MUJOCO_GL", "egl")
    from .model import load_model

    model = load_model(solref=result.settings["solref"], solimp=result.settings["solimp"],
                       timestep=result.settings["timestep"], kind=result.settings.get("model_kind", "planar"))
    return render_frames(model, result.qpos, result.settings["dt"], times, width, height)


def render_quadruped_frames(result, times=(0.0, 0.15, 1.0, 2.0, 3.0), width=480, height=320):
    """Deprecated: use :func:`foanalysis.paper.quadruped.render.render_result_frames`.

    Its old place, ``foanalysis.plotting.quadruped.render_quadruped_frames``, still answers
    (:data:`foanalysis.deprecation.MOVED_NAMES`): rendering needs the MuJoCo model, which the
    plotting layer does not load.  Emits a DeprecationWarning.

    Parameters
    ----------
    result : QuadrupedResult
        A recorded run.
    times : sequence of float
        Requested times (s).
    width, height : int
        Image size in pixels.

    Returns
    -------
    list of (float, ndarray)
    """
    import warnings

    warnings.warn("foanalysis.plotting.quadruped.render_quadruped_frames is deprecated; use "
                  "foanalysis.paper.quadruped.render.render_result_frames", DeprecationWarning, stacklevel=2)
    return render_result_frames(result, times, width, height)
