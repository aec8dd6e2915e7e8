"""The option classes follow the case schema: every key of [potential], [dissipation], [heat],
[integrator] and [run] is a property whose docstring holds the schema's words and whose default
is the schema's default."""
import re

import pytest

import mesotherm

# The class each section's keys live on; the keys that live elsewhere or under another name.
SECTION_CLASSES = {
    "potential": mesotherm.Potential,
    "dissipation": mesotherm.Dissipation,
    "heat": mesotherm.Heat,
    "integrator": mesotherm.IntegratorOptions,
    "run": mesotherm.RunOptions,
}
ELSEWHERE = {
    "dissipation.enabled": (mesotherm.ModelOptions, "dissipation_enabled"),
    "integrator.preconditioner": (mesotherm.ModelOptions, "block_solver"),
    "integrator.amg_cycles": (mesotherm.ModelOptions, "amg_cycles"),
    "integrator.velocity_block": (mesotherm.ModelOptions, "velocity_block"),
    "integrator.compact_block_radius": (mesotherm.ModelOptions, "compact_block_radius"),
    "integrator.skin": (mesotherm.ModelOptions, "skin"),
    "integrator.implicit_kinematics": (mesotherm.ModelOptions, "implicit_kinematics"),
    "integrator.rebalance_ghost_growth": (mesotherm.ModelOptions, "rebalance_ghost_growth"),
}
# Defaults a case file computes (from the case's name, the login, the section's presence):
# the Python default stands for the same rule.
COMPUTED_DEFAULTS = {
    "dissipation.enabled": False,
    "run.output": "mesotherm.h5",
    "run.checkpoint": "",
    "run.author": "",
}


def declared_options():
    return [o for o in mesotherm.case_options() if o.section in SECTION_CLASSES]


def where(option):
    dotted = f"{option.section}.{option.key}"
    return ELSEWHERE.get(dotted, (SECTION_CLASSES[option.section], option.key))


def schema_default(text):
    """The Python value of a default as the docs' table writes it ("1e-6", "`\"lj\"`", "0 (unlimited)")."""
    text = text.strip()
    if text in ("true", "false"):
        return text == "true"
    if text == "[]":
        return []
    quoted = re.fullmatch(r'`"(.*)"`', text)
    if quoted:
        return quoted.group(1)
    number = re.match(r"[-+]?[0-9.]+(e[-+]?[0-9]+)?", text)
    assert number, f"cannot read the default {text!r}"
    return float(number.group(0))


def test_the_schema_sections_are_there():
    sections = {o.section for o in mesotherm.case_options()}
    assert set(SECTION_CLASSES) <= sections
    assert len(declared_options()) > 50


@pytest.mark.parametrize("option", declared_options(), ids=lambda o: f"{o.section}.{o.key}")
def test_every_key_is_a_property_with_the_schema_doc_and_default(option):
    cls, name = where(option)
    dotted = f"{option.section}.{option.key}"
    prop = getattr(cls, name, None)
    assert isinstance(prop, property), f"{dotted}: {cls.__name__} has no property {name}"
    doc = prop.__doc__ or ""
    assert option.doc in doc, f"{cls.__name__}.{name}: docstring lacks the schema's doc of {dotted}"
    assert option.default in doc and f"`{dotted}`" in doc
    if option.range:
        assert option.range in doc
    value = getattr(cls(), name)
    if dotted in COMPUTED_DEFAULTS:
        assert value == COMPUTED_DEFAULTS[dotted]
    elif isinstance(value, dict):  # atol: one default for each block
        assert set(value.values()) == {schema_default(option.default)}
    else:
        assert value == schema_default(option.default), f"{cls.__name__}.{name} = {value!r}, schema: {option.default}"


def test_every_property_of_a_section_class_is_declared():
    declared = {(where(o)[0], where(o)[1]) for o in declared_options()}
    blocks = {"atol_position", "atol_velocity", "atol_temperature"}  # the entries of integrator.atol
    for cls in SECTION_CLASSES.values():
        for name, value in vars(cls).items():
            if isinstance(value, property) and not name.startswith("_") and name not in blocks:
                assert (cls, name) in declared, f"{cls.__name__}.{name} mirrors no case-file key"
