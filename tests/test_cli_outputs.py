"""A failed write of an output names the user's path and the operating system's reason, never our temporary name.

The real failure is made with a file-size limit (RLIMIT_FSIZE, which any user
may lower for a child process): the encoders then fail as on a full disk,
numpy with an OSError that carries no errno ("12288 requested and 992
written"), OpenEXR with a RuntimeError naming the hidden temporary file.
A full disk (ENOSPC) is simulated by monkeypatching the writer and the file
system's answer to one more write.
"""

from __future__ import annotations

import errno
import io
import os
import resource
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from cubicbrdf.cli import _outputs, main

RENDER = ["render", "--backend", "cpu", "--scene", "spheres", "--size", "160x90"]


def _limit_file_size() -> None:
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails with EFBIG instead of killing
    resource.setrlimit(resource.RLIMIT_FSIZE, (16384, 16384))  # the 4.6 kB PNG fits, the floats do not


@pytest.mark.parametrize("suffix", [".npy", ".exr"])
def test_a_float_output_that_cannot_be_written_names_the_path_and_the_reason(tmp_path, suffix):
    """Before: '--float-out 'f.npy': OSError' and 'RuntimeError: ... image file ".../.f.xyz.part.exr" ...'."""
    floats = tmp_path / f"f{suffix}"
    floats.write_bytes(b"OLD")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    res = subprocess.run([sys.executable, "-m", "cubicbrdf", *RENDER, "-o", str(tmp_path / "k.png"),
                          "--float-out", str(floats)], capture_output=True, text=True, env=env,
                         preexec_fn=_limit_file_size, timeout=120, check=False)
    assert res.returncode == 1, res.stderr
    assert res.stderr == f"cubicbrdf render: error: --float-out {str(floats)!r}: File too large\n"
    assert floats.read_bytes() == b"OLD" and sorted(p.name for p in tmp_path.iterdir()) == [floats.name]


class _FullDisk(io.RawIOBase):
    def writable(self) -> bool:
        return True

    def write(self, data) -> int:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_a_full_disk_is_named_when_the_encoder_does_not_say(tmp_path, capsys, monkeypatch):
    """numpy's errno-less OSError: the reason is the file system's answer to one more write."""
    from cubicbrdf.cli import render as cli_render

    def numpy_on_a_full_disk(path, linear):
        def write(tmp):
            Path(tmp).write_bytes(b"\x93NUMPY")
            raise OSError("12288 requested and 992 written")
        return write

    monkeypatch.setattr(cli_render, "_float_writer", numpy_on_a_full_disk)
    monkeypatch.setattr(_outputs, "open", lambda *a, **k: io.BufferedWriter(_FullDisk()), raising=False)
    floats = tmp_path / "f.npy"
    assert main([*RENDER, "-o", str(tmp_path / "k.png"), "--float-out", str(floats)]) == 1
    assert capsys.readouterr().err == f"cubicbrdf render: error: --float-out {str(floats)!r}: No space left on device\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_an_encoders_message_gets_the_users_path_instead_of_the_temporary_one(tmp_path, capsys, monkeypatch):
    """OpenEXR's RuntimeError names the file it was given: the hidden temporary file."""
    from cubicbrdf.cli import render as cli_render

    def exr_failing(path, linear):
        def write(tmp):
            raise RuntimeError(f'Failed to write pixel data to image file "{tmp}". No space left on device.')
        return write

    monkeypatch.setattr(cli_render, "_float_writer", exr_failing)
    floats = tmp_path / "f.exr"
    assert main([*RENDER, "-o", str(tmp_path / "k.png"), "--float-out", str(floats)]) == 1
    err = capsys.readouterr().err
    assert err == (f"cubicbrdf render: error: --float-out {str(floats)!r}: Failed to write pixel data to image file "
                   f'"{floats}". No space left on device.\n')
    assert ".part" not in err and sorted(p.name for p in tmp_path.iterdir()) == []
