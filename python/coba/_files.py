"""Writing the files coba's Python functions are asked to write: atomically
(a temporary file beside the target, then a rename), as the CLI does, so a
failed or interrupted write never leaves half a file or loses an old one."""

import os
import tempfile


def write_text_atomically(path, text):
    """Writes ``text`` to ``path`` (str or PathLike) through a temporary file
    in the same folder and ``os.replace``; raises OSError naming the path."""
    target = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(target))
    fd, temporary = tempfile.mkstemp(prefix=".coba-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as out:
            out.write(text)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, target)
    except BaseException:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        raise
