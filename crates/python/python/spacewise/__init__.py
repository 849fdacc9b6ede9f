"""spacewise: parametric building models (IFC4, glTF, SVG, model.json) from space-wise
segmented indoor point clouds.

numpy arrays in, the model and its IFC out::

    import spacewise
    cloud = spacewise.read("storey.laz")
    model = spacewise.reconstruct(cloud.xyz, cloud.classes, cloud.spaces, labels=cloud.labels)
    model.write_ifc("storey.ifc")

Everything here is the Rust library (the crates the ``spacewise`` binary is made of), so a
model made from Python is the binary's byte for byte. See ``help(spacewise.reconstruct)``.
"""

from ._spacewise import (
    CLASS_CODES,
    Cloud,
    ConfigError,
    EditError,
    InputError,
    Model,
    ModelError,
    Opening,
    ReadError,
    ReconstructError,
    Slab,
    Space,
    SpacewiseError,
    Storey,
    Synthetic,
    Wall,
    WriteError,
    __version__,
    config,
    evaluate,
    read,
    read_adjacency,
    reconstruct,
    synth,
)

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
