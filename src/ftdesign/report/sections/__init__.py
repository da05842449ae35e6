"""Report sections, one module per paper section (discovered automatically).

A section module defines ``SECTION_ID`` (e.g. ``"III.B"``), ``TITLE``, ``ORDER`` (an int
giving paper order) and ``run(ctx: ReportContext) -> SectionResult``. A section that
needs an optional extra declares ``EXTRAS``, e.g. ``{"urdf": ("pinocchio", "coal")}``
(the extra and the modules it brings); without them the builder skips the section
("skipped: needs `pip install ftdesign[urdf]`") instead of running it.

A section only assembles: its results come from library functions, its figures from
:mod:`ftdesign.plotting`, its tolerances from :mod:`ftdesign.tolerances`, and it saves
figures with :meth:`~ftdesign.report.core.ReportContext.save_figure` (see docs/report.md).
"""
