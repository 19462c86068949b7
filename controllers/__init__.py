"""Control laws, importing no MuJoCo and no plant.

A controller sees the 4-DOF state
``eta = [x, y, z, psi]``, ``nu = [u, v, w, r]``, the reference and its derivative, and returns
``tau = [X, Y]`` (body-frame surge/sway force, N). Its nominal model comes in as an object with
the paper's ``f1, g1, f2, g2`` (see :mod:`controllers.protocols`).
"""
