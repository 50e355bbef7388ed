"""Type stubs of the native module aag._aag (the Rust bindings).

Symbols follow the paper: G sites, Q the geodesic frequency (10Q²+2 sites),
Θmin/Θp (Ω_min/Ω_p on the sphere), N_min, T1…T4, the ASSOC_TABLE, S, E, η,
O.D.B., Correctness, Err. redn., error Types I–V.
"""

import os
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, "os.PathLike[str]"]
_Progress = Optional[Callable[[int, int], Any]]

class RawAspectData:
    """Raw aspect data of one object: the class-candidate observed at each
    site (a circle of G turntable steps, or the geodesic sphere of
    frequency Q)."""

    def __init__(
        self,
        object: str,
        labels: npt.ArrayLike,
        features: Sequence[str],
        missing: Optional[npt.ArrayLike] = None,
        truth: Optional[npt.ArrayLike] = None,
        frequency: Optional[int] = None,
        directions: Optional[npt.ArrayLike] = None,
    ) -> None:
        """``labels``: integer ``(sites, features)`` (a masked array marks
        missing views); ``missing``: bool ``(sites,)``, True = missing view;
        ``truth``: true ``(sites, features)``; ``frequency``: Q of the
        geodesic sphere (else the circle of ``sites`` steps);
        ``directions``: unit view direction ``(sites, 3)``."""
    @property
    def object(self) -> str: ...
    @property
    def features(self) -> List[str]: ...
    @property
    def topology(self) -> Dict[str, Any]: ...
    @property
    def frequency(self) -> Optional[int]: ...
    @property
    def labels(self) -> npt.NDArray[np.int64]:
        """Observed feature vectors ``(sites, features)``; missing rows 0."""
    @property
    def missing(self) -> npt.NDArray[np.bool_]: ...
    @property
    def truth(self) -> Optional[npt.NDArray[np.int64]]: ...
    @property
    def directions(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def source(self) -> Any: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str:
        """The labels document, as ``aag extract`` writes it."""
    def save(self, path: _Path) -> None: ...

class Aag:
    """The approximate aspect graph of one object."""

    @property
    def object(self) -> str: ...
    @property
    def features(self) -> List[str]: ...
    @property
    def topology(self) -> Dict[str, Any]: ...
    @property
    def classes(self) -> npt.NDArray[np.int64]:
        """Class-candidates 𝒞 ``(K, features)``, sorted; row = class index."""
    @property
    def labels(self) -> npt.NDArray[np.int64]:
        """Cleaned class index per site ``(sites,)``."""
    @property
    def raw(self) -> npt.NDArray[np.int64]:
        """Raw class index per site, −1 for a missing view."""
    @property
    def label_vectors(self) -> npt.NDArray[np.int64]: ...
    @property
    def raw_vectors(self) -> npt.NDArray[np.int64]: ...
    @property
    def missing(self) -> npt.NDArray[np.bool_]: ...
    @property
    def truth(self) -> Optional[npt.NDArray[np.int64]]: ...
    @property
    def filled(self) -> npt.NDArray[np.int64]: ...
    @property
    def aspects(self) -> npt.NDArray[np.int64]:
        """Rows ``(start, extent, class)``: first site, θ (ω) in sites,
        class index."""
    @property
    def aspect_sites(self) -> List[npt.NDArray[np.int64]]: ...
    @property
    def links(self) -> npt.NDArray[np.float64]:
        """Rows ``(aspect, neighbour, W)``, W the link weight."""
    @property
    def assoc(self) -> npt.NDArray[np.uint64]:
        """ASSOC_TABLE ``counts[observed][actual]`` ``(K, K)``."""
    @property
    def census(self) -> Dict[str, Any]: ...
    @property
    def census_per_site(self) -> Optional[npt.NDArray[np.int8]]:
        """1…5 = Type I…V, 0 = none; None when read from a file."""
    @property
    def stats(self) -> Dict[str, Any]: ...
    @property
    def metrics(self) -> Dict[str, Any]:
        """S(I), S(O), E, η(I), η(O) with terms, O.D.B., census, truth."""
    @property
    def parameters(self) -> Dict[str, Any]: ...
    def raw_aspect_data(self) -> RawAspectData: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str:
        """Byte for byte what ``aag build`` writes to ``<object>.aag.json``."""
    def save(self, path: _Path) -> None: ...

class ModelBaseAags:
    """The AAGs of a model base, its shared ASSOC_TABLE and Table I/II."""

    @property
    def objects(self) -> List[Aag]: ...
    @property
    def names(self) -> List[str]: ...
    @property
    def features(self) -> List[str]: ...
    @property
    def classes(self) -> npt.NDArray[np.int64]: ...
    @property
    def assoc(self) -> npt.NDArray[np.uint64]: ...
    @property
    def assoc_phase2(self) -> npt.NDArray[np.uint64]: ...
    def assoc_probability(self) -> npt.NDArray[np.float64]:
        """P(actual | observed), rows of ``assoc`` normalised."""
    @property
    def metrics(self) -> Dict[str, Any]:
        """Table I's rows: S(I), S(O), E(A), aspects, η, O.D.B.,
        Correctness, Err. redn.; Table II's census."""
    @property
    def census(self) -> List[float]:
        """Table II: % of all sites of Type I … V."""
    def summary(self) -> Dict[str, Any]: ...
    def files(self) -> Dict[str, str]:
        """What ``aag build --no-report`` writes (not summary.md)."""
    def save(self, dir: _Path) -> None: ...
    def __len__(self) -> int: ...
    def __getitem__(self, key: Union[int, str]) -> Aag: ...
    def __iter__(self) -> Iterator[Aag]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...

class RenderedModelBase:
    @property
    def model_base(self) -> str: ...
    @property
    def objects(self) -> List[str]: ...
    @property
    def images(self) -> Dict[str, npt.NDArray[np.uint8]]:
        """Name → ``(steps, H, W, 3)`` RGB views."""
    @property
    def truth(self) -> Dict[str, RawAspectData]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...

class SphereRun:
    @property
    def noise(self) -> float: ...
    @property
    def data(self) -> RawAspectData: ...
    @property
    def aag(self) -> Aag: ...
    @property
    def column(self) -> Dict[str, Any]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...

class SphereResult:
    @property
    def features(self) -> RawAspectData: ...
    @property
    def runs(self) -> List[SphereRun]: ...
    def table(self) -> List[Dict[str, Any]]: ...
    def files(self) -> Dict[str, str]: ...
    def to_dict(self) -> Dict[str, Any]:
        """table3.json as a dict."""
    def to_json(self) -> str: ...

def build(
    objects: Sequence[RawAspectData],
    config: Optional[Dict[str, Any]] = None,
    demerit: Optional[Dict[str, Any]] = None,
) -> ModelBaseAags:
    """The AAGs of a model base (Phases I–III, shared ASSOC_TABLE)."""

def read_labels(path: _Path) -> List[RawAspectData]: ...
def loads_labels(text: str) -> List[RawAspectData]: ...
def read_model_base(paths: Sequence[_Path]) -> List[RawAspectData]: ...
def read_aag(path: _Path) -> Aag: ...
def loads_aag(text: str) -> Aag: ...
def builder_defaults() -> Dict[str, Any]: ...
def sphere_defaults() -> Dict[str, Any]: ...
def demerit_defaults() -> Dict[str, Any]: ...
def object_file_stem(object: str) -> str: ...
def extract_image(
    image: npt.ArrayLike,
    features: str = "hvc",
    *,
    channel_order: str = "rgb",
    config: Optional[Dict[str, Any]] = None,
    backend: str = "rust",
    roi: Optional[Tuple[int, int, int, int]] = None,
    mask: Optional[npt.ArrayLike] = None,
    background: Optional[npt.ArrayLike] = None,
) -> npt.NDArray[np.int64]:
    """⟨h v c r⟩ counts of one uint8 view, grey (H, W) or colour (H, W, 3)."""

def extract_images(
    images: Union[npt.ArrayLike, Sequence[npt.ArrayLike]],
    features: str = "hvc",
    *,
    object: str = "object",
    channel_order: str = "rgb",
    config: Optional[Dict[str, Any]] = None,
    backend: str = "rust",
    roi: Optional[Tuple[int, int, int, int]] = None,
    mask: Optional[npt.ArrayLike] = None,
    background: Optional[npt.ArrayLike] = None,
    truth: Optional[npt.ArrayLike] = None,
    progress: _Progress = None,
) -> RawAspectData: ...
def extract_folder(
    folder: _Path,
    features: str = "hvc",
    *,
    object: Optional[str] = None,
    manifest: Optional[_Path] = None,
    truth: Optional[_Path] = None,
    skip_unreadable: bool = False,
    resize: bool = False,
    config: Optional[Dict[str, Any]] = None,
    backend: str = "rust",
    roi: Optional[Tuple[int, int, int, int]] = None,
    mask: Union[npt.ArrayLike, _Path, None] = None,
    background: Union[npt.ArrayLike, _Path, None] = None,
    channel_order: str = "rgb",
    progress: _Progress = None,
) -> RawAspectData:
    """A folder of turntable images → raw aspect data, as ``aag extract``."""

def read_image(path: _Path) -> npt.NDArray[np.uint8]: ...
def render(
    objects: Union[str, Sequence[str], None] = None,
    *,
    steps: int = 200,
    size: Tuple[int, int] = (320, 240),
    elevation: float = 30.0,
    camera: str = "orthographic",
    fov: Optional[float] = None,
    distance: Optional[float] = None,
    supersample: int = 2,
    noise: Union[str, Dict[str, Any], None] = None,
    seed: int = 0,
    detector: Optional[Dict[str, Any]] = None,
    images: bool = True,
    progress: _Progress = None,
) -> RenderedModelBase: ...
def builtin_objects() -> Dict[str, List[str]]: ...
def sphere_features(mesh: _Path = "builtin", *, frequency: int = 14, pose: str = "generic") -> RawAspectData: ...
def sphere(
    mesh: _Path = "builtin",
    *,
    frequency: int = 14,
    noise: Sequence[float] = (0, 1, 5, 10, 15, 20, 25, 30),
    seed: int = 1,
    omega_min: Optional[int] = None,
    omega_p: Optional[int] = None,
    n_min: Optional[int] = None,
    strict_extent: bool = False,
    pose: str = "generic",
    potts_lambda: float = 0.5,
    progress: _Progress = None,
) -> SphereResult: ...
def mode_filter(labels: npt.ArrayLike, window: int = 11) -> npt.NDArray[np.int64]: ...
def potts_circle(labels: npt.ArrayLike, lam: float = 3.0) -> npt.NDArray[np.int64]: ...
def potts_sphere(labels: npt.ArrayLike, frequency: int, lam: float = 0.5) -> npt.NDArray[np.int64]: ...
def site_accuracy(labels: npt.ArrayLike, truth: npt.ArrayLike) -> float: ...
def boundary_f1(labels: npt.ArrayLike, truth: npt.ArrayLike, tolerance: int = 2) -> float: ...
