"""ARPlace: where a mobile manipulator should stand so that its next grasp succeeds.

The Action-Related Places of Fedrizzi (TUM 2011) from Python: scenes, one-shot queries whose grids
are read-only numpy views of the engine's buffers, and sessions that recompute only what an update
touches. Units are metres, radians and seconds; poses are (x, y, yaw) in the world frame W of the
scene (docs/design.md §2). See docs/python.md.
"""

from ._arplace import (
    CapabilityMap,
    Catalog,
    EpisodeRunner,
    Error,
    InvalidInput,
    LearnResult,
    Model,
    ModelError,
    QueryResult,
    Scene,
    Session,
    TravelTime,
    build_capability_map,
    evaluate,
    gather,
    learn,
    load_capability_map,
    load_catalog,
    load_model,
    load_scene,
    query,
    travel_time,
)

__all__ = [
    "CapabilityMap",
    "Catalog",
    "EpisodeRunner",
    "Error",
    "InvalidInput",
    "LearnResult",
    "Model",
    "ModelError",
    "QueryResult",
    "Scene",
    "Session",
    "TravelTime",
    "build_capability_map",
    "evaluate",
    "gather",
    "learn",
    "load_capability_map",
    "load_catalog",
    "load_model",
    "load_scene",
    "query",
    "travel_time",
]

# Classes and exceptions report the package they are used from (arplace.InvalidInput, not
# arplace._arplace.InvalidInput).
for _name in __all__:
    _object = globals()[_name]
    if isinstance(_object, type):
        _object.__module__ = "arplace"
del _name, _object
