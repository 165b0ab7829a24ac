"""The package's exceptions, raised by its compiled module ``bekker._bekker`` by name.

They are written here rather than in Rust so that they carry their docstrings and their
``field`` attribute as ordinary Python classes do.
"""

import numbers

__all__ = ["FileError", "InputError"]


class InputError(ValueError):
    """Bad input: a scenario, a measurement or an argument that the model refuses.

    ``str(error)`` is the message the ``bdtm`` command prints for the same input (after its
    ``bdtm: error: FILE: ``), with the value as written and the allowed range in the
    input's own units; ``error.field`` names what it is about: a scenario key
    (``"vehicle[0].width"``, ``"soil.kphi"``, ``'uncertainty."soil.kphi"'``), a measured point
    (``"sinkage[3]"``) or an argument (``"samples"``, ``"peak"``, ``"vary"``).
    """

    field: str

    def __init__(self, message: str, field: str) -> None:
        super().__init__(message)
        self.field = field


class FileError(OSError):
    """A file that cannot be read (missing, a folder, no permission), with the operating
    system's reason: ``cannot read PATH: REASON``, as ``bdtm`` says it."""


def whole(name: str, value: object, low: int, high: int, allowed: str) -> int:
    """``value`` as an int in [low, high] (a Python or NumPy integer, not a flag), else an
    ``InputError`` naming ``name`` with ``allowed``, the range as the caller states it."""
    # A bool is an Integral, and True is not a count of anything (numpy.bool_ is not one).
    if isinstance(value, numbers.Integral) and not isinstance(value, bool):
        number = int(value)
        if low <= number <= high:
            return number
    raise InputError(f"{name} = {value!r} is out of range: allowed {allowed}", name)
