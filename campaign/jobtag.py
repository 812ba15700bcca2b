"""Which scheduler task a run ran in, recorded in its status.json, so that `campaign status` can ask the
scheduler about a run whose folder says running (executors/slurm_state.py).

A task killed without SIGTERM (the kernel's out-of-memory killer, a node that failed) never writes its
end into the run folder; from another host its folder says running for ever, and only the scheduler
knows the task is gone. SLURM gives every array task SLURM_ARRAY_JOB_ID and SLURM_ARRAY_TASK_ID (what
`squeue` and `sacct` name it by: <array job>_<task>) and its own SLURM_JOB_ID.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping

_NUMBER = re.compile(r"\d{1,12}")
"""A SLURM id: only digits go on to squeue and sacct's command lines."""


def slurm_task(environ: Mapping[str, str] = os.environ) -> dict[str, str]:
    """{"slurm_job": "<array job>_<task>" (or the job id outside an array), "slurm_job_id": the task's own
    job id} inside a SLURM job, {} elsewhere or when the variables are not SLURM's numbers."""
    job = environ.get("SLURM_JOB_ID", "")
    array, task = environ.get("SLURM_ARRAY_JOB_ID", ""), environ.get("SLURM_ARRAY_TASK_ID", "")
    if not _NUMBER.fullmatch(job):
        return {}
    if _NUMBER.fullmatch(array) and _NUMBER.fullmatch(task):
        return {"slurm_job": f"{array}_{task}", "slurm_job_id": job}
    return {"slurm_job": job, "slurm_job_id": job}
