# SPDX-License-Identifier: GPL-3.0-or-later
"""ballmesh: the boundary of a union of balls as a closed triangle mesh, exact to a tolerance.

    import ballmesh
    balls = ballmesh.import_balls("hero.sph")            # float64 (n, 4): x, y, z, r
    mesh = ballmesh.build_mesh(balls, relative_tolerance=1e-3)
    report = ballmesh.validate(balls, mesh)               # Embree ray queries
    ballmesh.write_gltf("hero.glb", mesh, balls, encoding="draco")

Every function is the C++ library's own (the same meshes, bit for bit); errors raise
ballmesh.Error subclasses carrying the library's status code and message. Builds and
validation release the GIL and stop on Ctrl-C (KeyboardInterrupt).
"""

import sys as _sys

try:
    from . import _ballmesh
except ImportError as _error:  # say which Python the module was built for
    raise ImportError(
        "ballmesh: the compiled module could not be loaded into Python %d.%d (%s): %s. It is built "
        "for the Python it was compiled against (Debian's python3, which Blender 3.4 runs too); "
        "rebuild it for this one." % (_sys.version_info[0], _sys.version_info[1], _sys.executable, _error)
    ) from _error

from ._ballmesh import (  # noqa: E402
    Mesh, build_mesh, from_surface, import_balls, import_rig, polar_balls, union_topology, validate, write_gltf)
from .errors import (  # noqa: E402
    CancelledError, DegenerateInputError, Error, InternalError, InvalidArgumentError, IoError,
    MeshCheckFailedError, OutOfMemoryError, ParseError, UnsupportedError)

__version__ = _ballmesh.__version__

__all__ = [
    "Mesh", "build_mesh", "validate", "import_balls", "import_rig", "write_gltf", "union_topology", "polar_balls",
    "from_surface", "Error", "InvalidArgumentError", "ParseError", "UnsupportedError",
    "DegenerateInputError", "OutOfMemoryError", "IoError", "CancelledError", "InternalError",
    "MeshCheckFailedError",
]
