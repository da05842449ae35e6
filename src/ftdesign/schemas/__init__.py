"""JSON Schemas of the documents that ``ftdesign <command> --json`` prints.

Every document carries ``"schema": "ftdesign/<command>/<version>"`` (:func:`schema_id`),
and ``<command>.json`` in this package (JSON Schema draft 2020-12) describes it: the keys
it must have, their types, and no others. The files ship with the package;
``docs/json.md`` lists them with the meaning of the common keys.

:func:`load_schema` reads a schema; :func:`validate` checks a document against the schema
its ``schema`` key names. Validation needs the ``jsonschema`` package (in the ``test``
extra); nothing else in ftdesign does.

Examples
--------
>>> schema_id("design")
'ftdesign/design/2'
>>> load_schema("design")["required"][:3]
['schema', 'robot', 'jacobian']
>>> sorted(COMMANDS)[:3]
['analyze', 'design', 'family']
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from functools import cache
from importlib import resources
from typing import Any

__all__ = ["COMMANDS", "SCHEMA_VERSION", "VERSIONS", "load_schema", "schema_id", "validate"]

#: Version of the document layouts that never changed.
SCHEMA_VERSION = 1

#: The commands whose ``--json`` documents have a schema (one file each).
COMMANDS = ("analyze", "design", "family", "feasibility-7r", "jacobian", "reproduce", "sweep",
            "task", "workspace")


#: Version of each command's document layout; an entry grows when a key of that document
#: changes meaning or shape, or a key is added (``docs/json.md`` says what changed).
VERSIONS = {command: SCHEMA_VERSION for command in COMMANDS} | {
    "analyze": 2, "design": 2, "reproduce": 2, "workspace": 2}


def schema_id(command: str) -> str:
    """The ``schema`` value of the documents of ``command``: ``ftdesign/<command>/<version>``
    with the version of :data:`VERSIONS`."""
    if command not in COMMANDS:
        raise ValueError(f"command must be one of {', '.join(COMMANDS)}, got {command!r}")
    return f"ftdesign/{command}/{VERSIONS[command]}"


@cache
def _load(command: str) -> str:
    return resources.files(__package__).joinpath(f"{command}.json").read_text(encoding="utf-8")


def load_schema(name: str) -> dict[str, Any]:
    """The JSON Schema of ``name``: a command (``"design"``) or a schema id
    (``"ftdesign/design/2"``).

    Returns
    -------
    dict
        A fresh copy; changing it does not change later loads.
    """
    command = name
    if isinstance(name, str) and name.startswith("ftdesign/"):
        parts = name.split("/")
        if len(parts) != 3 or parts[1] not in VERSIONS or parts[2] != str(VERSIONS[parts[1]]):
            raise ValueError(f"unknown schema {name!r}; this ftdesign writes "
                             f"{', '.join(schema_id(c) for c in COMMANDS)}")
        command = parts[1]
    schema_id(command)  # validates the name
    return json.loads(_load(command))


def validate(doc: Mapping[str, Any]) -> None:
    """Check ``doc`` against the schema named by its ``schema`` key.

    ``doc`` is a decoded JSON document (``json.loads`` of a command's output): plain lists,
    numbers and ``None``, not numpy arrays.

    Raises
    ------
    ValueError
        If ``doc`` has no ``schema`` key or names an unknown schema.
    jsonschema.ValidationError
        If ``doc`` does not follow its schema (the message names the failing key).
    ImportError
        If the ``jsonschema`` package is not installed.
    """
    try:
        import jsonschema
    except ImportError as exc:  # only validation needs it
        raise ImportError("validating a document needs the jsonschema package "
                          "(pip install 'ftdesign[test]')") from exc
    if not isinstance(doc, Mapping) or "schema" not in doc:
        raise ValueError("a ftdesign document must be a JSON object with a 'schema' key")
    schema = load_schema(doc["schema"])
    jsonschema.Draft202012Validator(
        schema, format_checker=jsonschema.Draft202012Validator.FORMAT_CHECKER
    ).validate(doc)
