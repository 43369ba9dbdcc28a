# SPDX-License-Identifier: GPL-3.0-or-later
"""Loads the ballmesh Python module the add-on carries (lib/ballmesh), and says clearly why
when it cannot: it is compiled for one Python (Debian's 3.11, which Blender 3.4 runs)."""

import importlib.machinery
import os
import sys

LIB = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lib")

_module = None
_problem = None


def _describe_failure(error):
    package = os.path.join(LIB, "ballmesh")
    built = sorted(f for f in os.listdir(package) if f.startswith("_ballmesh") and f.endswith((".so", ".pyd"))) \
        if os.path.isdir(package) else []
    wanted = importlib.machinery.EXTENSION_SUFFIXES[0]
    if not built:
        return "the add-on has no compiled ballmesh module in %s: install the zip the build makes" % package
    return ("the ballmesh module in %s was compiled as %s, but this Blender runs Python %d.%d, which loads "
            "_ballmesh%s: build the add-on for this Python (cmake -DPython3_EXECUTABLE=...), or use a Blender "
            "that runs Python 3.11 (Debian's 3.4 does). (%s)"
            % (package, ", ".join(built), sys.version_info[0], sys.version_info[1], wanted, error))


def load():
    """The ballmesh module, or None (problem() says why)."""
    global _module, _problem
    if _module is None and _problem is None:
        if LIB not in sys.path:
            sys.path.insert(0, LIB)
        try:
            import ballmesh
            _module = ballmesh
        except ImportError as error:
            _problem = _describe_failure(error)
    return _module


def problem():
    load()
    return _problem


def require():
    """The module; raises RuntimeError with the reason when it does not load."""
    module = load()
    if module is None:
        raise RuntimeError(_problem)
    return module
