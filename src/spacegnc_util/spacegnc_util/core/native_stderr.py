"""Native libraries' own error lines, held back while a configuration is checked.

urdfdom (under Pinocchio's URDF parser) prints ``Error: ...`` and ``at line N in link.cpp``
lines straight to file descriptor 2 for a malformed URDF, before Pinocchio raises: a bad
``servicer.urdf`` would end a command or a node with a dozen lines around the one that names
the field. :func:`native_stderr_held` sends descriptor 2 to a temporary file while its block
runs: if the block raises a ``ValueError`` (a bad configuration) the held lines are dropped and
the first ``Error:`` one is added to the message, so it stays one line; otherwise everything is
written back to descriptor 2, in order.
"""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def native_stderr_held() -> Iterator[None]:
    """Hold what is written to descriptor 2 during the block (module docstring)."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield
        except ValueError as exc:
            detail = _first_error(_restore(saved, sink))
            raise ValueError(f'{exc} ({detail})' if detail and detail not in str(exc)
                             else str(exc)) from None
        except BaseException:
            os.write(2, _restore(saved, sink))
            raise
        os.write(2, _restore(saved, sink))


def _restore(saved: int, sink: object) -> bytes:
    """Descriptor 2 back as it was; what was held."""
    sys.stderr.flush()
    os.dup2(saved, 2)
    os.close(saved)
    sink.seek(0)
    return sink.read()


def _first_error(held: bytes) -> str:
    for line in held.decode(errors='replace').splitlines():
        if line.strip().startswith('Error:'):
            return ' '.join(line.split()[1:])
    return ''
