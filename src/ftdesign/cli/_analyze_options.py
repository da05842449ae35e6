"""Options of ``ftdesign analyze``, parsed once and handed to the Jacobian or robot path."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ._common import UsageFailure
from ._options import typed_options


@dataclass(frozen=True)
class AnalyzeOptions:
    """Parsed options of ``ftdesign analyze``.

    Values are as click parsed them: variadic options (``probabilities``, ``mtbf``,
    ``failure_rates``, ``optimize_pose``) are tuples of strings, ``None`` when not given.
    The Jacobian path (``jacobian_file``) reads ``probabilities`` and ``failures``; every
    other input belongs to the robot path (``urdf_file``, ``mjcf_file``, ``xacro_file``,
    ``dh_file``, ``design_file`` or ``links``), and
    :meth:`robot_only_given` names the ones given without a robot.
    """

    jacobian_file: str | None = None
    urdf_file: str | None = None
    mjcf_file: str | None = None
    xacro_file: str | None = None
    xacro_args: tuple[str, ...] = ()
    ee_frame: str | None = None
    dh_file: str | None = None
    links: tuple[str, ...] | None = None
    design_file: str | None = None
    task: str = "full"
    task_mask: str | None = None
    length_scale: float = 1.0
    probabilities: tuple[str, ...] | None = None
    mtbf: tuple[str, ...] | None = None
    failure_rates: tuple[str, ...] | None = None
    mission_time: float | None = None
    samples: int | None = None
    seed: int = 0
    configurations_file: str | None = None
    optimize_pose: tuple[str, ...] | None = None
    starts: int = 16
    threshold: float | None = None
    top: int = 5
    failures: int = 1
    plot_dir: str | None = None
    html_file: str | None = None
    as_json: bool = False
    out_file: str | None = None
    workers: int | None = None
    scheduler: str | None = None
    backend: str = "auto"
    strict_limits: bool = False
    velocity_limits: tuple[str, ...] | None = None
    joint_velocity: tuple[str, ...] | None = None
    pose_objective: str = "sigma"
    given: frozenset[str] = field(default_factory=frozenset)

    @classmethod
    def from_click(cls, ctx: Any, values: dict[str, Any]) -> AnalyzeOptions:
        """The options of a click call: ``values`` and which of them the user typed."""
        return cls(**values, given=typed_options(ctx, values))

    def robot_input(self) -> Any:
        """The robot options as a :class:`~ftdesign.interop.arm.RobotInput`."""
        from ..interop.arm import RobotInput
        from ._options import floats

        links = None if self.links is None else tuple(floats(self.links, "--links"))
        return RobotInput(links=links, dh=self.dh_file, urdf=self.urdf_file,
                          mjcf=self.mjcf_file, xacro=self.xacro_file,
                          xacro_args=tuple(self.xacro_args), ee=self.ee_frame,
                          design=self.design_file)

    def refuse_without_effect(self) -> None:
        """Refuse the robot-path options that would do nothing (issue 25 item 10)."""
        if self.task_mask is not None and "task" in self.given:
            raise UsageFailure("give either --task or --task-mask, not both")
        if self.optimize_pose is None and "pose_objective" in self.given:
            raise UsageFailure("--pose-objective chooses what --optimize-pose maximizes; give "
                               "--optimize-pose too")
        if self.joint_velocity is not None:
            raise UsageFailure("--joint-velocity gives the velocity jump at one "
                               "configuration: it goes with --jacobian (and --velocity-limits)")
        if self.pose_objective == "velocity" and self.velocity_limits is None:
            raise UsageFailure("--pose-objective velocity maximizes F_v: give "
                               "--velocity-limits V1 ... Vn or file")
        if self.optimize_pose is None and "starts" in self.given:
            raise UsageFailure("--starts counts the optimizer starts of --optimize-pose; give "
                               "--optimize-pose too")
        if self.configurations_file is not None:
            if self.samples is not None:
                raise UsageFailure("give either --samples or --configurations, not both")
            if "seed" in self.given and self.optimize_pose is None:
                raise UsageFailure("--seed has no effect here: --configurations are analysed "
                                   "as given; it seeds --samples and --optimize-pose")
        elif self.strict_limits:
            raise UsageFailure("--strict-limits checks --configurations; sampled "
                               "configurations lie inside the joint limits")
        if self.mission_time is not None and not (self.mtbf or self.failure_rates):
            raise UsageFailure("--mission-time goes with --mtbf or --failure-rates")

    def robots_given(self) -> list[str]:
        """The robot options given: ``--urdf``, ``--mjcf``, ``--xacro``, ``--dh``,
        ``--design``, ``--links``."""
        return [o for o, v in (("--urdf", self.urdf_file), ("--mjcf", self.mjcf_file),
                               ("--xacro", self.xacro_file), ("--dh", self.dh_file),
                               ("--design", self.design_file), ("--links", self.links))
                if v is not None]

    def robot_only_given(self) -> list[str]:
        """The options given that need a robot (meaningless with ``--jacobian``)."""
        robot_only = {"--ee": self.ee_frame, "--task-mask": self.task_mask, "--mtbf": self.mtbf,
                      "--failure-rates": self.failure_rates,
                      "--mission-time": self.mission_time, "--samples": self.samples,
                      "--configurations": self.configurations_file,
                      "--optimize-pose": self.optimize_pose, "--threshold": self.threshold,
                      "--plot": self.plot_dir, "--html": self.html_file,
                      "--xacro-arg": self.xacro_args or None, "--out": self.out_file,
                      "--workers": self.workers, "--scheduler": self.scheduler,
                      "--strict-limits": self.strict_limits or None}
        typed = {"--task": "task", "--length-scale": "length_scale", "--seed": "seed",
                 "--starts": "starts", "--top": "top", "--pose-objective": "pose_objective"}
        return ([k for k, v in robot_only.items() if v is not None]
                + [o for o, name in typed.items() if name in self.given])
