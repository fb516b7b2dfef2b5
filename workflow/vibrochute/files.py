"""Files written whole or not at all: a reader (make, a resumed run, chutepost) never
sees half a file, and two processes writing the same path do not share a temporary."""
import contextlib
import json
import os


@contextlib.contextmanager
def atomic_path(path):
    """A temporary name beside `path` for a writer that wants a file name (gnuplot,
    tarfile); renamed to `path` when the block ends without an exception, else removed."""
    tmp = f"{path}.tmp.{os.getpid()}"
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_atomic(path, text):
    """Write `text` (str or bytes) to `path` atomically, flushed to disk first."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb" if isinstance(text, bytes) else "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())


def write_json(path, obj):
    write_atomic(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")


def load_json(path):
    """The JSON in `path`, or None when it is missing or unreadable."""
    try:
        with open(path) as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None


def write_plane_stl(path, lx, ly, z):
    """A flat plane covering the periodic box at height z (two facets, normal +z): the
    base of mode mesh."""
    corners = [(0, 0), (lx, 0), (lx, ly), (0, ly)]
    text = "solid base_plane\n"
    for tri in ((0, 1, 2), (0, 2, 3)):
        text += " facet normal 0 0 1\n  outer loop\n"
        for k in tri:
            text += f"   vertex {corners[k][0]:.17g} {corners[k][1]:.17g} {z:.17g}\n"
        text += "  endloop\n endfacet\n"
    write_atomic(path, text + "endsolid base_plane\n")
