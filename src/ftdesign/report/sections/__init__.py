"""Report sections, one module per paper section (discovered automatically).

A section module defines ``SECTION_ID`` (e.g. ``"III.B"``), ``TITLE``, ``ORDER`` (an int
giving paper order) and ``run(ctx: ReportContext) -> SectionResult``.
"""
