"""A file written whole or not at all, for every writer in the package (outputs, checkpoints, the
meshes and tables an import writes): a reader finds the old complete file or the new one, never a
torn one, and a run's start clears what an interrupted write left behind."""
import contextlib
import glob
import os


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary name beside `path`; on success it replaces `path` in one rename, so a
    reader sees the old complete file or the new complete file, never a torn one."""
    base, ext = os.path.splitext(path)
    tmp = f"{base}.partial{os.getpid()}{ext}"
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def remove_partials(folder):
    """Delete what interrupted writes left in `folder` (their temporary names hold '.partial')."""
    for path in glob.glob(os.path.join(folder, "*.partial*")):
        os.remove(path)
