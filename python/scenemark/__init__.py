"""scenemark: annotated 3D scans as numpy arrays, and their versioned history from Python.

    import scenemark
    doc = scenemark.open("room.smk")            # read-only
    doc.positions, doc.faces, doc.label          # numpy views over the document's memory
    with scenemark.edit("room.smk") as doc:      # the CLI's editing verbs, one change each
        doc.create_label("chair")
        doc.label("chair", regions=[doc.regions[0].id])

Every function calls the same C++ code as the `scenemark` command, and edits go through the
same journal; errors are scenemark.Error subclasses carrying the CLI's exit code and message.
See docs/python.md.
"""

from ._scenemark import (  # noqa: F401  (the native module's names are the package's)
    __version__,
    Change,
    ConflictError,
    DataWarning,
    Document,
    EditSession,
    Error,
    Frame,
    Intrinsics,
    InvalidInputError,
    IoError,
    Label,
    Outcome,
    Region,
    UsageError,
    edit,
    evaluate_oce,
    export_scannet,
    import_mesh,
    import_scannet,
    open,
    project,
    segment,
)


def to_open3d(document, color_by="rgb"):
    """The document's mesh as an open3d.geometry.TriangleMesh (needs Debian's python3-open3d).

    color_by: rgb, supervertex, region or label, as Document.vertex_colors (and `scenemark export
    ply --color-by`) colour the vertices.
    """
    try:
        import open3d
    except ImportError as e:  # optional: the rest of the module never needs it
        raise ImportError("to_open3d needs Open3D (Debian: apt-get install python3-open3d)") from e
    import numpy as np

    mesh = open3d.geometry.TriangleMesh(
        open3d.utility.Vector3dVector(np.asarray(document.positions, dtype=np.float64)),
        open3d.utility.Vector3iVector(np.asarray(document.faces, dtype=np.int32)),
    )
    colors = document.vertex_colors(color_by)
    mesh.vertex_colors = open3d.utility.Vector3dVector(colors.astype(np.float64) / 255.0)
    if document.normals is not None:
        mesh.vertex_normals = open3d.utility.Vector3dVector(np.asarray(document.normals, dtype=np.float64))
    return mesh


Document.to_open3d = to_open3d
