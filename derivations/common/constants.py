"""The physical constants the package uses, each written once.

STANDARD_GRAVITY  g0 = 9.80665 m/s², exact by definition (the unit of µg)
MICRO_G           m/s² per µg (1e-6 g0)
EARTH_RATE        the Earth's rotation rate [rad/s] (WGS 84, as pyins)
"""
STANDARD_GRAVITY = 9.80665
#: written out, not ``1e-6 * STANDARD_GRAVITY`` (9.806650000000001e-06 in floating point)
MICRO_G = 9.80665e-6
EARTH_RATE = 7.292115e-5
