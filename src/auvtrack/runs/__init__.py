"""Many runs, one stack: cases in, rows out.

- :mod:`.engine`: where cases run (threads of this process, processes for cases that
  step in Python, any ``concurrent.futures.Executor``, a Dask cluster), every case
  through one batch function, so its outcome does not depend on the engine;
- :mod:`.cluster`: the Dask connection and map;
- :mod:`.folder`: the output folder (one lock, the definition, the case log of
  :mod:`auvtrack.io.caselog`, resume and repair);
- :mod:`.driver`: the loop that runs what is left and appends each row as it comes.

A sweep (:mod:`auvtrack.sweep`), a campaign (:mod:`auvtrack.campaign.runner`) and a
tuner's trials (:mod:`auvtrack.campaign.tune`) are ways to expand cases and summarise
rows over this stack.
"""

from .cluster import connect, dask_map
from .driver import RunAborted, RunInterrupted, run_cases
from .engine import Build, Engine, config_scenario, plan_batches, run_batch
from .folder import CaseFolder, Opened
from .outcome import METRIC_COLUMNS, error_outcome

__all__ = [
    "METRIC_COLUMNS",
    "Build",
    "CaseFolder",
    "Engine",
    "Opened",
    "RunAborted",
    "RunInterrupted",
    "config_scenario",
    "connect",
    "dask_map",
    "error_outcome",
    "plan_batches",
    "run_batch",
    "run_cases",
]
