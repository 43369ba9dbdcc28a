# SPDX-License-Identifier: GPL-3.0-or-later
# Type hints of the compiled module (python/src/*.cpp): units and defaults as the C++ headers.
import os
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
PathLike = Union[str, "os.PathLike[str]"]
# (stage, fraction in [0, 1]) -> False cancels; None or True goes on.
Progress = Optional[Callable[[str, float], Optional[bool]]]

class Mesh:
    """A triangle mesh: what build_mesh returns, or Mesh(vertices, triangles) copied from arrays."""
    def __init__(self, vertices: ArrayLike, triangles: ArrayLike) -> None: ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...        # (m, 3), read-only, the balls' units
    @property
    def triangles(self) -> npt.NDArray[np.uint32]: ...        # (k, 3), counter-clockwise from outside
    @property
    def vertex_balls(self) -> npt.NDArray[np.uint32]: ...     # (m, 3), 0xFFFFFFFF when absent
    @property
    def triangle_ball(self) -> npt.NDArray[np.uint32]: ...    # (k,)
    @property
    def stats(self) -> Optional[Dict[str, Any]]: ...          # BuildStats; None when made from arrays
    @property
    def vertex_count(self) -> int: ...
    @property
    def triangle_count(self) -> int: ...

def build_mesh(
    balls: Optional[ArrayLike] = None, *, centers: Optional[ArrayLike] = None, radii: Optional[ArrayLike] = None,
    tolerance: float = 0.0,                 # absolute, the balls' units; 0: relative_tolerance
    relative_tolerance: float = 1e-3,       # of the union's bounding-box diagonal
    mode: Literal["tolerance", "paper"] = "tolerance",
    max_triangles: int = 50_000_000,
    tiles: int = 0,                         # 0: untiled (the same mesh either way)
    threads: int = 0,                       # 0: all cores; 1: the calling thread
    progress: Progress = None,
) -> Mesh: ...

def union_topology(
    balls: Optional[ArrayLike] = None, *, centers: Optional[ArrayLike] = None, radii: Optional[ArrayLike] = None,
    threads: int = 0,
) -> Dict[str, int]: ...                    # components, tunnels, voids, hidden_balls

@overload
def validate(balls: Optional[ArrayLike], mesh: Mesh, triangles: None = None, *, centers: Optional[ArrayLike] = None,
             radii: Optional[ArrayLike] = None, max_error: float = 0.0, rays: int = 20000, parity_lines: int = 2000,
             inside_points: int = 20000, surface_samples: int = 20000, probes_per_ball: int = 32,
             volume_samples: int = 200000, seed: int = 1, per_triangle: bool = False, threads: int = 0,
             progress: Progress = None) -> Dict[str, Any]: ...
@overload
def validate(balls: Optional[ArrayLike], mesh: ArrayLike, triangles: ArrayLike, *, centers: Optional[ArrayLike] = None,
             radii: Optional[ArrayLike] = None, max_error: float = 0.0, rays: int = 20000, parity_lines: int = 2000,
             inside_points: int = 20000, surface_samples: int = 20000, probes_per_ball: int = 32,
             volume_samples: int = 200000, seed: int = 1, per_triangle: bool = False, threads: int = 0,
             progress: Progress = None) -> Dict[str, Any]: ...

@overload
def import_balls(path: PathLike, *, format: str = "auto", level: int = -1, inner_nodes: bool = False,
                 drop_hydrogens: bool = False, drop_waters: bool = True, first_model_only: bool = True,
                 first_altloc_only: bool = True, spacing: float = 0.0, max_balls: int = 10_000_000,
                 max_bytes: int = 2**31, max_line_bytes: int = 2**20,
                 report: Literal[False] = False) -> npt.NDArray[np.float64]: ...
@overload
def import_balls(path: PathLike, *, format: str = "auto", level: int = -1, inner_nodes: bool = False,
                 drop_hydrogens: bool = False, drop_waters: bool = True, first_model_only: bool = True,
                 first_altloc_only: bool = True, spacing: float = 0.0, max_balls: int = 10_000_000,
                 max_bytes: int = 2**31, max_line_bytes: int = 2**20,
                 report: Literal[True] = ...) -> Tuple[npt.NDArray[np.float64], Dict[str, Any]]: ...

def write_gltf(
    path: PathLike, mesh: Mesh, balls: ArrayLike, *,
    normals: Literal["exact", "smooth", "none"] = "exact",
    encoding: Literal["float", "quantized", "draco", "meshopt"] = "float",
    binary: Optional[bool] = None,          # None: from the extension (.glb / .gltf)
    ball_attribute: bool = False, optimize_order: bool = True,
    colliders: Literal["none", "balls", "mesh"] = "none",
    max_position_error: float = 0.0,        # the balls' units; 0: a tenth of the build's tolerance
    draco_position_bits: int = 0, draco_normal_bits: int = 10, draco_speed: int = 5,
    origin: Optional[Sequence[float]] = None, measured_error: Optional[float] = None,
) -> Dict[str, Any]: ...

def polar_balls(path: Optional[PathLike] = None, *, positions: Optional[ArrayLike] = None,
                triangles: Optional[ArrayLike] = None, normals: Optional[ArrayLike] = None, samples: int = 4000,
                seed: int = 1, inside: Literal["auto", "mesh", "normals", "powercrust"] = "auto",
                min_radius: float = 0.0, report: bool = False) -> Any: ...

def from_surface(path: Optional[PathLike] = None, *, positions: Optional[ArrayLike] = None,
                 triangles: Optional[ArrayLike] = None, normals: Optional[ArrayLike] = None,
                 surface_tolerance: float = 5e-3, surface_tolerance_abs: float = 0.0, adaptive: bool = True,
                 samples: int = 1000, max_samples: int = 200_000, check_points: int = 20_000,
                 simplify: float = 0.0, max_balls: int = 0, expect_genus: int = -1, seed: int = 1,
                 inside: Literal["auto", "mesh", "normals", "powercrust"] = "auto", threads: int = 0,
                 progress: Progress = None, report: bool = False) -> Any: ...

# rig: "joints" [names], "parents" int32 (j,), "rest" and "posed" float64 (j, 4, 4) world
# matrices (row-major, the file's frame), "ball_joints" uint32 (n,), "animations" [(name, start, end)].
def import_rig(path: PathLike, *, animation: int = -1,
               time: float = 0.0) -> Tuple[npt.NDArray[np.float64], Dict[str, Any]]: ...
