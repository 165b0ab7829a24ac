"""The package's exceptions, raised by its compiled module ``bekker._bekker`` by name.

They are written here rather than in Rust so that they carry their docstrings and their
``field`` attribute as ordinary Python classes do.
"""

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
