"""One writer per results file: the lock `<results>.lock` beside it.

A run takes the lock before it touches the results file or its shards and holds it until it
ends. The lock is an exclusive `flock` on the lock file, which holds the holder's process id,
host and start time (JSON). The kernel drops a `flock` when its process ends in any way
(SIGKILL, crash), so a lock file left behind by a dead run on this host is recognized as stale
and taken over. A lock file written on another host cannot be checked from here (file locks
do not reliably cross network file systems): it is refused with its holder named; once that run
is known to have ended (`ssh HOST ps -p PID`), remove the lock file by hand.

Readers (`synth show`, `plot`, `export-urdf`) never take the lock: the results file on disk is
always complete (see writer.py).
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import socket
import time
from pathlib import Path

from ..errors import ConfigError


def lock_path(results: Path) -> Path:
    return results.with_name(results.name + ".lock")


def _holder(fd: int) -> dict:
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        return json.loads(os.read(fd, 4096).decode() or "{}")
    except (OSError, ValueError):
        return {}


def _describe(info: dict) -> str:
    if not info:
        return "another process (no holder recorded yet)"
    since = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(info.get("started", 0)))
    return f"process {info.get('pid')} on host {info.get('host')} (since {since})"


class OutputLock:
    """The exclusive lock of one results file; `release()` (or leaving `with`) frees it."""

    def __init__(self, results):
        self.results = Path(results)
        self.path = lock_path(self.results)
        self._fd: int | None = None

    def acquire(self) -> "OutputLock":
        host = socket.gethostname()
        while True:
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as exc:
                raise ConfigError(f"{self.results}: cannot create the lock file {self.path} "
                                  f"({exc.strerror})") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                info = _holder(fd)
                os.close(fd)
                if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    raise ConfigError(f"{self.results}: cannot lock {self.path} "
                                      f"({exc.strerror})") from None
                raise ConfigError(f"{self.results}: is being written by {_describe(info)}; "
                                  f"wait for that run to end (lock {self.path})") from None
            # the file may have been removed by its previous holder between open and flock
            try:
                same = os.stat(self.path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if not same:
                os.close(fd)
                continue
            info = _holder(fd)
            if info.get("host") not in (None, host):
                os.close(fd)
                raise ConfigError(f"{self.results}: locked by {_describe(info)}, which cannot "
                                  f"be checked from {host}; if that run has ended, remove "
                                  f"{self.path}")
            try:  # the flock is the lock; the record only names the holder (a full disk)
                os.ftruncate(fd, 0)
                os.lseek(fd, 0, os.SEEK_SET)
                os.write(fd, json.dumps({"pid": os.getpid(), "host": host,
                                         "started": time.time()}).encode())
            except OSError:
                pass
            self._fd = fd
            return self

    def release(self) -> None:
        if self._fd is None:
            return
        try:
            self.path.unlink(missing_ok=True)  # unlink first: see the inode check above
        except OSError:
            pass
        os.close(self._fd)
        self._fd = None

    def __enter__(self) -> "OutputLock":
        return self.acquire() if self._fd is None else self

    def __exit__(self, *exc) -> None:
        self.release()
