"""mudcrack: a Python client for mudcrackd, the clay desiccation-cracking simulation service.

For notebooks::

    import mudcrack
    client = mudcrack.Client()                 # server and token as the CLI finds them
    job = client.submit("demo", **{"stop.end_w_pct": 140})
    for j in client.watch(job):
        print(f"{j.progress.fraction:.0%}  w {j.progress.w_mean_pct:.1f} %")
    res = client.results(job)
    res.series.plot(x="time_h", y=["w_mean_pct", "w_top_pct", "w_bottom_pct"])

    study = client.submit_study("demo", ensemble=4, **{"stop.end_w_pct": 140})   # 4 packing seeds
    client.wait_study(study)
    r = client.study_results(study)
    r.stats.loc["first_macro_crack_w_mean_pct", ["mean", "stddev"]]             # the scatter

The gRPC stubs (``mudcrack.v1``) are generated at build time into ``<build>/python``; put both
``<source>/python`` and ``<build>/python`` on ``PYTHONPATH`` (this package's path is extended to
find the generated half).
"""
import pkgutil

__path__ = pkgutil.extend_path(__path__, __name__)  # the generated mudcrack.v1 lives in the build tree

from mudcrack.errors import (  # noqa: E402
    AuthenticationError,
    ConfigError,
    DeadlineExceededError,
    FailedPreconditionError,
    InvalidArgumentError,
    MudcrackError,
    NotFoundError,
    PermissionDeniedError,
    QuotaExceededError,
    UnavailableError,
)
from mudcrack.jobs import Artefact, Job, JobState, Progress  # noqa: E402
from mudcrack.settings import Settings, resolve_settings  # noqa: E402
from mudcrack.studies import (CalibrationFit, CalibrationProgress, FitTarget, Study, StudyChild,  # noqa: E402
                              StudyResults)
from mudcrack.client import Client, Results  # noqa: E402

__all__ = [
    "Artefact",
    "AuthenticationError",
    "CalibrationFit",
    "CalibrationProgress",
    "Client",
    "ConfigError",
    "DeadlineExceededError",
    "FailedPreconditionError",
    "FitTarget",
    "InvalidArgumentError",
    "Job",
    "JobState",
    "MudcrackError",
    "NotFoundError",
    "PermissionDeniedError",
    "Progress",
    "QuotaExceededError",
    "Results",
    "Settings",
    "Study",
    "StudyChild",
    "StudyResults",
    "UnavailableError",
    "resolve_settings",
]
