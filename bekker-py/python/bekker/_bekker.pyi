"""Type stubs of the compiled module ``bekker._bekker`` (``bekker-py/src``). The package
``bekker`` wraps it; its functions take their arguments checked and converted there."""

import os
from typing import List, Mapping, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

class Scenario:
    """A checked scenario (see ``bekker.Scenario``)."""

    @staticmethod
    def from_file(path: Union[str, os.PathLike[str]]) -> Scenario: ...
    @staticmethod
    def from_toml(text: str) -> Scenario: ...
    @staticmethod
    def from_json(text: str) -> Scenario: ...
    def to_toml(self) -> str: ...
    def to_json(self) -> str: ...
    @property
    def units(self) -> str: ...
    @property
    def vehicles(self) -> List[str]: ...

class Report:
    """A scenario's report, its renderings the command's own."""

    def json(self) -> str: ...
    def table(self) -> str: ...
    def markdown(self) -> str: ...
    def csv(self) -> str: ...
    def html(self) -> str: ...

def run(scenario: Scenario, peak: Optional[str] = None) -> Report: ...
def risk(
    scenario: Scenario,
    samples: int,
    seed: int,
    threads: Optional[int],
    vary: List[Tuple[str, float, float, int]],
    sobol: bool,
) -> str: ...
def fit(kind: str, columns: List[List[float]], names: List[str], units: str) -> str: ...
def soils() -> str: ...
def chart(kind: str, scenario: Scenario, index: int = 0, peak: Optional[str] = None) -> str: ...
def evaluate(
    template: str,
    columns: List[Tuple[str, npt.NDArray[np.float64], List[int]]],
    shape: List[int],
    rows: Optional[List[str]],
    threads: Optional[int],
    nan: bool,
) -> Tuple[List[str], npt.NDArray[np.float64], npt.NDArray[np.bool_]]: ...
def evaluate_scalars(
    vehicle: Mapping[str, object],
    soil: Mapping[str, object],
    operating: Mapping[str, object],
    units: object,
    rows: Optional[List[str]],
    nan: bool,
) -> Optional[Tuple[List[str], npt.NDArray[np.float64], bool]]: ...
def cell_seed(seed: int, index: int) -> int: ...
def risk_cells(
    scenario: Scenario,
    values: List[Tuple[str, npt.NDArray[np.float64]]],
    spreads: List[Tuple[str, str, npt.NDArray[np.float64]]],
    indices: npt.NDArray[np.uint64],
    samples: int,
    seed: int,
    threads: Optional[int],
) -> Tuple[
    List[str],
    List[Tuple[str, npt.NDArray[np.float64]]],
    npt.NDArray[np.uint8],
    Optional[Tuple[int, str]],
    Optional[Tuple[int, str]],
]: ...
def check_cells(
    scenario: Scenario,
    values: List[Tuple[str, npt.NDArray[np.float64]]],
    spreads: List[Tuple[str, str, npt.NDArray[np.float64]]],
    indices: npt.NDArray[np.uint64],
    samples: int,
) -> Tuple[int, int, Optional[Tuple[int, str]]]: ...
def catalogue_soil(name: str, scenario: Scenario) -> str: ...
