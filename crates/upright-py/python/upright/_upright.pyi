"""Type stubs of upright's extension module."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

class Error(Exception):
    """Every error upright raises; the message names file and line."""

class ModelError(Error):
    """A model file upright cannot read."""

class StudyError(Error):
    """A study that cannot be read or set up."""

class SolveError(Error):
    """A solve that could not run."""

class Model:
    """An OpenSim model (``.osim``, any version upright reads)."""

    def __init__(self, path: Union[str, PathLike], skip_unsupported: bool = False) -> None: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def coordinates(self) -> List[str]: ...
    @property
    def bodies(self) -> List[str]: ...
    @property
    def ranges(self) -> Dict[str, Tuple[float, float]]: ...
    @property
    def defaults(self) -> Dict[str, float]: ...
    @property
    def actuators(self) -> List[str]: ...
    @property
    def markers(self) -> Dict[str, Tuple[str, Tuple[float, float, float]]]: ...
    @property
    def marker_names(self) -> List[str]: ...
    @property
    def skipped(self) -> List[Tuple[str, str, int]]: ...
    def inverse_dynamics(
        self, q: npt.ArrayLike, u: npt.ArrayLike, udot: npt.ArrayLike
    ) -> npt.NDArray[np.float64]: ...
    def marker_positions(self, q: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

class Result:
    """A prediction's result: the contents of its files."""

    @property
    def status(self) -> str: ...
    @property
    def converged(self) -> bool: ...
    @property
    def objective(self) -> float: ...
    @property
    def goals(self) -> Dict[str, float]: ...
    @property
    def summary(self) -> Dict[str, Any]: ...
    @property
    def series(self) -> Dict[str, npt.NDArray[np.float64]]: ...
    @property
    def files(self) -> str: ...
    def write(self, dir: Union[str, PathLike]) -> None: ...
    def to_pandas(self) -> Any: ...

class Study:
    """A prediction study (the TOML file's structure)."""

    @staticmethod
    def from_file(path: Union[str, PathLike]) -> "Study": ...
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> "Study": ...
    def set(self, name: str, value: Union[float, str]) -> None: ...
    @property
    def parameters(self) -> List[Tuple[str, float]]: ...
    def predict(
        self,
        intervals: Optional[int] = None,
        progress: Optional[Callable[[int, float, float], Optional[bool]]] = None,
        jobs: Optional[int] = None,
    ) -> Result: ...

def ik(
    model: Union[str, PathLike],
    markers: Optional[Union[str, PathLike]] = None,
    setup: Optional[Union[str, PathLike]] = None,
    tasks: Optional[Union[str, PathLike]] = None,
    time: Optional[Tuple[float, float]] = None,
    out: Optional[Union[str, PathLike]] = None,
) -> Dict[str, Any]:
    """Inverse kinematics of a marker trial (see ``upright ik``)."""

def sweep(
    study: Study,
    parameters: Dict[str, List[Union[float, str]]],
    jobs: Optional[int] = None,
    out: Optional[Union[str, PathLike]] = None,
    intervals: Optional[int] = None,
    polish_rounds: int = 2,
) -> List[Result]:
    """Every member of a parameter sweep, as ``upright sweep`` runs it."""

def equilibrium(
    model: Union[str, PathLike],
    lock: Optional[Dict[str, Union[float, str]]] = None,
    contacts: Optional[List[str]] = None,
    method: Optional[str] = None,
    guess: Optional[Dict[str, Union[float, str]]] = None,
    phase: Optional[str] = None,
    out: Optional[Union[str, PathLike]] = None,
) -> Dict[str, Any]:
    """A static posture, as ``upright equilibrium`` finds it (its equilibrium.json)."""

def ioc(
    study: Union[str, PathLike],
    seed: Optional[int] = None,
    out: Optional[Union[str, PathLike]] = None,
    optimizer: Optional[str] = None,
    budget: Optional[int] = None,
    jobs: Optional[int] = None,
    progress: bool = False,
) -> Dict[str, Any]:
    """Inverse optimal control on a study file, as ``upright ioc`` runs it.

    The general case or the squat-to-stand, for ``seed`` or (None) every seed of the
    study, into ``out`` (default: a scratch folder) with the command's files. Returns
    summary.json as a dict plus ``out``, ``table`` (every-seed runs) and each seed's
    ``history`` (``weights``, ``loss``, ``iterations``, ``seconds`` as numpy arrays,
    ``status`` as a list). A folder holding a history is gone on from; Ctrl-C ends the
    run after the solves in flight (KeyboardInterrupt), the history kept.
    """
