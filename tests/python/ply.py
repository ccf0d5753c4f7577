"""A reader of the binary PLY files `scenemark export` writes, numpy only (for the tests)."""

import numpy as np

_TYPES = {"float": "f4", "float32": "f4", "double": "f8", "uchar": "u1", "uint8": "u1", "char": "i1", "int8": "i1",
          "ushort": "u2", "uint16": "u2", "short": "i2", "int16": "i2", "uint": "u4", "uint32": "u4", "int": "i4",
          "int32": "i4"}


def read_ply(path):
    """{element: structured array} for vertex; faces as an F×3 array (triangles only)."""
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    assert header[1].startswith("format binary_little_endian"), header[1]
    elements, current = [], None
    for line in header:
        words = line.split()
        if words[0] == "element":
            current = [words[1], int(words[2]), []]
            elements.append(current)
        elif words[0] == "property":
            current[2].append(words[1:])
    out, offset = {}, end
    for name, count, props in elements:
        if props[0][0] == "list":
            count_type, index_type = _TYPES[props[0][1]], _TYPES[props[0][2]]
            dtype = np.dtype([("n", "<" + count_type), ("i", "<" + index_type, (3,))])
            rows = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
            assert (rows["n"] == 3).all(), "triangles only"
            out[name] = rows["i"]
        else:
            dtype = np.dtype([(p[1], "<" + _TYPES[p[0]]) for p in props])
            out[name] = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
        offset += out[name].nbytes if props[0][0] != "list" else rows.nbytes
    return out
