"""Crash-safe run directories: atomic writes, checkpoints that are complete or absent, and an
exclusive lock.

A checkpoint is a directory ``checkpoints/step_<N>/`` holding its parts (the model, the replay
buffer of an off-policy agent, the env stack's state, the random generators' states, the
evaluations so far) and, written last, ``manifest.json`` with each part's size and SHA-256.
It is written into a temporary directory and renamed into place, so a kill leaves either a
whole checkpoint or a ``.tmp-*`` directory; a checkpoint whose parts do not match its manifest
(a disk that lost data, a file edited by hand) is incomplete too. Integrity is decided from the
sizes and checksums alone: nothing is unpickled to test it.

SB3 model zips and pickles are code: load only run directories you trust.

The lock (``.lock``) is an exclusive ``flock`` on that file, which the kernel releases when its
process ends; the file names the owner's pid, host and process start time for messages, and
a lock file whose process is gone is taken over, saying so.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
import socket
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "Checkpoint",
    "RunLocked",
    "atomic_write",
    "atomic_write_text",
    "check_manifest",
    "env_state",
    "find_checkpoints",
    "fsync_directory",
    "newest_complete",
    "run_lock",
    "set_aside",
    "set_env_state",
    "verify",
    "write_checkpoint",
]

FORMAT = 1
MANIFEST = "manifest.json"
CHECKPOINT_PREFIX = "step_"
LOCK = ".lock"


# ---------------------------------------------------------------------------------------------
# atomic writes


def fsync_directory(path: Path) -> None:
    """Make the renames in directory ``path`` durable (where the file system allows)."""
    with contextlib.suppress(OSError):  # not every file system lets a directory be opened
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def atomic_write(path: str | Path, write: Callable[[Path], None]) -> Path:
    """Write ``path`` through ``write(temporary_path)``, then rename it into place: a reader
    (or a kill) sees the old file or the new one, never a part of it.

    ``write`` may add a suffix to the temporary path (SB3's ``save`` appends ``.zip`` when it
    is missing, so the temporary name keeps the final suffix)."""
    path = Path(path)
    temporary = path.with_name(f".tmp-{os.getpid()}-{path.name}")
    try:
        write(temporary)
        with open(temporary, "rb+") as handle:
            os.fsync(handle.fileno())
        os.replace(temporary, path)
    finally:
        temporary.unlink(missing_ok=True)
    fsync_directory(path.parent)
    return path


def atomic_write_text(path: str | Path, text: str) -> Path:
    return atomic_write(path, lambda temporary: temporary.write_text(text))


# ---------------------------------------------------------------------------------------------
# checkpoints


@dataclass(frozen=True)
class Checkpoint:
    path: Path
    steps: int

    def part(self, name: str) -> Path:
        return self.path / name

    def has(self, name: str) -> bool:
        return (self.path / name).is_file()


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def write_checkpoint(
    checkpoints: str | Path, steps: int, parts: dict[str, Callable[[Path], None]], keep: int = 2
) -> Checkpoint:
    """Write a checkpoint of ``steps`` env steps: ``parts`` maps each file name to a function
    that writes it to the path it is given. The manifest is written last and the directory is
    renamed into place; then all but the newest ``keep`` complete checkpoints are deleted."""
    checkpoints = Path(checkpoints)
    checkpoints.mkdir(parents=True, exist_ok=True)
    temporary = checkpoints / f".tmp-{os.getpid()}-{steps}"
    shutil.rmtree(temporary, ignore_errors=True)
    temporary.mkdir()
    try:
        files = {}
        for name, write in parts.items():
            write(temporary / name)
            if not (temporary / name).is_file():
                raise RuntimeError(f"checkpoint part {name!r} was not written")
            with open(temporary / name, "rb+") as handle:
                os.fsync(handle.fileno())
            files[name] = {"size": (temporary / name).stat().st_size, "sha256": _sha256(temporary / name)}
        manifest = {"format": FORMAT, "steps": int(steps), "files": files}
        (temporary / MANIFEST).write_text(json.dumps(manifest, indent=1))
        with open(temporary / MANIFEST, "rb+") as handle:
            os.fsync(handle.fileno())
        fsync_directory(temporary)
        final = checkpoints / f"{CHECKPOINT_PREFIX}{int(steps):012d}"
        if final.exists():  # an earlier attempt reached the same step; this one replaces it
            shutil.rmtree(final)
        os.replace(temporary, final)
    finally:
        shutil.rmtree(temporary, ignore_errors=True)
    fsync_directory(checkpoints)
    complete = [c for c in find_checkpoints(checkpoints) if verify(c) is None]
    for old in complete[keep:]:
        shutil.rmtree(old.path, ignore_errors=True)
    return Checkpoint(final, int(steps))


def find_checkpoints(checkpoints: str | Path) -> list[Checkpoint]:
    """Every checkpoint directory (complete or not), newest first."""
    found = []
    for path in Path(checkpoints).glob(f"{CHECKPOINT_PREFIX}*"):
        digits = path.name[len(CHECKPOINT_PREFIX) :]
        if path.is_dir() and digits.isdigit():
            found.append(Checkpoint(path, int(digits)))
    return sorted(found, key=lambda c: c.steps, reverse=True)


def check_manifest(manifest, steps: int) -> dict[str, dict]:
    """The ``{part: {"size", "sha256"}}`` of a checkpoint's manifest of ``steps`` steps, if it has
    the schema :func:`write_checkpoint` writes: ``{"format": 1, "steps": <steps>, "files": {name:
    {"size": <int >= 0>, "sha256": <64 hex digits>}, ...}}`` with at least one part, each a plain
    file name; else a ``ValueError`` naming the field and what it must be."""
    if not isinstance(manifest, dict):
        raise ValueError(f"the manifest must be a JSON object, got {type(manifest).__name__}")
    if manifest.get("format") != FORMAT or isinstance(manifest.get("format"), bool):
        raise ValueError(f"manifest field 'format' must be {FORMAT}, got {manifest.get('format')!r}")
    if manifest.get("steps") != steps or isinstance(manifest.get("steps"), bool):
        raise ValueError(f"manifest field 'steps' must be {steps} (the directory's), got {manifest.get('steps')!r}")
    files = manifest.get("files")
    if not isinstance(files, dict) or not files:
        raise ValueError(f"manifest field 'files' must map one or more part names to size and sha256, got {files!r}")
    for name, entry in files.items():
        if not name or name in (".", "..", MANIFEST) or "/" in name or "\\" in name:
            raise ValueError(f"manifest field 'files' names {name!r}, which is not a part's file name")
        if not isinstance(entry, dict):
            raise ValueError(f"manifest field 'files.{name}' must be an object with size and sha256, got {entry!r}")
        size, digest = entry.get("size"), entry.get("sha256")
        if not isinstance(size, int) or isinstance(size, bool) or size < 0:
            raise ValueError(f"manifest field 'files.{name}.size' must be an integer >= 0, got {size!r}")
        if not (isinstance(digest, str) and len(digest) == 64 and all(c in "0123456789abcdef" for c in digest)):
            raise ValueError(f"manifest field 'files.{name}.sha256' must be 64 hex digits, got {digest!r}")
    return files


def verify(checkpoint: Checkpoint, required: tuple[str, ...] = ()) -> str | None:
    """``None`` if the checkpoint is complete (its manifest well formed, every part listed in it,
    and every one of ``required``, present with its size and checksum), else why not: from the
    manifest's fields, sizes and checksums only."""
    try:
        manifest = json.loads((checkpoint.path / MANIFEST).read_bytes().decode("utf-8"))
    except FileNotFoundError:
        return "no manifest (cut short while being written)"
    except (OSError, ValueError) as error:  # UnicodeDecodeError and JSONDecodeError are ValueErrors
        return f"unreadable manifest ({error})"
    try:
        files = check_manifest(manifest, checkpoint.steps)
    except ValueError as error:
        return f"malformed manifest: {error}"
    missing = [name for name in required if name not in files]
    if missing:
        return f"the manifest lists no {', '.join(missing)}"
    for name, expected in files.items():
        path = checkpoint.path / name
        if not path.is_file():
            return f"{name} is missing"
        if path.stat().st_size != expected["size"]:
            return f"{name} is {path.stat().st_size} bytes, the manifest says {expected['size']}"
        if _sha256(path) != expected["sha256"]:
            return f"{name} does not match its checksum"
    return None


def newest_complete(
    checkpoints: str | Path, required: tuple[str, ...] = ()
) -> tuple[Checkpoint | None, list[tuple[Path, str]]]:
    """The newest complete checkpoint (:func:`verify`, with the ``required`` parts), and the
    incomplete ones newer than it (with reasons), including temporary directories a kill left
    behind."""
    checkpoints = Path(checkpoints)
    incomplete: list[tuple[Path, str]] = [
        (path, "cut short while being written") for path in checkpoints.glob(".tmp-*") if path.is_dir()
    ]
    for checkpoint in find_checkpoints(checkpoints):
        reason = verify(checkpoint, required)
        if reason is None:
            return checkpoint, incomplete
        incomplete.append((checkpoint.path, reason))
    return None, incomplete


def set_aside(paths: list[Path]) -> list[Path]:
    """Move checkpoint directories into ``checkpoints/broken/`` (kept for inspection, never
    resumed from); return where they went."""
    moved = []
    for path in paths:
        broken = path.parent / "broken"
        broken.mkdir(exist_ok=True)
        target = broken / path.name
        if target.exists():
            shutil.rmtree(target)
        os.replace(path, target)
        moved.append(target)
    return moved


# ---------------------------------------------------------------------------------------------
# the run directory's lock


class RunLocked(RuntimeError):
    """Another live process holds the run directory."""


def _start_time(pid: int) -> str | None:
    """The process's start time in clock ticks since boot (Linux), to tell a reused pid apart."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return fields[19]
    except (OSError, IndexError):
        return None


def _alive(holder: dict) -> bool:
    pid = holder.get("pid")
    if not isinstance(pid, int) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # another user's live process
    started = holder.get("started")
    return started is None or _start_time(pid) in (None, started)


def _read_holder(handle) -> dict:
    handle.seek(0)
    try:
        holder = json.loads(handle.read() or "{}")
    except ValueError:
        holder = {}
    return holder if isinstance(holder, dict) else {}


@contextlib.contextmanager
def run_lock(run_dir: str | Path, say: Callable[[str], None] = print):
    """Hold ``run_dir`` exclusively for the ``with`` block. Raises :class:`RunLocked` if a live
    process holds it.

    The exclusion is the kernel's: an exclusive ``flock`` on ``.lock``, which ends with its
    process however that dies, so two processes can never hold the lock at once (whatever the
    file says, and however far its writer got). The file's content (pid, host, start time)
    only names the holder in messages. A lock file left by a process that is gone is taken
    over, saying so; one that names another host is never taken over (an ``flock`` there need
    not reach here), nor one of a live local process (a train.py from before the ``flock``)."""
    import fcntl

    path = Path(run_dir) / LOCK
    me = {"pid": os.getpid(), "host": socket.gethostname(), "started": _start_time(os.getpid())}
    while True:
        handle = open(path, "a+")  # noqa: SIM115 (closed below, or by the with block's end)
        try:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _read_holder(handle)
            handle.close()
            who = f"pid {holder['pid']}" if isinstance(holder.get("pid"), int) else "another process"
            raise RunLocked(f"{run_dir} is in use by {who} (lock {path})") from None
        except BaseException:
            handle.close()
            raise
        try:  # the file may have been released and unlinked between our open and our flock
            same = os.fstat(handle.fileno()).st_ino == os.stat(path).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        handle.close()
    try:
        holder = _read_holder(handle)
        if holder.get("host", me["host"]) != me["host"]:
            raise RunLocked(
                f"{run_dir} is locked by pid {holder.get('pid')} on host {holder['host']} ({path}); "
                "delete the lock file if that run is certainly gone"
            )
        if holder.get("pid") != me["pid"] and _alive(holder):
            raise RunLocked(f"{run_dir} is in use by pid {holder['pid']} (lock {path})")
        if holder:
            say(f"taking over the stale lock of pid {holder.get('pid')} (no longer running) on {run_dir}")
        handle.seek(0)
        handle.truncate()
        handle.write(json.dumps(me))
        handle.flush()
        os.fsync(handle.fileno())
    except BaseException:
        handle.close()
        raise
    try:
        yield path
    finally:
        with contextlib.suppress(OSError):
            path.unlink()  # while still holding it: a waiter that opened it retries (the inode test)
        handle.close()


# ---------------------------------------------------------------------------------------------
# the env stack's state


#: Attributes of an env layer that link it to others rather than hold its state: the layer below,
#: SB3's attribute cache, and the adapter's episode-end hooks (the wrappers above that registered
#: them, which a fresh stack registers again).
_LINKS = ("venv", "class_attributes", "episode_end_hooks")


def env_state(venv) -> list[tuple[str, dict]]:
    """The state of an SB3 env stack, layer by layer (outermost first): each wrapper's and the
    innermost env's attributes, without the links between layers. With the same stack built
    afresh, :func:`set_env_state` makes it continue exactly where ``venv`` stands (the envs'
    physics, random generators, episode clocks, normalisation statistics, a residual's base law)."""
    from stable_baselines3.common.vec_env import VecEnvWrapper

    layers = []
    while True:
        state = {key: value for key, value in vars(venv).items() if key not in _LINKS}
        if "_renderer" in state:
            state["_renderer"] = None  # a window, not state
        layers.append((type(venv).__qualname__, state))
        if not isinstance(venv, VecEnvWrapper):
            return layers
        venv = venv.venv


def set_env_state(venv, layers: list[tuple[str, dict]]) -> None:
    """Load :func:`env_state`'s ``layers`` into a stack of the same layers."""
    for name, state in layers:
        if venv is None or type(venv).__qualname__ != name:
            raise ValueError(
                f"the env stack differs from the saved one: {type(venv).__qualname__} where the checkpoint has {name}"
            )
        vars(venv).update(state)
        venv = getattr(venv, "venv", None)
