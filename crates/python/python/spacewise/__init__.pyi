"""Type stubs of spacewise (the native module spacewise._spacewise)."""

from os import PathLike
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__version__: str

__all__ = [
    "CLASS_CODES",
    "Cloud",
    "ConfigError",
    "EditError",
    "InputError",
    "Model",
    "ModelError",
    "Opening",
    "ReadError",
    "ReconstructError",
    "Slab",
    "Space",
    "SpacewiseError",
    "Storey",
    "Synthetic",
    "Wall",
    "WriteError",
    "__version__",
    "config",
    "evaluate",
    "read",
    "read_adjacency",
    "reconstruct",
    "synth",
]

_Label = Union[int, str]
"""A space label as the input gives it: a number (9) or a name ("Room 1")."""
_StrPath = Union[str, "PathLike[str]"]
_ClassSpec = Union[str, Mapping[str, Union[int, Sequence[int]]]]
"""A class map as the binary's --classes: "wall=3,floor=1,ceiling=0,clutter=2", or a dict of
class names (ceiling, floor, wall, clutter, door, window, beam, column, other) to codes."""
_ConfigSpec = Mapping[str, Union[bool, int, float, str, Mapping[str, Union[bool, int, float, str]]]]
"""Parameters over the preset: {"placement": {"d1": 0.3}} or {"placement.d1": 0.3}."""
_Point2 = Tuple[float, float]

CLASS_CODES: dict[str, int]
"""The class codes of Cloud.classes and of reconstruct's default: ceiling 0, floor 1,
clutter 2, wall 3 (the thesis's Table 3.1), door 4, window 5, beam 6, column 7, other 255."""

class SpacewiseError(Exception):
    """Every error of spacewise: the library's message, naming the file where there is one."""

class ReadError(SpacewiseError):
    """A cloud, adjacency or model file could not be read (the message names the file and line)."""

class InputError(SpacewiseError):
    """Arrays or arguments that cannot be used: wrong shape, length or type, unknown names."""

class ConfigError(SpacewiseError):
    """A configuration key or value the pipeline does not accept."""

class ReconstructError(SpacewiseError):
    """No model could be made from the points (no wall points, no labelled spaces, ...)."""

class ModelError(SpacewiseError):
    """A model.json that is not a spacewise model, or holds what no building has."""

class EditError(SpacewiseError):
    """An edit that cannot be made (not an operation, an unknown wall, or one that would break
    an invariant of the model): the message names the operation."""

class WriteError(SpacewiseError):
    """An output file could not be written."""

@final
class Cloud:
    """A point cloud read from a file or several (or made by synth, or of arrays). xyz,
    classes, spaces and scans are read-only views of the cloud's own memory (their base is
    the cloud)."""

    def __new__(
        cls,
        xyz: npt.ArrayLike,
        classes: Optional[npt.ArrayLike] = None,
        spaces: Optional[npt.ArrayLike] = None,
        *,
        labels: Optional[Sequence[_Label]] = None,
        class_map: Optional[_ClassSpec] = None,
    ) -> Cloud:
        """A cloud of arrays, as reconstruct takes them (the points copied once into the
        cloud's own memory): to reconstruct from, or to draw with Model.plan_svg."""

    @property
    def xyz(self) -> npt.NDArray[np.float64]:
        """Coordinates, shape (n, 3): a read-only view in Fortran order (each column
        contiguous), which reconstruct reads in place. The first access of a read cloud lays
        its columns into one buffer (y and z copied after x); later ones cost nothing."""
    @property
    def classes(self) -> npt.NDArray[np.uint8]:
        """The class of each point in CLASS_CODES: a read-only view of codes the cloud makes
        at the first access (one byte a point), which reconstruct reads as the cloud's own
        classes."""
    @property
    def spaces(self) -> npt.NDArray[np.int32]:
        """The space of each point: an index into labels, -1 for none (a read-only view,
        read in place by reconstruct with labels=cloud.labels)."""
    @property
    def labels(self) -> list[_Label]:
        """The space labels that spaces indexes."""
    @property
    def warnings(self) -> list[str]:
        """What the reader skipped or mended, naming the file."""
    @property
    def unknown_codes(self) -> list[Tuple[str, int]]:
        """Class codes the class map did not know, with their point counts."""
    @property
    def path(self) -> Optional[str]:
        """The file it was read from (the folder for a folder of scans; None for a list of
        several files)."""
    @property
    def files(self) -> list[str]:
        """The files read, in the order their points are."""
    @property
    def scans(self) -> Optional[npt.NDArray[np.uint32]]:
        """The file of each point (an index into files) for a cloud of several files, else
        None: one station per file seeds the rooms of an unlabelled one."""
    def __len__(self) -> int: ...

@final
class Space:
    """A space (room)."""

    id: str
    source_label: _Label
    polygon: list[_Point2]
    """Counter-clockwise outline (m)."""
    floor_elevation: float
    height: float
    area: float
    reliability: float
    storey: Optional[str]

@final
class Wall:
    """A wall: its axis (joined to its neighbours'), thickness and height."""

    id: str
    axis: Tuple[_Point2, _Point2]
    thickness: float
    height: float
    base_elevation: float
    kind: Literal["interior", "exterior"]
    spaces: list[str]
    length: float
    thickness_source: Optional[Literal["measured", "assumed"]]
    height_source: Optional[Literal["measured", "assumed"]]
    storey: Optional[str]

@final
class Opening:
    """A door or window, placed by its centre's offset along its wall's axis."""

    id: str
    wall: str
    kind: Literal["door", "window"]
    offset: float
    width: float
    height: float
    sill: float
    spaces: list[str]
    storey: Optional[str]

@final
class Storey:
    index: int
    name: str
    elevation: float
    height: float

@final
class Slab:
    id: str
    kind: Literal["floor", "roof"]
    storey: str
    polygon: list[_Point2]
    top: float
    thickness: float
    thickness_source: Literal["measured", "assumed"]

@final
class Model:
    """A parametric building model, as model.json (schema spacewise.model/1) has it."""

    @property
    def spaces(self) -> list[Space]: ...
    @property
    def walls(self) -> list[Wall]: ...
    @property
    def openings(self) -> list[Opening]: ...
    @property
    def storeys(self) -> list[Storey]: ...
    @property
    def slabs(self) -> list[Slab]: ...
    @property
    def adjacency(self) -> list[Tuple[_Label, _Label]]: ...
    @property
    def connectivity(self) -> list[Tuple[str, list[str], bool]]:
        """(door id, space ids, exterior) per door."""
    @property
    def warnings(self) -> list[str]:
        """The pipeline's warnings and the sanitizer's repairs."""
    @property
    def notes(self) -> list[str]:
        """What the edit that made this model did besides what it was asked, and what
        regularising it changed (empty for a model not made by an edit)."""
    def to_json(self) -> str:
        """model.json, byte for byte what the binary writes."""
    @staticmethod
    def from_json(text: str) -> Model:
        """Raises ModelError naming the value it refuses."""
    @staticmethod
    def read(path: _StrPath) -> Model:
        """Reads a model.json file; raises ReadError or ModelError naming it."""
    def ifc(self, file_name: str = "model.ifc", crs: str = "EPSG:25832") -> str:
        """The IFC4 (STEP) text."""
    def write_ifc(self, path: _StrPath, crs: str = "EPSG:25832") -> None:
        """Writes IFC4 (as spacewise export --ifc)."""
    def glb(self) -> bytes:
        """The binary glTF bytes."""
    def write_glb(self, path: _StrPath) -> None:
        """Writes binary glTF (as spacewise export --glb)."""
    def plan_svg(self, points: Optional[Cloud] = None, max_points: int = 40000) -> str:
        """The SVG floor plan, over at most max_points of points."""
    def edit(
        self,
        ops: Union[str, Sequence[str]],
        *,
        regularise: bool = False,
        preset: Literal["default", "thesis"] = "default",
        config: Optional[_ConfigSpec] = None,
    ) -> Model:
        """A new model with the operations applied in order, as spacewise edit does:
        "move W3:0.30", "thickness W3:0.2", "height W3:2.9", "remove W3", "split W3:1.5",
        "align W3:W5" (a list, or lines as an --ops file). Raises EditError naming the
        operation that cannot be done; the model is not changed."""
    def move_wall(self, wall: str, by: float) -> Model:
        """The wall's axis moved by `by` m along its left normal; its rooms follow."""
    def set_wall_thickness(self, wall: str, thickness: float) -> Model:
        """The wall made `thickness` m thick, its axis kept."""
    def set_wall_height(self, wall: str, height: float) -> Model:
        """The wall made `height` m high."""
    def remove_wall(self, wall: str) -> Model:
        """The interior wall removed, the rooms either side of it made one."""
    def split_wall(self, wall: str, at: float) -> Model:
        """The wall split at `at` m from axis[0]; the second piece gets a new id."""
    def align_wall(self, wall: str, onto: str) -> Model:
        """The wall put onto the axis line of `onto` (parallel within 10 degrees)."""
    def regularise(
        self,
        *,
        preset: Literal["default", "thesis"] = "default",
        config: Optional[_ConfigSpec] = None,
    ) -> Model:
        """Wall types, square corners, collinear pieces joined (spacewise edit --regularise);
        notes lists each change."""
    def __eq__(self, value: object, /) -> bool: ...

@final
class Synthetic:
    """A simulated scan and the building it was made of."""

    cloud: Cloud
    reference: Model
    adjacency: list[Tuple[_Label, _Label]]
    stations: npt.NDArray[np.float64]
    truth: npt.NDArray[np.uint8]

def read(
    path: Union[_StrPath, Sequence[_StrPath]],
    *,
    role: Literal["points", "combined", "semantic", "spaces"] = "points",
    classes: Optional[_ClassSpec] = None,
    columns: Optional[str] = None,
    class_field: Optional[str] = None,
    space_field: Optional[str] = None,
    max_points: Optional[int] = 25000000,
    space_from_scan: bool = False,
) -> Cloud:
    """Reads a cloud file (text, PLY, LAS/LAZ, PCD, E57, an S3DIS area folder), or several: a
    list of files or a folder of them (its cloud files in name order), one scan per file, as
    spacewise reconstruct --cloud does. Raises ReadError naming the file (or the folder that
    holds no cloud file)."""

def read_adjacency(path: _StrPath) -> list[Tuple[_Label, _Label]]:
    """Reads an adjacency file (CSV matrix or JSON pairs) as label pairs."""

def reconstruct(
    xyz: Union[npt.ArrayLike, Cloud],
    classes: Optional[npt.ArrayLike] = None,
    spaces: Optional[npt.ArrayLike] = None,
    adjacency: Union[Sequence[Tuple[_Label, _Label]], npt.ArrayLike, None] = None,
    preset: Literal["default", "thesis"] = "default",
    config: Optional[_ConfigSpec] = None,
    *,
    labels: Optional[Sequence[_Label]] = None,
    class_map: Optional[_ClassSpec] = None,
    space_cloud: Optional[Cloud] = None,
    stations: Optional[npt.ArrayLike] = None,
) -> Model:
    """Reconstructs the model of a storey or building from its points (GIL released).

    xyz (n, 3) float64 with contiguous columns (Fortran order, as Cloud.xyz) is read in place,
    not copied (C order: copied once); classes (in CLASS_CODES, or class_map) go through a
    table, one byte a point, except a Cloud.classes (read as that cloud's classes); spaces n integers, negative for no space (labels themselves, or
    indices into labels: int32 indices with labels, as Cloud.spaces, are read in place);
    adjacency label pairs or a square matrix. A Cloud is not copied. The arrays must not be
    written by another thread during the call. Without classes the cloud is segmented first
    (a copy)."""

def config(preset: Literal["default", "thesis"] = "default", config: Optional[_ConfigSpec] = None) -> str:
    """The configuration as TOML (spacewise config)."""

def synth(
    seed: int = 1,
    difficulty: Literal["easy", "medium", "hard"] = "medium",
    *,
    points: Optional[int] = None,
    layout: Optional[Literal["auto", "offices", "split", "angled"]] = None,
    rooms: Optional[int] = None,
    rotation: Optional[float] = None,
    offset: Optional[Tuple[float, float, float]] = None,
    labels_on: Optional[Literal["floor", "ceiling", "both"]] = None,
    noise: Optional[float] = None,
    pilasters: Optional[float] = None,
    features: Optional[Sequence[Literal["tall_windows", "bands", "open_doors", "columns", "off_plane", "all"]]] = None,
    storeys: int = 1,
    raw: bool = False,
) -> Synthetic:
    """A simulated scan of a generated building (spacewise synth); pilasters is the share
    (0 to 1) of neighbouring window pairs with a pier between them (--pilasters SHARE);
    features the real rooms' features to add (--tall-windows, ..., "all" as --real-features)."""

def evaluate(reference: Model, model: Model, *, raw: bool = False) -> dict[str, Any]:
    """Scores model against reference (spacewise eval --json) as a dict."""
