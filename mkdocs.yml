site_name: ftdesign
site_description: Fault-tolerant kinematic design of robot manipulators
docs_dir: docs
exclude_docs: |
  hooks/
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
hooks:
  - docs/hooks/api_reference.py
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: false
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            show_if_no_docstring: false
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Foundation: foundation.md
  - Robots from Jacobians: robots.md
  - Spatial 7R robots: 7r.md
  - Multiple failures: multiple-failures.md
  - Velocity capability: velocity.md
  - Section IV sweep: sweep.md
  - Optimal families: family.md
  - Analyze your robot: analyze-your-robot.md
  - Task completion: task.md
  - JSON documents: json.md
  - Reproduction report: report.md
  - Benchmarks: benchmarks.md
  - Reliability: reliability.md
