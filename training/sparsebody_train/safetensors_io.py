"""safetensors read/write per the format's spec (no Debian package for the library).

8-byte little-endian header length, JSON header {name: {dtype, shape, data_offsets}} plus
an optional "__metadata__" map of strings, then raw little-endian tensor bytes. The header
is padded with spaces to a multiple of 8 so every tensor is aligned.
"""
import json
import struct

import numpy as np

_DTYPES = {"F32": np.float32, "I32": np.int32, "I64": np.int64}
_NAMES = {np.dtype(np.float32): "F32", np.dtype(np.int32): "I32", np.dtype(np.int64): "I64"}


def read(path, mmap=True):
    """Returns ({name: np.ndarray}, metadata). Arrays are read-only memory maps."""
    with open(path, "rb") as f:
        head = f.read(8)
        if len(head) != 8:
            raise ValueError(f"{path}: not a safetensors file (shorter than 8 bytes)")
        (n,) = struct.unpack("<Q", head)
        header = json.loads(f.read(n))
    data_start = 8 + n
    raw = np.memmap(path, dtype=np.uint8, mode="r") if mmap else np.fromfile(path, dtype=np.uint8)
    metadata = header.pop("__metadata__", {})
    tensors = {}
    for name, spec in header.items():
        begin, end = spec["data_offsets"]
        dtype = _DTYPES[spec["dtype"]]
        arr = raw[data_start + begin:data_start + end].view(dtype).reshape(spec["shape"])
        tensors[name] = arr
    return tensors, metadata


def write(path, tensors, metadata=None):
    """tensors: {name: array-like}; written in name order, float32/int32/int64 only."""
    arrays = {k: np.ascontiguousarray(np.asarray(v)) for k, v in sorted(tensors.items())}
    header = {}
    if metadata:
        header["__metadata__"] = {str(k): str(v) for k, v in metadata.items()}
    offset = 0
    for name, a in arrays.items():
        if a.dtype not in _NAMES:
            raise ValueError(f"tensor {name}: unsupported dtype {a.dtype}")
        header[name] = {"dtype": _NAMES[a.dtype], "shape": list(a.shape),
                        "data_offsets": [offset, offset + a.nbytes]}
        offset += a.nbytes
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(text)))
        f.write(text)
        for a in arrays.values():
            f.write(a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes())
