# SPDX-License-Identifier: GPL-3.0-or-later
"""The exceptions ballmesh raises: one class per status code of the C++ library.

Every one is a ``ballmesh.Error``; those a caller's input causes are also the built-in
exception a Python user would catch for it (``ValueError``, ``OSError``, ``MemoryError``).
"""

import re

__all__ = [
    "Error", "InvalidArgumentError", "ParseError", "UnsupportedError", "DegenerateInputError",
    "OutOfMemoryError", "IoError", "CancelledError", "InternalError", "MeshCheckFailedError",
]

# "path:line: what was expected", the importers' form for an error at a line of a file.
_AT_LINE = re.compile(r"^(?P<path>.+?):(?P<line>[0-9]+): ")


class Error(Exception):
    """A ballmesh call failed.

    Attributes:
        code: the C++ ``ballmesh::StatusCode`` name (``"ParseError"``, ...).
        code_value: its numeric value.
        message: the library's one-line message.
        path, line: for an error at a line of a file, where (else None).
    """

    code = "Internal"
    code_value = 8

    def __init__(self, message=""):
        super().__init__(message)
        self.message = message
        match = _AT_LINE.match(message)
        self.path = match.group("path") if match else None
        self.line = int(match.group("line")) if match else None

    def __str__(self):
        return self.message


class InvalidArgumentError(Error, ValueError):
    """The input breaks a documented precondition (NaN, a radius <= 0, a bad option)."""
    code, code_value = "InvalidArgument", 1


class ParseError(Error, ValueError):
    """A file could not be read as the format it claims to be (see ``path`` and ``line``)."""
    code, code_value = "ParseError", 2


class UnsupportedError(Error):
    """A valid request this build cannot serve."""
    code, code_value = "Unsupported", 3


class DegenerateInputError(Error, ValueError):
    """The input is valid but has no meshable union (e.g. every ball hidden)."""
    code, code_value = "DegenerateInput", 4


class OutOfMemoryError(Error, MemoryError):
    code, code_value = "OutOfMemory", 5


class IoError(Error, OSError):
    """A file could not be read or written."""
    code, code_value = "IoError", 6


class CancelledError(Error):
    """A progress callback returned False (Ctrl-C raises KeyboardInterrupt instead)."""
    code, code_value = "Cancelled", 7


class InternalError(Error):
    """A bug in ballmesh: please report it with the input."""
    code, code_value = "Internal", 8


class MeshCheckFailedError(Error):
    """build_mesh could not make a correct mesh of this input (its own check failed)."""
    code, code_value = "MeshCheckFailed", 9


_BY_VALUE = {cls.code_value: cls for cls in (
    InvalidArgumentError, ParseError, UnsupportedError, DegenerateInputError, OutOfMemoryError,
    IoError, CancelledError, InternalError, MeshCheckFailedError)}


def _error_class(code_value):
    """The class for a status code's value (the module's exception translator uses it)."""
    return _BY_VALUE.get(code_value, InternalError)
