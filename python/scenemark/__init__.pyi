# Type stubs of the scenemark package (the native module _scenemark and to_open3d).
import datetime
import os
from typing import Any, Callable, Iterable, Optional, Sequence, Tuple, TypedDict

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = str | os.PathLike[str]
Progress = Callable[[str, int, int], object]  # progress(stage, done, total)
Stroke = Optional[Sequence[int]]

class Error(Exception):
    """str(e) is the message the CLI prints after 'scenemark: error: '."""
    exit_code: int  # the CLI's exit code for it (spec/cli.md)
    kind: str       # the error kind as the project names it: "not found", "i/o error", "corrupt data", …
    message: str
    context: str

class UsageError(Error): ...          # exit code 2
class IoError(Error): ...             # exit code 3
class InvalidInputError(Error): ...   # exit code 4
class ConflictError(Error): ...       # exit code 5
class DataWarning(UserWarning): ...

class Intrinsics:
    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int
    @property
    def matrix(self) -> npt.NDArray[np.float64]: ...  # 3×3 K

class Region:
    index: int                     # position in Document.regions: the value Document.region holds
    id: int
    hex: str                       # as `scenemark regions` prints it
    supervertices: int
    vertices: int
    label: Optional[str]
    label_index: Optional[int]     # position in Document.labels
    note: str
    bounds: Optional[Tuple[Tuple[float, float, float], Tuple[float, float, float]]]

class Label:
    index: int                     # position in Document.labels: the value Document.label holds
    id: int
    hex: str
    name: str
    nyu40: Optional[int]
    scannet: Optional[int]
    color: Tuple[int, int, int]

class Frame:
    index: int
    id: int
    intrinsics: Intrinsics
    pose: npt.NDArray[np.float64]  # 4×4 camera-to-world
    color_image: str               # as stored, relative to the document's folder
    depth_image: str
    color_path: Optional[str]
    depth_path: Optional[str]
    timestamp: float
    has_mask: bool

class Change:
    index: int
    id: str
    parent: str
    author: str
    time_ms: int
    time: datetime.datetime        # UTC
    title: str
    gesture: str
    undoes: int
    ops: dict[str, int]            # op name → count

class Outcome:
    said: str                      # the line the CLI prints for the same command
    change: Optional[Change]       # None: the document was already so

class Document:
    path: str
    closed: bool
    vertex_count: int
    face_count: int
    supervertex_count: int
    is_segmented: bool
    positions: npt.NDArray[np.float32]            # V×3, a read-only view
    faces: npt.NDArray[np.uint32]                 # F×3
    colors: Optional[npt.NDArray[np.uint8]]       # V×3
    normals: Optional[npt.NDArray[np.float32]]    # V×3
    supervertex: Optional[npt.NDArray[np.uint32]] # V
    region: npt.NDArray[np.int32]                 # V, positions in regions (−1 none)
    label: npt.NDArray[np.int32]                  # V, positions in labels (−1 none)
    regions: list[Region]
    labels: list[Label]
    frames: list[Frame]
    history: list[Change]
    metadata: dict[str, str]
    content_hash: str
    can_undo: bool
    can_redo: bool
    def mask(self, frame: int) -> Optional[npt.NDArray[np.int32]]: ...  # H×W, positions in regions (−1 void)
    def vertex_colors(self, color_by: str = "rgb") -> npt.NDArray[np.uint8]: ...
    def to_open3d(self, color_by: str = "rgb") -> Any: ...
    def close(self) -> None: ...
    def __enter__(self) -> "Document": ...
    def __exit__(self, *args: object) -> None: ...

class EditSession(Document):
    author: str
    def __enter__(self) -> "EditSession": ...
    def merge(self, regions: Optional[Sequence[int]] = None, *, vertices: Stroke = None,
              points: Optional[Sequence[Tuple[float, float, float]]] = None,
              screen: Optional[Sequence[Tuple[float, float]]] = None, view: str = "iso",
              size: Tuple[int, int] = (1280, 960)) -> Outcome: ...
    def extract(self, supervertices: Optional[Sequence[int]] = None, *, vertices: Stroke = None,
                points: Optional[Sequence[Tuple[float, float, float]]] = None,
                screen: Optional[Sequence[Tuple[float, float]]] = None, view: str = "iso",
                size: Tuple[int, int] = (1280, 960)) -> Outcome: ...
    def split(self, supervertices: Optional[Tuple[int, int]] = None, *, vertices: Stroke = None,
              points: Optional[Sequence[Tuple[float, float, float]]] = None,
              screen: Optional[Sequence[Tuple[float, float]]] = None, view: str = "iso",
              size: Tuple[int, int] = (1280, 960), gamma: float = 0.05) -> Outcome: ...
    def label(self, label: Optional[str] = None, regions: Optional[Sequence[int]] = None, *,
              note: Optional[str] = None, clear: bool = False, vertices: Stroke = None,
              points: Optional[Sequence[Tuple[float, float, float]]] = None,
              screen: Optional[Sequence[Tuple[float, float]]] = None, view: str = "iso",
              size: Tuple[int, int] = (1280, 960)) -> Outcome: ...
    def create_label(self, name: str, *, color: Optional[Tuple[int, int, int]] = None,
                     nyu40: Optional[int] = None, scannet: Optional[int] = None) -> Outcome: ...
    def undo(self) -> Outcome: ...
    def redo(self) -> Outcome: ...
    def apply_oplog(self, path: PathLike) -> int: ...
    def save(self) -> None: ...

class ImportResult(TypedDict):
    title: str
    summary: str
    warnings: list[str]

def open(path: PathLike) -> Document: ...
def edit(path: PathLike, *, author: Optional[str] = None) -> EditSession: ...
def import_mesh(mesh: PathLike, *, output: PathLike, force: bool = False, author: Optional[str] = None,
                progress: Optional[Progress] = None) -> ImportResult: ...
def import_scannet(folder: PathLike, *, output: PathLike, tsv: Optional[PathLike] = None, force: bool = False,
                   allow_unknown_labels: bool = False, strict: bool = False, author: Optional[str] = None,
                   progress: Optional[Progress] = None) -> ImportResult: ...
def segment(document: PathLike, *, mode: str = "scan", k: Optional[float] = None, min_size: Optional[int] = None,
            smoothing: Optional[float] = None, gamma: Optional[float] = None, no_regions: bool = False,
            author: Optional[str] = None, progress: Optional[Progress] = None) -> dict[str, Any]: ...
def export_scannet(document: PathLike, *, output: PathLike, tsv: Optional[PathLike] = None,
                   scene: Optional[str] = None, labels_ply_ids: Optional[str] = None, force: bool = False,
                   progress: Optional[Progress] = None) -> dict[str, Any]: ...
def project(document: PathLike, *, frames: Optional[Iterable[int]] = None, align: bool = False,
            depth_test: bool = False, filter: bool = False, no_local_shape: bool = False,
            no_continuity: bool = False, no_smoothness: bool = False, no_edge_gate: bool = False,
            kappa1: Optional[float] = None, kappa2: Optional[float] = None, candidates: Optional[int] = None,
            delta: Optional[float] = None, contour_step: Optional[int] = None, author: Optional[str] = None,
            progress: Optional[Progress] = None) -> dict[str, Any]: ...
def evaluate_oce(document: PathLike, *, truth: PathLike, level: str = "region", area: bool = False,
                 boundary_tolerance: int = 0) -> dict[str, Any]: ...
def to_open3d(document: Document, color_by: str = "rgb") -> Any: ...
