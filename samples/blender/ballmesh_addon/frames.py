# SPDX-License-Identifier: GPL-3.0-or-later
"""glTF's frame (Y up), which ballmesh files and the library use, and Blender's (Z up): the
same turn Blender's own glTF importer makes, (x, y, z) -> (x, -z, y). Done by moving and
negating coordinates, never by multiplying, so that a round trip gives the same doubles."""

import numpy as np

# Blender = TO_BLENDER @ glTF, for transforms.
TO_BLENDER = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def points_to_blender(xyz):
    xyz = np.asarray(xyz, dtype=np.float64)
    return np.stack([xyz[..., 0], -xyz[..., 2], xyz[..., 1]], axis=-1)


def points_to_gltf(xyz):
    xyz = np.asarray(xyz, dtype=np.float64)
    return np.stack([xyz[..., 0], xyz[..., 2], -xyz[..., 1]], axis=-1)


def matrix_to_blender(m):
    """A 4 x 4 transform of glTF's frame as the same transform in Blender's."""
    turn = np.eye(4)
    turn[:3, :3] = TO_BLENDER
    return turn @ np.asarray(m, dtype=np.float64) @ turn.T


def balls_to_blender(xyzr):
    xyzr = np.asarray(xyzr, dtype=np.float64).reshape(-1, 4)
    return np.column_stack([points_to_blender(xyzr[:, :3]), xyzr[:, 3]])


def balls_to_gltf(xyzr):
    xyzr = np.asarray(xyzr, dtype=np.float64).reshape(-1, 4)
    return np.column_stack([points_to_gltf(xyzr[:, :3]), xyzr[:, 3]])
