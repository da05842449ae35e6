"""Command-line interface of ftdesign (``ftdesign --help``).

The CLI only parses arguments, calls the library and formats its results; each command
lives in its own module and is registered in :mod:`ftdesign.cli.main`.
"""
