"""Simulation: flights and the full nonlinear strapdown integrator (pyins).

trajectories  flight profiles (straight flight, coordinated turns with roll-in and
              roll-out, speed changes) sampled for pyins; frames and units stated
strapdown     an ideal IMU from a trajectory, errors injected per axis, pyins'
              strapdown integration, the horizontal error against a reference run
mechanisation a small readable strapdown navigator (quaternion attitude, velocity,
              position, coning and sculling) flying the same IMU, checked against pyins
pyins_jit     pyins' strapdown loop (one Numba function) compiled once per machine,
              not once per process: the same code with Numba's cache on

Knows nothing of requirements: every function takes its magnitudes and flight
parameters as arguments. May import: :mod:`derivations.common`, NumPy, SciPy, pandas,
pyins and Numba.
"""
