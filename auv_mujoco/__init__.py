"""MuJoCo-based validation testbed for underwater-vehicle controllers.

Importing the package imports no MuJoCo: the analytic model, the controllers and the
runner work without it; the MuJoCo plants are imported on demand.
"""

__version__ = "0.1.0"
