"""Every problem the tool reports to a user, as one family of exceptions carrying its exit code.

The CLI catches CampaignError in one place and exits with its code; library code raises, it does not
print and exit. The codes are EXIT_CODES, which the README's exit-code table is generated from
(scripts/readme_blocks.py).
"""

from __future__ import annotations

EXIT_OK, EXIT_RUN_FAILED, EXIT_USAGE, EXIT_ENVIRONMENT, EXIT_INTERRUPTED = 0, 1, 2, 3, 130

EXIT_CODES = {
    EXIT_OK: "everything asked for is done",
    EXIT_RUN_FAILED: "some run failed (its status.json holds the reason and LIGGGHTS's own ERROR line; the "
    "others went on), or `report` left a finished run out of the tables; each is named",
    EXIT_USAGE: "the sweep file or the command line is wrong (each problem names its field and what is "
    "allowed); nothing ran",
    EXIT_ENVIRONMENT: "the environment cannot run it: no LIGGGHTS binary, no deck templates, the workspace "
    "in use by another campaign or not writable (a full disk, a file where a folder must be: the path "
    "and the reason are named)",
    EXIT_INTERRUPTED: "interrupted (Ctrl-C, SIGTERM, SIGHUP): the LIGGGHTS processes are stopped, what "
    "finished is kept",
}
"""Every exit code of the `campaign` command and what it means to a user or a script."""


class CampaignError(Exception):
    """A problem to report in plain words; `messages` holds one line per problem."""

    exit_code = EXIT_ENVIRONMENT

    def __init__(self, messages: str | list[str]):
        self.messages = [messages] if isinstance(messages, str) else list(messages)
        super().__init__("\n".join(self.messages))


class UsageError(CampaignError):
    """The command line asks for something that cannot be done (a bad flag value, an unknown id)."""

    exit_code = EXIT_USAGE


class SpecError(UsageError):
    """A sweep file that cannot be run; each message names its field."""


class EnvironmentProblem(CampaignError):
    """This machine cannot run the campaign as asked (no binary, a busy or unusable workspace)."""

    exit_code = EXIT_ENVIRONMENT


class BinaryMissing(EnvironmentProblem):
    """No LIGGGHTS binary where the tool looks for it."""


class WorkspaceBusy(EnvironmentProblem):
    """Another campaign process holds the workspace."""


class WorkspaceUnusable(EnvironmentProblem):
    """The workspace path cannot hold a campaign (a file, read-only, no space)."""


class Interrupted(CampaignError):
    """The campaign is stopping: a run that had not started LIGGGHTS yet does not start it."""

    exit_code = EXIT_INTERRUPTED
