"""The MJCF text that pinocchio reads: one flat document holding only the arm to ``--ee``.

pinocchio's MJCF loader (3 and 4) reads ``<include>`` only in places, reads only the first
body under ``<worldbody>``, and has its own view of equality constraints and keyframes. So
:func:`~ftdesign.interop.load_mjcf` gives it a copy of the model made here:

- every file is parsed by expat with no entity expansion and no external DTD; a document
  that declares entities (``<!ENTITY>``, the XXE and billion-laughs attacks) is refused;
- every ``<include file>`` is replaced, in place, by the children of the included file's
  root element, recursively (MuJoCo's rule; the file is looked up relative to the main
  model's folder first, then relative to the including file);
- the sections that couple or drive joints (``<equality>``, ``<tendon>``, ``<actuator>``,
  ``<sensor>``, ``<contact>``, ``<keyframe>``) are dropped: MuJoCo's compiled model says
  which of them touch the chain, and those are refused before pinocchio is asked;
- under ``<worldbody>`` only the top-level element that holds the end effector is kept;
  tables, free-floating objects and other arms before or after it are dropped;
- a joint named like a body or a site is renamed ``"<name> (joint)"`` (pinocchio's
  ``buildReducedModel`` cannot tell such frames apart).

The chain's text is untouched, so pinocchio still reads it independently of MuJoCo.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

__all__ = ["arm_only_copy", "parse_mjcf"]

#: Deepest ``<include>`` nesting followed (a cycle or a runaway chain of files is refused).
_MAX_INCLUDE_DEPTH = 32

#: Top-level sections dropped from pinocchio's copy (see the module notes).
_DROPPED_SECTIONS = ("equality", "tendon", "actuator", "sensor", "contact", "keyframe")


class _EntityDeclared(Exception):
    pass


def parse_mjcf(path: Path, label: str) -> ET.Element:
    """The root element of one MJCF file, parsed without expanding entities.

    Parameters
    ----------
    path : Path
    label : str
        How messages name the model.

    Returns
    -------
    xml.etree.ElementTree.Element

    Raises
    ------
    ValueError
        If the file declares XML entities or is not well-formed XML.
    """
    import xml.parsers.expat as expat

    builder = ET.TreeBuilder()
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    parser.StartElementHandler = builder.start
    parser.EndElementHandler = builder.end

    def refuse(*args: object) -> None:
        raise _EntityDeclared

    parser.EntityDeclHandler = refuse
    try:
        parser.Parse(path.read_bytes(), True)
    except _EntityDeclared:
        raise ValueError(f"{label}: {path.name} declares XML entities (<!ENTITY>), which "
                         f"MuJoCo does not expand; remove the declarations") from None
    except expat.ExpatError as exc:
        raise ValueError(f"{label}: {path.name} is not well-formed XML: {exc}") from None
    return builder.close()


def _include_target(name: str, main_dir: Path, including: Path) -> Path | None:
    for folder in (main_dir, including.parent):
        candidate = folder / name
        if candidate.is_file():
            return candidate
    return None


def _expand_includes(element: ET.Element, main_dir: Path, including: Path, label: str,
                     depth: int) -> None:
    """Replace every ``<include>`` below ``element`` by the included file's children."""
    i = 0
    while i < len(element):
        child = element[i]
        if child.tag != "include":
            _expand_includes(child, main_dir, including, label, depth)
            i += 1
            continue
        name = child.get("file", "")
        target = _include_target(name, main_dir, including)
        if target is None:
            raise ValueError(f"{label}: included file {name!r} not found next to the model "
                             f"or to {including.name}")
        if depth >= _MAX_INCLUDE_DEPTH:
            raise ValueError(f"{label}: <include> nested more than {_MAX_INCLUDE_DEPTH} "
                             f"deep (at {name!r}); is a file including itself?")
        included = parse_mjcf(target, label)
        _expand_includes(included, main_dir, target, label, depth + 1)
        element.remove(child)
        for k, grandchild in enumerate(list(included)):
            element.insert(i + k, grandchild)
        i += len(included)


def _holds(element: ET.Element, tag: str, name: str) -> bool:
    return any(e.get("name") == name for e in element.iter(tag))


def arm_only_copy(root: ET.Element, path: Path, ee: str, ee_tag: str, label: str) -> str:
    """The flat MJCF text of the model ``root`` (read from ``path``) for pinocchio.

    Parameters
    ----------
    root : xml.etree.ElementTree.Element
        The model from :func:`parse_mjcf` (left unchanged).
    path : Path
        The model's file (includes are looked up from its folder).
    ee : str
        Name of the end-effector element.
    ee_tag : {"site", "body"}
        Its tag.
    label : str
        How messages name the model.

    Returns
    -------
    str
        The model with includes expanded, the coupling sections dropped and only the
        top-level ``<worldbody>`` element that holds ``ee`` kept.

    Raises
    ------
    ValueError
        If an included file is missing, unsafe or not XML, includes nest too deep, or no
        top-level element of ``<worldbody>`` holds ``ee`` as written.
    """
    copy = ET.fromstring(ET.tostring(root))
    _expand_includes(copy, path.parent, path, label, 0)
    for section in _DROPPED_SECTIONS:
        for element in copy.findall(section):
            copy.remove(element)
    worldbodies = copy.findall("worldbody")
    holders = [(w, top) for w in worldbodies for top in w if _holds(top, ee_tag, ee)]
    if len(holders) != 1:
        raise ValueError(f"{label}: {ee_tag} {ee!r} is not written inside one top-level body "
                         f"of <worldbody> (made by <replicate>, <attach> or <frame>?); "
                         f"ftdesign cannot read this model reliably")
    keep_world, keep = holders[0]
    for w in worldbodies:
        for top in list(w):
            if top is not keep:
                w.remove(top)
        if w is not keep_world:
            copy.remove(w)
    # pinocchio's buildReducedModel fails on a joint named like a body or a site (MuJoCo
    # allows it); nothing in the copy refers to joints by name any more, so rename them
    taken = {e.get("name") for tag in ("body", "site") for e in keep.iter(tag)}
    for tag in ("joint", "freejoint"):
        for joint in keep.iter(tag):
            if joint.get("name") in taken:
                joint.set("name", f"{joint.get('name')} (joint)")
    return ET.tostring(copy, encoding="unicode")
