"""Every problem the tool reports to a user, as one family of exceptions carrying its exit code.

The CLI catches CampaignError in one place and exits with its code; library code raises, it does not
print and exit. The codes are the ones the README documents:

    0  everything asked for is done
    1  some run failed (its status.json holds the reason and LIGGGHTS's own ERROR line)
    2  the sweep file or the command line is wrong; nothing ran
    3  the environment cannot run LIGGGHTS (binary missing, workspace busy or unusable)
    130 interrupted (Ctrl-C)
"""

from __future__ import annotations

EXIT_OK, EXIT_RUN_FAILED, EXIT_USAGE, EXIT_ENVIRONMENT, EXIT_INTERRUPTED = 0, 1, 2, 3, 130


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
