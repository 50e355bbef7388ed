"""aag — approximate aspect graphs from noisy feature detectors, in Python.

Bindings of the Rust library ``aag`` (Dutta Roy, Chaudhury and Banerjee,
*Aspect graph construction with noisy feature detectors*): raw aspect data —
the class-candidate (feature vector ⟨h v c⟩, ⟨h v r⟩ or ⟨n2 n3 n4 n5 f⟩)
observed at each site of a viewing space — goes through the three-phase AAG
builder with its ASSOC_TABLE, and is measured with the paper's S, E, η,
O.D.B., Correctness, Err. redn. and the error census (Types I–V).

Arrays in and out are NumPy arrays; every result has ``to_dict()`` and
``to_json()``. Bad input raises :class:`AagValueError` (a ``ValueError``).
See docs/python.md.
"""

from typing import Any, Dict, Mapping, Optional, Sequence

from .errors import AagError, AagValueError
from ._aag import (
    Aag,
    ModelBaseAags,
    RawAspectData,
    RenderedModelBase,
    SphereResult,
    SphereRun,
    boundary_f1,
    build,
    builder_defaults,
    builtin_objects,
    demerit_defaults,
    extract_folder,
    extract_image,
    extract_images,
    loads_aag,
    loads_labels,
    mode_filter,
    object_file_stem,
    potts_circle,
    potts_sphere,
    read_aag,
    read_image,
    read_labels,
    read_model_base,
    render,
    site_accuracy,
    sphere,
    sphere_defaults,
    sphere_features,
)

__all__ = [
    "Aag",
    "AagError",
    "AagValueError",
    "ModelBaseAags",
    "RawAspectData",
    "RenderedModelBase",
    "SphereResult",
    "SphereRun",
    "boundary_f1",
    "build",
    "build_arrays",
    "builder_defaults",
    "builtin_objects",
    "demerit_defaults",
    "extract_folder",
    "extract_image",
    "extract_images",
    "loads_aag",
    "loads_labels",
    "mode_filter",
    "object_file_stem",
    "potts_circle",
    "potts_sphere",
    "read_aag",
    "read_image",
    "read_labels",
    "read_model_base",
    "render",
    "site_accuracy",
    "sphere",
    "sphere_defaults",
    "sphere_features",
]

__version__ = "0.1.0"


def build_arrays(
    labels: Mapping[str, Any],
    features: Sequence[str],
    *,
    missing: Optional[Mapping[str, Any]] = None,
    truth: Optional[Mapping[str, Any]] = None,
    frequency: Optional[int] = None,
    config: Optional[Dict[str, Any]] = None,
    demerit: Optional[Dict[str, Any]] = None,
) -> ModelBaseAags:
    """Builds a model base's AAGs from per-object label arrays.

    ``labels`` maps each object name to its raw aspect data, an integer
    array of shape ``(sites, features)`` (a NumPy masked array marks missing
    views by its mask); ``missing`` maps names to boolean ``(sites,)`` masks
    (True = the view is missing); ``truth`` to true ``(sites, features)``
    arrays; ``frequency`` Q puts every object on the geodesic sphere
    (10Q²+2 sites) instead of the circle. ``config`` holds BuilderConfig
    fields (``theta_min`` = Θmin, ``theta_p`` = Θp, ``n_min`` = N_min,
    ``t1`` … ``t4`` = T1 … T4, …), ``demerit`` the η constants (τ, μ, ν, σ).
    """
    missing = missing or {}
    truth = truth or {}
    for name in list(missing) + list(truth):
        if name not in labels:
            raise AagValueError(f"missing/truth: `{name}` is not an object of labels", name)
    objects = [
        RawAspectData(
            name,
            arr,
            list(features),
            missing=missing.get(name),
            truth=truth.get(name),
            frequency=frequency,
        )
        for name, arr in labels.items()
    ]
    return build(objects, config=config, demerit=demerit)
