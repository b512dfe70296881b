"""Atomic file writes (a reader never sees half a report, map or stats file), and the package's own files."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Union

PACKAGE = "minitask5"


def write_atomic(path: Union[str, os.PathLike], payload: Union[bytes, str]) -> Path:
    """Write ``payload`` to ``path`` through a temporary file in the same folder and a rename.

    Creates the folder if needed; the file gets the usual permissions (0666 less the umask).
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    data = payload.encode("utf-8") if isinstance(payload, str) else payload
    fd, tmp = tempfile.mkstemp(dir=str(target.parent), prefix=f".{target.name}.")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return target


def package_path(*parts: str) -> Path:
    """A file or folder of the package (``config``, ``test/data/...``): in the source tree beside ``src/`` (a
    catkin workspace links it there), else in an install's ``<prefix>/share/minitask5/`` (``catkin_make install``
    puts config/, launch/, worlds/ and the benchmark's bag there). Raises FileNotFoundError naming both places."""
    here = Path(__file__).resolve()  # <repo>/src/minitask5/common/files.py or <prefix>/lib/python3/dist-packages/...
    places = [here.parents[3].joinpath(*parts)]
    if here.parents[2].name in ("dist-packages", "site-packages") and len(here.parents) > 5:
        places.append(here.parents[5].joinpath("share", PACKAGE, *parts))
    for place in places:
        if place.exists():
            return place
    raise FileNotFoundError(f"{'/'.join(parts)}: not in the package (looked in {', '.join(map(str, places))}); "
                            f"of test/data, an install holds only the bag that `benchmark bags` reads")
