"""Options of ``ftdesign workspace``, parsed once, with the rules of which go together."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ._common import UsageFailure
from ._options import floats, typed_options

#: Defaults of the options whose default is shown in the help (given or not, they are used).
DEFAULT_STARTS = 4
DEFAULT_SEED = 0


@dataclass(frozen=True)
class WorkspaceOptions:
    """Parsed options of ``ftdesign workspace``.

    Values are as click parsed them: variadic options (``links``, ``joint_limits``,
    ``artificial_limits``, ``probabilities``) are tuples of strings, None when not given.
    ``given`` holds the parameter names the user typed (not defaults), so that an option
    without effect in the chosen mode is refused (:meth:`refuse_without_effect`).
    """

    links: tuple[str, ...] | None = None
    dh_file: str | None = None
    urdf_file: str | None = None
    mjcf_file: str | None = None
    xacro_file: str | None = None
    xacro_args: tuple[str, ...] = ()
    ee_frame: str | None = None
    design_file: str | None = None
    joint_limits: tuple[str, ...] | None = None
    artificial_limits: tuple[str, ...] | None = None
    optimize_limits: bool = False
    optimize_links: bool = False
    objective: str | None = None
    probabilities: tuple[str, ...] | None = None
    tasks_file: str | None = None
    require_file: str | None = None
    require_box: tuple[str, ...] | None = None
    resolution: int | None = None
    starts: int = DEFAULT_STARTS
    seed: int = DEFAULT_SEED
    lock_samples: int | None = None
    lock_refinement: int | None = None
    workers: int | None = None
    scheduler: str | None = None
    plot_dir: str | None = None
    html_file: str | None = None
    as_json: bool = False
    given: frozenset[str] = field(default_factory=frozenset)

    @classmethod
    def from_click(cls, ctx: Any, values: dict[str, Any]) -> WorkspaceOptions:
        """The options of a click call: ``values`` and which of them the user typed."""
        return cls(**values, given=typed_options(ctx, values))

    def robot_input(self) -> Any:
        """The robot options as a :class:`~ftdesign.interop.arm.RobotInput`."""
        from ..interop.arm import RobotInput

        links = floats(self.links, "--links")
        return RobotInput(links=None if links is None else tuple(links), dh=self.dh_file,
                          urdf=self.urdf_file, mjcf=self.mjcf_file, xacro=self.xacro_file,
                          xacro_args=tuple(self.xacro_args), ee=self.ee_frame,
                          design=self.design_file)

    def refuse_conflicts(self) -> None:
        """Refuse option pairs that contradict each other, before anything is read."""
        if self.optimize_limits and self.artificial_limits is not None:
            raise UsageFailure("give either --artificial-limits or --optimize-limits, not both")
        if not self.optimize_limits:
            for name, message in (
                    ("optimize_links", "--optimize-links goes with --optimize-limits"),
                    ("objective", "--objective is what --optimize-limits maximizes; give "
                                  "--optimize-limits too"),
                    ("starts", "--starts counts the starts of --optimize-limits; give "
                               "--optimize-limits too")):
                if name in self.given:
                    raise UsageFailure(message)
        if self.objective == "tasks" and self.tasks_file is None:
            raise UsageFailure("--objective tasks needs --tasks FILE")
        if self.workers is not None and self.scheduler is not None:
            raise UsageFailure("give either --workers or --scheduler, not both")
        if self.require_file is not None and self.require_box is not None:
            raise UsageFailure("give either --require or --require-box, not both")

    def refuse_without_effect(self, planar: bool) -> None:
        """Refuse the options that do nothing for this kind of arm (issue 25 item 10)."""
        if planar:
            spatial_only = [o for o, v in (("--lock-samples", self.lock_samples),
                                           ("--lock-refinement", self.lock_refinement),
                                           ("--workers", self.workers),
                                           ("--scheduler", self.scheduler),
                                           ("--require", self.require_file),
                                           ("--require-box", self.require_box))
                            if v is not None]
            if spatial_only:
                raise UsageFailure(f"{spatial_only[0]} is for spatial arms; planar arms are "
                                   "computed in one process (exactly, or with their own lock "
                                   "sampling)")
            if "seed" in self.given and not self.optimize_limits:
                raise UsageFailure("--seed has no effect here: a planar arm is computed "
                                   "without random numbers; it seeds --optimize-limits")
        elif self.optimize_links:
            raise UsageFailure("--optimize-links is for planar arms (--links or a planar "
                               "--design); a spatial arm is its chain")
